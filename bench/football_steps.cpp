// Football environment throughput: uniformly random actions for all three agents, one thread,
// one environment, step() + observations() + state() per step, resets included.
//   build/release/bench/football_steps [STEPS per map style, default 300000]
// No GRF build exists on this machine to compare with; docs/football.md reports the numbers.
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "envs/football_env.hpp"

int main(int argc, char** argv) {
  using namespace spd::envs;
  const long total = argc > 1 ? std::atol(argv[1]) : 300000;
  if (total < 1) {
    std::fprintf(stderr, "football_steps: STEPS must be a positive integer\n");
    return 2;
  }
  for (const int style : {0, 6}) {
    FootballConfig config;
    config.map_style = style;
    FootballEnv env(config, 7);
    std::mt19937_64 rng(3);
    std::vector<float> obs(std::size_t(kFootballAgents) * kFootballObsDim), state(kFootballStateDim);
    long steps = 0, episodes = 0;
    const auto t0 = std::chrono::steady_clock::now();
    while (steps < total) {
      const std::array<int, 3> actions{int(rng() % 19), int(rng() % 19), int(rng() % 19)};
      const StepResult r = env.step(actions);
      env.observations(obs);
      env.state(state);
      ++steps;
      if (r.terminated) {
        env.reset();
        ++episodes;
      }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("map style %d: %.0f steps/s (%ld steps, %ld episodes, mean length %.1f)\n", style, double(steps) / s,
                steps, episodes, episodes > 0 ? double(steps) / double(episodes) : 0.0);
  }
  return 0;
}
