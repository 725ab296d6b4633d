#pragma once
// The environment a configuration names (env.name), so commands do not depend on which
// environments exist. Throws UsageError for an unknown name.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cli/config.hpp"
#include "envs/env.hpp"

namespace spd::cli {

const std::vector<std::string>& environment_names();
std::unique_ptr<envs::MultiAgentEnv> make_env(const AppConfig& config, std::uint64_t seed);

}  // namespace spd::cli
