#pragma once
// pymarl's run_sequential for one QMIX team: play an episode, store it, take one gradient step
// when the buffer holds a batch, run greedy test episodes every test_interval environment
// steps. Holds no files: checkpoints are save()/load() of the whole state, so a resumed run
// continues exactly as an uninterrupted one.
#include <iosfwd>
#include <memory>
#include <random>

#include "envs/env.hpp"
#include "marl/controller.hpp"
#include "marl/qmix_learner.hpp"
#include "marl/runner.hpp"
#include "marl/team.hpp"

namespace spd::marl {

struct EpisodeInfo {
  int steps = 0;
  float episode_return = 0.0f;
  bool trained = false;  // a gradient step followed the episode
  bool won = false;      // the task's success (EnvSpec::reports_wins; football: our goal)
  TrainStats stats;      // of that step
};

class QmixTrainer {
 public:
  // env plays the training episodes, test_env the greedy tests (its own random stream, so tests
  // do not change what training sees).
  QmixTrainer(std::unique_ptr<envs::MultiAgentEnv> env, std::unique_ptr<envs::MultiAgentEnv> test_env,
              const QmixConfig& config, std::uint64_t seed);

  EpisodeInfo train_episode();
  // Greedy episodes of the current policy (epsilon 0), or with exploration, e.g. epsilon 1 for
  // a uniformly random policy's baseline.
  TestInfo test(int n_episodes, double epsilon = 0.0);
  // pymarl's cadence: a test is due when test_interval steps have passed since the last one
  // (and at step 0).
  bool test_due(long long test_interval) const;

  long long t_env() const { return t_env_; }
  long long episodes() const { return episode_; }
  double epsilon() const { return schedule_.at(t_env_); }
  int buffer_size() const { return team_.buffer->size(); }
  const envs::EnvSpec& spec() const { return spec_; }
  QmixLearner& learner() { return *team_.learner; }

  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  std::unique_ptr<envs::MultiAgentEnv> env_, test_env_;
  envs::EnvSpec spec_;
  QmixConfig cfg_;
  Team team_;
  Controller controller_;
  EpsilonSchedule schedule_;
  std::mt19937_64 rng_, test_rng_;
  Episode episode_buf_;
  Batch batch_;
  long long t_env_ = 0, episode_ = 0, last_test_t_ = 0;
  bool tested_once_ = false;
};

}  // namespace spd::marl
