// Environment steps per second of spd_app's MPE predator-prey env, the C++ side of
// run_mpe_peer.sh (the peer is mpe_numpy_peer.py, PettingZoo 1.17's numpy code). Same work per
// step as the peer: SPD's variant (3 predators, 1 prey, 1 landmark, no velocities, 50-step
// episodes), random actions drawn before the clock starts, then step (world + all rewards),
// all observations and the state, resetting at the episode end.
//
//   mpe_steps_peer [--steps N] [--seed S]
// prints one human line and one JSON line.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "envs/mpe_tag.hpp"

int main(int argc, char** argv) {
  long long steps = 5'000'000;
  unsigned long long seed = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--steps") == 0 && i + 1 < argc) {
      steps = std::atoll(argv[++i]);
    } else if (std::strcmp(argv[i], "--seed") == 0 && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr, "usage: %s [--steps N] [--seed S]\n", argv[0]);
      return 2;
    }
  }
  if (steps < 1) {
    std::fprintf(stderr, "--steps must be >= 1\n");
    return 2;
  }

  spd::envs::MpeTagEnv env(spd::envs::spd_tag_preset(), seed);
  const spd::envs::EnvSpec& spec = env.spec();
  const auto n_agents = static_cast<std::size_t>(spec.n_agents);
  // A pool of random joint actions, cycled: drawing them is the learner's work, not the env's.
  constexpr std::size_t kPool = 1 << 16;
  std::vector<int> actions(kPool * n_agents);
  std::mt19937_64 rng(seed + 1);
  for (int& a : actions) a = static_cast<int>(rng() % 5);
  std::vector<float> obs(n_agents * static_cast<std::size_t>(spec.obs_dim));
  std::vector<float> state(static_cast<std::size_t>(spec.state_dim));

  double checksum = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long long t = 0; t < steps; ++t) {
    const std::size_t row = static_cast<std::size_t>(t) % kPool;
    const spd::envs::StepResult r =
        env.step(std::span<const int>(actions.data() + row * n_agents, n_agents));
    env.observations(obs);
    env.state(state);
    checksum += env.agent_rewards()[0] + obs[0] + state.back();
    if (r.terminated) env.reset();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rate = static_cast<double>(steps) / seconds;
  std::printf("C++ env: %lld steps in %.3f s: %.1f steps/s (checksum %.6g)\n", steps, seconds, rate,
              checksum);
  std::printf("{\"peer\": \"cpp\", \"steps\": %lld, \"seconds\": %.9g, \"steps_per_s\": %.9g}\n",
              steps, seconds, rate);
  return 0;
}
