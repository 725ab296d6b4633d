#pragma once
// The `train` subcommand's work: plain QMIX on the extrinsic reward, writing into run_dir
// (created when resume is false, continued from its last checkpoint when true).
#include <filesystem>

#include "cli/config.hpp"

namespace spd::cli {

int run_train(const AppConfig& config, const std::filesystem::path& run_dir, bool resume);

}  // namespace spd::cli
