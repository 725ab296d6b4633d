#include "cli/env_factory.hpp"

#include "envs/football_env.hpp"
#include "envs/mpe_tag.hpp"

namespace spd::cli {

const std::vector<std::string>& environment_names() {
  static const std::vector<std::string> names{"mpe_tag", "football"};
  return names;
}

std::unique_ptr<envs::MultiAgentEnv> make_env(const AppConfig& config, std::uint64_t seed) {
  if (config.env.name == "mpe_tag") return envs::make_mpe_tag(config.mpe, seed);
  if (config.env.name == "football") return envs::make_football(config.football, seed);
  std::string names;
  for (const std::string& n : environment_names()) names += (names.empty() ? "" : ", ") + n;
  throw UsageError("unknown environment '" + config.env.name + "' (available: " + names + ")");
}

}  // namespace spd::cli
