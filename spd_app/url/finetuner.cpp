#include "url/finetuner.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "envs/env_shape.hpp"
#include "marl/binary_io.hpp"

namespace spd::url {

Finetuner::Finetuner(std::unique_ptr<envs::MultiAgentEnv> env, std::unique_ptr<envs::MultiAgentEnv> test_env,
                     const marl::QmixConfig& qmix, const FinetuneConfig& config, std::vector<int> labels,
                     std::uint64_t seed)
    : env_(std::move(env)),
      test_env_(std::move(test_env)),
      spec_(envs::spec_of(env_, "Finetuner")),
      qmix_(qmix),
      cfg_(config),
      labels_(std::move(labels)),
      controller_(spec_, marl::agent_input_layout(spec_, qmix), qmix.rnn_hidden_dim),
      select_schedule_{config.select_epsilon_start, config.select_epsilon_finish, config.select_epsilon_anneal_time},
      main_schedule_{qmix.epsilon_start, qmix.epsilon_finish, qmix.epsilon_anneal_time},
      rng_(seed ^ 0x2545F4914F6CDD1Dull),
      test_rng_(seed ^ 0x9FB21C651E98DF25ull),
      episode_buf_(spec_) {
  if (!test_env_) throw std::invalid_argument("Finetuner: no test environment");
  const envs::EnvSpec& t = test_env_->spec();
  if (!envs::same_shape(t, spec_))
    throw std::invalid_argument("Finetuner: the test environment's shape differs from the training one");
  if (labels_.empty()) throw std::invalid_argument("Finetuner: no candidate team");
  qmix.validate();
  config.validate();
  for (std::size_t k = 0; k < labels_.size(); ++k) {
    teams_.emplace_back(spec_, qmix, seed * 1000003ull + k);
  }
  scores_.assign(labels_.size(), 0.0);
  if (labels_.size() == 1) chosen_ = 0;  // nothing to select: train the one team from the start
}

marl::QmixLearner& Finetuner::learner(int candidate) {
  marl::Team& t = teams_.at(std::size_t(candidate));
  if (!t.learner) throw std::logic_error("Finetuner: candidate " + std::to_string(candidate) + " was dropped");
  return *t.learner;
}

long long Finetuner::updates() const {
  long long n = dropped_updates_;
  for (const marl::Team& t : teams_)
    if (t.learner) n += t.learner->updates();
  return n;
}

int Finetuner::leader() const {
  if (chosen_ >= 0) return chosen_;
  int best = 0;
  for (int k = 1; k < candidates(); ++k)
    if (scores_[std::size_t(k)] > scores_[std::size_t(best)]) best = k;  // ties: the lowest index
  return best;
}

double Finetuner::epsilon() const {
  return selecting() ? select_schedule_.at(t_env_) : main_schedule_.at(t_env_ - main_start_t_);
}

void Finetuner::choose() {
  chosen_ = leader();
  for (int k = 0; k < candidates(); ++k) {
    if (k == chosen_) continue;
    marl::Team& t = teams_[std::size_t(k)];
    if (t.learner) dropped_updates_ += t.learner->updates();
    t.learner.reset();
    t.buffer.reset();
  }
  main_start_t_ = cfg_.judge_t;  // the reference measures phase 2 from judge_t, not from now
}

FinetuneEpisode Finetuner::train_episode() {
  FinetuneEpisode out;
  int next = chosen_ >= 0 ? chosen_ : (current_ + 1) % candidates();
  if (selecting() && t_env_ >= cfg_.judge_t && next == 0) {
    choose();
    next = chosen_;
    out.chose_now = true;
  }
  current_ = next;
  marl::Team& team = teams_[std::size_t(current_)];
  marl::RolloutOptions opt;
  opt.epsilon = epsilon();
  opt.bootstrap_time_limit = qmix_.bootstrap_time_limit;
  out.candidate = current_;
  out.steps = marl::run_episode(*env_, team.learner->agent(), controller_, opt, rng_, episode_buf_);
  out.env_return = episode_buf_.episode_return;
  out.won = episode_buf_.won;
  t_env_ += out.steps;
  ++episode_;
  team.buffer->insert(episode_buf_);
  if (team.buffer->can_sample(qmix_.batch_size)) {
    team.buffer->sample(qmix_.batch_size, rng_, batch_);
    out.stats = team.learner->train(batch_, episode_);
    out.trained = true;
  }
  return out;
}

std::vector<CandidateTest> Finetuner::test(int episodes) {
  std::vector<CandidateTest> out;
  marl::Episode ep(test_env_->spec());
  marl::Controller ctl(spec_, marl::agent_input_layout(spec_, qmix_), qmix_.rnn_hidden_dim);
  marl::RolloutOptions opt;  // greedy
  for (int k = 0; k < candidates(); ++k) {
    if (!teams_[std::size_t(k)].learner) continue;
    const marl::TestInfo played =
        marl::play_test_episodes(*test_env_, teams_[std::size_t(k)].learner->agent(), ctl, opt, test_rng_, ep, episodes);
    CandidateTest r;
    r.candidate = k;
    r.episodes = episodes;
    if (episodes > 0) {
      r.return_mean = played.return_mean;
      r.return_std = played.return_std;
      r.win_rate = double(played.wins) / episodes;
      if (selecting())
        scores_[std::size_t(k)] = cfg_.reward_alpha * scores_[std::size_t(k)] + (1.0 - cfg_.reward_alpha) * r.return_mean;
    }
    out.push_back(r);
  }
  tested_once_ = true;
  last_test_t_ = t_env_;
  return out;
}

void Finetuner::save(std::ostream& out) const {
  namespace bin = marl::bin;
  bin::write_tag(out, "spd.finetuner.v1");
  bin::write<std::int32_t>(out, candidates());
  for (int l : labels_) bin::write<std::int32_t>(out, l);
  bin::write<std::int32_t>(out, current_);
  bin::write<std::int32_t>(out, chosen_);
  bin::write<std::int64_t>(out, t_env_);
  bin::write<std::int64_t>(out, episode_);
  bin::write<std::int64_t>(out, last_test_t_);
  bin::write<std::int64_t>(out, main_start_t_);
  bin::write<std::int64_t>(out, dropped_updates_);
  bin::write<std::uint8_t>(out, tested_once_ ? 1 : 0);
  for (double s : scores_) bin::write<double>(out, s);
  bin::write_string(out, marl::bin::rng_text(rng_));
  bin::write_string(out, marl::bin::rng_text(test_rng_));
  bin::write_string(out, env_->rng_state());
  bin::write_string(out, test_env_->rng_state());
  for (const marl::Team& t : teams_) {
    bin::write<std::uint8_t>(out, t.learner ? 1 : 0);
    if (t.learner) t.save(out);
  }
}

void Finetuner::load(std::istream& in) {
  namespace bin = marl::bin;
  bin::expect_tag(in, "spd.finetuner.v1");
  const int n = bin::read<std::int32_t>(in, "candidate count");
  if (n != candidates())
    throw std::runtime_error("checkpoint holds " + std::to_string(n) + " candidate teams, this run " +
                             std::to_string(candidates()));
  for (int& l : labels_) l = bin::read<std::int32_t>(in, "candidate label");
  current_ = bin::read<std::int32_t>(in, "current candidate");
  chosen_ = bin::read<std::int32_t>(in, "chosen candidate");
  if (current_ < -1 || current_ >= n || chosen_ < -1 || chosen_ >= n)
    throw std::runtime_error("checkpoint: candidate index out of range");
  t_env_ = bin::read<std::int64_t>(in, "t_env");
  episode_ = bin::read<std::int64_t>(in, "episode");
  last_test_t_ = bin::read<std::int64_t>(in, "last test step");
  main_start_t_ = bin::read<std::int64_t>(in, "phase 2 start");
  dropped_updates_ = bin::read<std::int64_t>(in, "dropped updates");
  tested_once_ = bin::read<std::uint8_t>(in, "tested flag") != 0;
  for (double& s : scores_) s = bin::read<double>(in, "score");
  marl::bin::set_rng(rng_, bin::read_string(in, "finetuner rng"));
  marl::bin::set_rng(test_rng_, bin::read_string(in, "test rng"));
  env_->set_rng_state(bin::read_string(in, "env rng"));
  test_env_->set_rng_state(bin::read_string(in, "test env rng"));
  for (marl::Team& t : teams_) {
    if (bin::read<std::uint8_t>(in, "team flag") == 0) {
      t.learner.reset();
      t.buffer.reset();
      continue;
    }
    if (!t.learner) throw std::runtime_error("checkpoint: a dropped team is present");
    t.load(in);
  }
}

}  // namespace spd::url
