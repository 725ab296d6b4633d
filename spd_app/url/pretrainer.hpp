#pragma once
// Algorithm 1 of the SPD paper as the reference code runs it (docs/reference-code.md,
// "Pretraining loop"): Z separate joint policies (agent, mixer, optimiser, replay buffer each),
// visited in turn; each episode's steps feed the unsupervised reward's caches; before t_start
// episodes only fill the caches; afterwards every segment (the whole episode in MPE) gets per-step
// pseudo-rewards, the rewarded episode enters its skill's buffer, and that skill takes one QMIX
// update. Exploration, t_start and target updates use the global counters shared by all skills.
#include <iosfwd>
#include <memory>
#include <random>
#include <vector>

#include "envs/env.hpp"
#include "marl/controller.hpp"
#include "marl/qmix_learner.hpp"
#include "marl/runner.hpp"
#include "marl/team.hpp"
#include "url/unsupervised_reward.hpp"

namespace spd::url {

// Where the time of pretraining goes (seconds, accumulated).
struct PretrainTimes {
  double env_s = 0.0, act_s = 0.0, reward_s = 0.0, learn_s = 0.0;
};

struct SkillEpisode {
  int skill = 0;
  int steps = 0;
  float env_return = 0.0f;   // the extrinsic reward (not learned from)
  RewardInfo reward;         // of the episode's segments (d_sp averaged, pseudo_return summed)
  bool inserted = false;     // entered the skill's replay buffer
  bool trained = false;      // one QMIX update followed
  marl::TrainStats stats;
};

class Pretrainer {
 public:
  Pretrainer(std::unique_ptr<envs::MultiAgentEnv> env, const marl::QmixConfig& qmix, const UrlConfig& url,
             std::uint64_t seed);
  Pretrainer(const Pretrainer&) = delete;
  Pretrainer& operator=(const Pretrainer&) = delete;

  // The next skill plays one exploring episode; rewards, buffer insertion and one update.
  SkillEpisode train_episode();
  // Greedy episodes of the skill that played last (the reference tests the current skill only);
  // they feed the caches too and their pseudo-rewards are computed for the log.
  std::vector<SkillEpisode> test(int episodes);
  bool test_due(long long interval) const { return !tested_once_ || t_env_ - last_test_t_ >= interval; }

  int skills() const { return static_cast<int>(skills_.size()); }
  long long t_env() const { return t_env_; }
  long long episodes() const { return episode_; }
  double epsilon() const { return schedule_.at(t_env_); }
  const marl::RnnAgent& agent(int skill) const;
  marl::RnnAgent& agent(int skill);
  // A skill's whole learner (agent, mixer, targets, optimiser): what fine-tuning starts from.
  const marl::QmixLearner& learner(int skill) const;
  const envs::EnvSpec& spec() const { return spec_; }
  const PretrainTimes& times() const { return times_; }

  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  SkillEpisode play(int skill, double epsilon, bool training);
  int next_skill();

  std::unique_ptr<envs::MultiAgentEnv> env_;
  envs::EnvSpec spec_;
  marl::QmixConfig qmix_;
  UrlConfig url_;
  std::vector<marl::Team> skills_;
  std::unique_ptr<UnsupervisedReward> reward_;
  marl::Controller controller_;
  marl::EpsilonSchedule schedule_;
  std::mt19937_64 rng_;
  marl::Episode episode_buf_;
  marl::Batch batch_;
  std::vector<float> positions_, rewards_;
  PretrainTimes times_;
  int current_ = -1;  // round robin starts at skill 0
  long long t_env_ = 0, episode_ = 0, last_test_t_ = 0;
  bool tested_once_ = false;
};

}  // namespace spd::url
