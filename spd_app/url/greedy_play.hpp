#pragma once
// Greedy play of every skill from common start states, recording the synergy-graph node
// positions the evaluation scores (the reference evaluator's buffers).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/validity.hpp"
#include "marl/controller.hpp"
#include "url/skill_policies.hpp"

namespace spd::url {

// Called with the team's observations (n_agents * obs_dim floats) before the actions of step
// t = 0 .. length-1, and once more with t = length after the last step.
using StepObserver = std::function<void(int t, std::span<const float> observations)>;
// One episode with epsilon 0 (the reference's test mode); the same steps as marl::run_episode.
// Returns the episode length.
int play_greedy_episode(envs::MultiAgentEnv& env, const marl::RnnAgent& agent, marl::Controller& controller,
                        const StepObserver& observe);

// The samples of every skill: the synergy-graph node positions of each pre-action state of its
// greedy episodes (the states the reference pushes into its evaluation buffers).
struct SkillSamples {
  std::vector<float> positions;     // steps x nodes x 2 (node-major x, y)
  std::vector<int> episode_begin;   // step index where each episode starts, plus the total at the end
  int steps() const { return episode_begin.empty() ? 0 : episode_begin.back(); }
  int episodes() const { return episode_begin.empty() ? 0 : static_cast<int>(episode_begin.size()) - 1; }
};
struct EvaluationData : Validated<EvaluationData> {
  int nodes = 0;
  std::vector<SkillSamples> skills;

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

// `episodes` greedy episodes of every skill. Every skill plays from the same start states (the
// environment of each skill is seeded with `seed`), so skills differ by their policies only.
// Skills run in parallel on up to `threads` threads (0: all cores).
EvaluationData collect_greedy_samples(const SkillPolicies& policies, const EnvFactory& make_env, int episodes,
                                      std::uint64_t seed, int threads = 0);
inline EvaluationData collect_greedy_samples(const SkillPolicies& policies, const envs::MpeTagConfig& mpe,
                                             int episodes, std::uint64_t seed, int threads = 0) {
  return collect_greedy_samples(policies, mpe_env_factory(mpe), episodes, seed, threads);
}

}  // namespace spd::url
