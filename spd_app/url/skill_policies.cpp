#include "url/skill_policies.hpp"

#include "url/model_files.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "envs/mpe_tag.hpp"
#include "nn/optim.hpp"

namespace spd::url {

namespace fs = std::filesystem;

namespace {

std::size_t usize(long long v) { return static_cast<std::size_t>(v); }

}  // namespace


EnvFactory mpe_env_factory(const envs::MpeTagConfig& mpe) {
  return [mpe](std::uint64_t seed) { return envs::make_mpe_tag(mpe, seed); };
}

namespace {

SkillPolicies empty_policies(const envs::EnvSpec& spec, const marl::QmixConfig& qmix, int agents) {
  SkillPolicies p;
  p.spec = spec;
  p.layout = marl::agent_input_layout(p.spec, qmix);
  p.hidden_dim = qmix.rnn_hidden_dim;
  p.agents.reserve(usize(agents));
  return p;
}

void load_agent(SkillPolicies& p, const fs::path& file, const std::string& what) {
  marl::RnnAgent& agent = p.agents.emplace_back(p.layout.size(), p.hidden_dim, p.spec.n_actions);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(what + ": cannot open '" + file.string() + "'");
  try {
    nn::load_parameters(in, agent.parameters());
  } catch (const std::exception& e) {
    throw std::runtime_error(what + ": '" + file.string() + "': " + e.what());
  }
}

}  // namespace

SkillPolicies load_skill_policies(const fs::path& run_dir, const envs::EnvSpec& spec, const marl::QmixConfig& qmix,
                                  int skills) {
  if (skills < 1) throw std::invalid_argument("load_skill_policies: need at least one skill (got " +
                                              std::to_string(skills) + ")");
  SkillPolicies p = empty_policies(spec, qmix, skills);
  for (int z = 0; z < skills; ++z) load_agent(p, model_files::skill(run_dir, z), "skill " + std::to_string(z));
  return p;
}

SkillPolicies load_finetuned_policy(const fs::path& run_dir, const envs::EnvSpec& spec, const marl::QmixConfig& qmix) {
  SkillPolicies p = empty_policies(spec, qmix, 1);
  load_agent(p, model_files::team(run_dir), "fine-tuned policy");
  return p;
}

}  // namespace spd::url
