#pragma once
// Downstream fine-tuning (the reference's url_load_run / url_load_runner; docs/reference-code.md,
// "Downstream fine-tuning"): a set of candidate teams, each a pretrained skill (or one fresh team
// for QMIX from scratch), trained with the task's reward. With several candidates a selection phase
// comes first: the candidates play in turn, each taking one QMIX update per own episode; every test
// phase runs greedy episodes of all of them and updates score_k <- alpha score_k + (1 - alpha) mean
// return; at the first round-robin turn of candidate 0 with t_env >= judge_t the best score wins,
// the others are dropped, and exploration restarts from qmix.epsilon_start (measured from judge_t).
// The winner keeps its replay buffer and trains alone until t_max. Counters are global, as in
// pretraining (epsilon, target copies every target_update_interval episodes of all candidates).
#include <iosfwd>
#include <memory>
#include <random>
#include <vector>

#include "envs/env.hpp"
#include "marl/controller.hpp"
#include "marl/qmix_learner.hpp"
#include "marl/runner.hpp"
#include "marl/team.hpp"
#include "url/finetune_config.hpp"

namespace spd::url {

struct FinetuneEpisode {
  int candidate = 0;          // index into the candidates
  int steps = 0;
  float env_return = 0.0f;
  bool won = false;
  bool trained = false;
  marl::TrainStats stats;
  bool chose_now = false;     // the selection ended just before this episode
};

struct CandidateTest {
  int candidate = 0;
  int episodes = 0;
  double return_mean = 0.0, return_std = 0.0, win_rate = 0.0;
};

class Finetuner {
 public:
  // One fresh learner per entry of `labels` (the pretrained skill numbers, for logs; -1 for a
  // team from scratch), each initialised from its own seed; load pretrained weights through
  // learner(k).start_from(...) before the first episode. env plays the training episodes,
  // test_env the greedy tests (its own random stream).
  Finetuner(std::unique_ptr<envs::MultiAgentEnv> env, std::unique_ptr<envs::MultiAgentEnv> test_env,
            const marl::QmixConfig& qmix, const FinetuneConfig& config, std::vector<int> labels, std::uint64_t seed);
  Finetuner(const Finetuner&) = delete;
  Finetuner& operator=(const Finetuner&) = delete;

  FinetuneEpisode train_episode();
  // Greedy episodes: every remaining candidate while selecting (and the scores are updated),
  // else the chosen one.
  std::vector<CandidateTest> test(int episodes);
  bool test_due(long long interval) const { return !tested_once_ || t_env_ - last_test_t_ >= interval; }

  int candidates() const { return static_cast<int>(teams_.size()); }
  int label(int candidate) const { return labels_.at(std::size_t(candidate)); }
  bool selecting() const { return chosen_ < 0; }
  int chosen() const { return chosen_; }  // candidate index; -1 while selecting
  // The candidate whose test results represent the run now: the chosen one, or the best-scored.
  int leader() const;
  const std::vector<double>& scores() const { return scores_; }
  long long t_env() const { return t_env_; }
  long long episodes() const { return episode_; }
  double epsilon() const;
  const envs::EnvSpec& spec() const { return spec_; }
  marl::QmixLearner& learner(int candidate);
  long long updates() const;  // gradient steps of all candidates

  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  void choose();

  std::unique_ptr<envs::MultiAgentEnv> env_, test_env_;
  envs::EnvSpec spec_;
  marl::QmixConfig qmix_;
  FinetuneConfig cfg_;
  std::vector<int> labels_;
  std::vector<marl::Team> teams_;  // a dropped team (the selection) holds nulls
  std::vector<double> scores_;
  marl::Controller controller_;
  marl::EpsilonSchedule select_schedule_, main_schedule_;
  std::mt19937_64 rng_, test_rng_;
  marl::Episode episode_buf_;
  marl::Batch batch_;
  int current_ = -1, chosen_ = -1;
  long long t_env_ = 0, episode_ = 0, last_test_t_ = 0, main_start_t_ = 0, dropped_updates_ = 0;
  bool tested_once_ = false;
};

}  // namespace spd::url
