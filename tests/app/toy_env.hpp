#pragma once
// A tiny cooperative game for the QMIX tests: n agents, `steps` steps per episode, observation =
// (step / steps, agent id one-hot-free scalar, a per-episode random cue in {-1, 1}); the team gets
// reward 1 at a step when every agent picks the action that matches the cue (action 1 for +1,
// action 2 for -1), else 0. A greedy optimal team earns `steps` per episode, random play about
// steps / 3^n. Action 0 is unavailable to agent 0, to exercise availability masks.
#include <random>
#include <sstream>

#include "envs/env.hpp"
#include "envs/generator.hpp"

namespace spd::test {

class CueGame final : public envs::MultiAgentEnv {
 public:
  CueGame(int n_agents, int steps, std::uint64_t seed) : rng_(seed) {
    spec_ = {n_agents, 3, 3, 3 * n_agents, steps};
  }
  const envs::EnvSpec& spec() const override { return spec_; }
  void seed(std::uint64_t s) override { rng_.seed(s); }
  void reset() override {
    t_ = 0;
    cue_ = std::uniform_int_distribution<int>(0, 1)(rng_) ? 1.0f : -1.0f;
  }
  envs::StepResult step(std::span<const int> actions) override {
    const int want = cue_ > 0 ? 1 : 2;
    bool all = true;
    for (int a : actions) all = all && a == want;
    ++t_;
    envs::StepResult r;
    r.reward = all ? 1.0f : 0.0f;
    r.terminated = t_ >= spec_.episode_limit;
    r.time_limit = r.terminated;
    return r;
  }
  void observations(std::span<float> out) const override {
    for (int i = 0; i < spec_.n_agents; ++i) {
      out[std::size_t(i) * 3 + 0] = float(t_) / float(spec_.episode_limit);
      out[std::size_t(i) * 3 + 1] = float(i) / float(spec_.n_agents);
      out[std::size_t(i) * 3 + 2] = cue_;
    }
  }
  void state(std::span<float> out) const override {
    observations(out.subspan(0, std::size_t(spec_.n_agents) * 3));
  }
  void avail_actions(std::span<std::uint8_t> out) const override {
    for (auto& a : out) a = 1;
    out[0] = 0;
  }
  std::string rng_state() const override { return envs::generator_text(rng_); }
  void set_rng_state(const std::string& st) override { rng_ = envs::parse_generator_text(st, "CueGame"); }

 private:
  envs::EnvSpec spec_;
  std::mt19937_64 rng_;
  int t_ = 0;
  float cue_ = 1.0f;
};

}  // namespace spd::test
