#include "marl/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <cstdint>
#include <stdexcept>

namespace spd::marl {

static_assert(sizeof(int) == sizeof(std::int32_t), "actions are passed to the environment as int");

namespace {
void record_observation(const envs::MultiAgentEnv& env, Episode& e, int t) {
  const envs::EnvSpec& s = e.spec;
  env.observations(std::span<float>(e.obs_at(t), std::size_t(s.n_agents) * s.obs_dim));
  env.state(std::span<float>(e.state_at(t), std::size_t(s.state_dim)));
  env.avail_actions(std::span<std::uint8_t>(e.avail_at(t), std::size_t(s.n_agents) * s.n_actions));
}
}  // namespace

namespace {
// Adds the time since the last lap to one of the accumulators; free when not profiling.
class Laps {
 public:
  explicit Laps(RolloutTimes* t) : times_(t) {
    if (times_) last_ = std::chrono::steady_clock::now();
  }
  void env() { lap(&RolloutTimes::env_s); }
  void act() { lap(&RolloutTimes::act_s); }

 private:
  void lap(double RolloutTimes::*field) {
    if (!times_) return;
    const auto now = std::chrono::steady_clock::now();
    times_->*field += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  RolloutTimes* times_;
  std::chrono::steady_clock::time_point last_;
};
}  // namespace

int run_episode(envs::MultiAgentEnv& env, const RnnAgent& agent, Controller& controller,
                const RolloutOptions& options, std::mt19937_64& rng, Episode& episode) {
  Laps laps(options.times);
  episode.clear();
  const envs::EnvSpec& s = episode.spec;
  env.reset();
  controller.begin_episode();
  laps.env();
  int t = 0;
  bool done = false;
  while (!done) {
    if (t >= s.episode_limit)
      throw std::runtime_error("environment ran past its episode limit of " + std::to_string(s.episode_limit));
    record_observation(env, episode, t);
    laps.env();
    std::int32_t* acts = episode.actions_at(t);
    controller.select_actions(agent, episode.obs_at(t), episode.avail_at(t), options.epsilon, rng, acts);
    laps.act();
    const envs::StepResult r =
        env.step(std::span<const int>(reinterpret_cast<const int*>(acts), std::size_t(s.n_agents)));
    laps.env();
    episode.reward[std::size_t(t)] = r.reward;
    episode.episode_return += r.reward;
    done = r.terminated;
    episode.won = r.terminated && r.won;
    episode.terminated[std::size_t(t)] = r.terminated && !(r.time_limit && options.bootstrap_time_limit);
    ++t;
  }
  episode.length = t;
  record_observation(env, episode, t);
  laps.env();
  controller.select_actions(agent, episode.obs_at(t), episode.avail_at(t), options.epsilon, rng,
                            episode.actions_at(t));
  laps.act();
  return t;
}

TestInfo play_test_episodes(envs::MultiAgentEnv& env, const RnnAgent& agent, Controller& controller,
                            const RolloutOptions& options, std::mt19937_64& rng, Episode& episode, int n_episodes) {
  TestInfo r;
  r.episodes = n_episodes;
  if (n_episodes <= 0) return r;
  double s = 0.0, s2 = 0.0;
  for (int k = 0; k < n_episodes; ++k) {
    run_episode(env, agent, controller, options, rng, episode);
    s += episode.episode_return;
    s2 += double(episode.episode_return) * episode.episode_return;
    r.wins += episode.won ? 1 : 0;
  }
  r.return_mean = s / n_episodes;
  r.return_std = std::sqrt(std::max(0.0, s2 / n_episodes - r.return_mean * r.return_mean));
  return r;
}

}  // namespace spd::marl
