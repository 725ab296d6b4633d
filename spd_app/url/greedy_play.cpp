#include "url/greedy_play.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "url/synergy_graph.hpp"

namespace spd::url {

namespace {

std::size_t usize(long long v) { return static_cast<std::size_t>(v); }

}  // namespace

int play_greedy_episode(envs::MultiAgentEnv& env, const marl::RnnAgent& agent, marl::Controller& controller,
                        const StepObserver& observe) {
  const envs::EnvSpec& s = env.spec();
  std::vector<float> obs(usize(s.n_agents) * usize(s.obs_dim));
  std::vector<std::uint8_t> avail(usize(s.n_agents) * usize(s.n_actions));
  std::vector<std::int32_t> actions(usize(s.n_agents));
  // With epsilon 0 the selector still draws its coin, but the draw never changes an action.
  std::mt19937_64 unused(0);
  env.reset();
  controller.begin_episode();
  int t = 0;
  for (bool done = false; !done; ++t) {
    if (t >= s.episode_limit)
      throw std::runtime_error("environment ran past its episode limit of " + std::to_string(s.episode_limit));
    env.observations(obs);
    observe(t, obs);
    env.avail_actions(avail);
    controller.select_actions(agent, obs.data(), avail.data(), 0.0, unused, actions.data());
    done = env.step(actions).terminated;
  }
  env.observations(obs);
  observe(t, obs);
  return t;
}

std::string EvaluationData::first_problem() const {
  if (nodes < 1) return "the environment has no synergy-graph nodes";
  if (skills.size() < 2) return "need at least 2 skills (got " + std::to_string(skills.size()) + ")";
  for (std::size_t z = 0; z < skills.size(); ++z) {
    const SkillSamples& s = skills[z];
    if (s.steps() < 1) return "skill " + std::to_string(z) + " has no samples";
    if (s.positions.size() != usize(s.steps()) * usize(nodes) * 2)
      return "skill " + std::to_string(z) + " has " + std::to_string(s.positions.size()) + " coordinates for " +
             std::to_string(s.steps()) + " steps of " + std::to_string(nodes) + " nodes";
    if (s.episode_begin.front() != 0 || !std::is_sorted(s.episode_begin.begin(), s.episode_begin.end()))
      return "skill " + std::to_string(z) + " has malformed episode boundaries";
  }
  return {};
}

EvaluationData collect_greedy_samples(const SkillPolicies& policies, const EnvFactory& make_env, int episodes,
                                      std::uint64_t seed, int threads) {
  if (episodes < 1) throw std::invalid_argument("collect_greedy_samples: episodes must be >= 1");
  const int Z = static_cast<int>(policies.agents.size());
  EvaluationData data;
  data.nodes = make_env(seed)->synergy_nodes();
  if (data.nodes < 1) throw std::runtime_error("collect_greedy_samples: the environment has no synergy-graph nodes");
  data.skills.resize(usize(Z));
  const std::size_t coords = 2 * usize(data.nodes);
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const int team = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic) num_threads(std::max(1, std::min(team, Z)))
  for (int z = 0; z < Z; ++z) {
    try {
      auto env = make_env(seed);
      marl::Controller controller(policies.spec, policies.layout, policies.hidden_dim);
      SkillSamples& out = data.skills[usize(z)];
      const std::size_t per_episode = usize(policies.spec.episode_limit) * coords;
      out.positions.reserve(usize(episodes) * per_episode);
      out.episode_begin.push_back(0);
      for (int e = 0; e < episodes; ++e) {
        // Every call appends; the final state (after the last action) is dropped afterwards.
        play_greedy_episode(*env, policies.agents[usize(z)], controller, [&](int, std::span<const float> obs) {
          const std::size_t at = out.positions.size();
          out.positions.resize(at + coords);
          env->synergy_positions(obs, std::span<float>(out.positions.data() + at, coords));
        });
        out.positions.resize(out.positions.size() - coords);
        out.episode_begin.push_back(static_cast<int>(out.positions.size() / coords));
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return data;
}

}  // namespace spd::url
