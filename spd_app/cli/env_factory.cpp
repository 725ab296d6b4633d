#include "cli/env_factory.hpp"

#include "envs/mpe_tag.hpp"

namespace spd::cli {

const std::vector<std::string>& environment_names() {
  static const std::vector<std::string> names{"mpe_tag"};
  return names;
}

std::unique_ptr<envs::MultiAgentEnv> make_env(const AppConfig& config, std::uint64_t seed) {
  if (config.env.name == "mpe_tag") return envs::make_mpe_tag(config.mpe, seed);
  std::string names;
  for (const std::string& n : environment_names()) names += (names.empty() ? "" : ", ") + n;
  throw UsageError("unknown environment '" + config.env.name + "' (available: " + names + ")");
}

}  // namespace spd::cli
