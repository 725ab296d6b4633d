#pragma once
// The skills of a trained run as playable agents: loading them from models/ (url/model_files.hpp)
// with the agent input layout they were built with, and the environment they were trained in.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "envs/env.hpp"
#include "envs/mpe_config.hpp"
#include "marl/agent_network.hpp"
#include "marl/qmix_config.hpp"

namespace spd::url {

struct SkillPolicies {
  envs::EnvSpec spec;
  marl::AgentInputLayout layout;
  int hidden_dim = 0;
  std::vector<marl::RnnAgent> agents;  // one per skill; not resized after loading (parameters point into it)
};

// Builds the environment the skills were trained in, seeded (evaluation is environment-neutral).
using EnvFactory = std::function<std::unique_ptr<envs::MultiAgentEnv>(std::uint64_t seed)>;
EnvFactory mpe_env_factory(const envs::MpeTagConfig& mpe);

// Z agents shaped for the environment `spec` describes, with qmix's widths, each loaded from
// url::model_files::skill(run_dir, z) (built with marl::agent_input_layout). Throws std::runtime_error naming the file that is missing or
// whose parameters do not match those shapes.
SkillPolicies load_skill_policies(const std::filesystem::path& run_dir, const envs::EnvSpec& spec,
                                  const marl::QmixConfig& qmix, int skills);
// One agent, from a fine-tuning run's team (url::model_files::team; same errors).
SkillPolicies load_finetuned_policy(const std::filesystem::path& run_dir, const envs::EnvSpec& spec,
                                    const marl::QmixConfig& qmix);
inline SkillPolicies load_skill_policies(const std::filesystem::path& run_dir, const envs::MpeTagConfig& mpe,
                                         const marl::QmixConfig& qmix, int skills) {
  return load_skill_policies(run_dir, mpe_env_factory(mpe)(0)->spec(), qmix, skills);
}

}  // namespace spd::url
