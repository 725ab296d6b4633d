#pragma once
// The `pretrain` subcommand's work: unsupervised skill discovery (SPD, DIAYN or WURL, by
// url.algorithm) writing into run_dir (created when resume is false, continued from its last
// checkpoint when true); models/skill_<z>.params hold each skill's agent, models/skill_<z>.learner
// its whole learner (agent, mixer, targets, optimiser) for finetune (see docs/spd_app.md).
#include <filesystem>

#include "cli/config.hpp"
#include "common/process_group.hpp"

namespace spd::cli {

// processes: the MPI ranks that run it together (url.schedule = rounds), null for this process.
int run_pretrain(const AppConfig& config, const std::filesystem::path& run_dir, bool resume,
                 ProcessGroup* processes = nullptr);

}  // namespace spd::cli
