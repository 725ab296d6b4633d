#pragma once
// One episode in one environment, recorded as pymarl's episode runner records it: at each step
// the pre-transition data (obs, state, avail), the actions, the team reward and the stored
// terminal flag; after the last step the final obs/state/avail and one more action.
#include <random>

#include "envs/env.hpp"
#include "marl/controller.hpp"

namespace spd::marl {

// Seconds spent in the environment (reset, step, observations) and in acting (the agent
// network and action selection), accumulated when a RolloutTimes is given.
struct RolloutTimes {
  double env_s = 0.0, act_s = 0.0;
};

struct RolloutOptions {
  double epsilon = 0.0;               // exploration for this episode (0 for greedy tests)
  bool bootstrap_time_limit = false;  // store time-limit ends as non-terminal
  RolloutTimes* times = nullptr;      // optional profiling
};

// Resets env, plays one episode with the agent and fills `episode` (cleared first).
// Returns the number of environment steps taken.
int run_episode(envs::MultiAgentEnv& env, const RnnAgent& agent, Controller& controller,
                const RolloutOptions& options, std::mt19937_64& rng, Episode& episode);

// What a test phase reports of its episodes.
struct TestInfo {
  int episodes = 0;
  double return_mean = 0.0, return_std = 0.0;  // population std; both 0 when episodes <= 0
  int wins = 0;  // episodes won (0 where the environment reports no wins)
};

// n_episodes episodes played one after another with run_episode (episode is scratch space).
TestInfo play_test_episodes(envs::MultiAgentEnv& env, const RnnAgent& agent, Controller& controller,
                            const RolloutOptions& options, std::mt19937_64& rng, Episode& episode, int n_episodes);

}  // namespace spd::marl
