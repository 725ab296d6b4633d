#pragma once
// The `pretrain` subcommand's work: unsupervised skill discovery (SPD, DIAYN or WURL, by
// url.algorithm) writing into run_dir (created when resume is false, continued from its last
// checkpoint when true); models/skill_<z>.params hold each skill's agent, models/skill_<z>.learner
// its whole learner (agent, mixer, targets, optimiser) for finetune (see docs/spd_app.md).
#include <filesystem>

#include "cli/config.hpp"

namespace spd::cli {

int run_pretrain(const AppConfig& config, const std::filesystem::path& run_dir, bool resume);

}  // namespace spd::cli
