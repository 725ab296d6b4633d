#include "url/finetuner.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "envs/env_shape.hpp"
#include "marl/binary_io.hpp"

namespace spd::url {

namespace {

namespace bin = marl::bin;

// A round's episode reports and a test phase's results, as the processes exchange them.
std::string encode_episodes(const std::vector<FinetuneEpisode>& episodes) {
  std::ostringstream out;
  bin::write_tag(out, "spd.finetune_episodes.v1");
  bin::write<std::uint64_t>(out, episodes.size());
  for (const FinetuneEpisode& e : episodes) {
    bin::write<std::int32_t>(out, e.candidate);
    bin::write<std::int32_t>(out, e.steps);
    bin::write<float>(out, e.env_return);
    bin::write<std::uint8_t>(out, std::uint8_t((e.won ? 1 : 0) | (e.trained ? 2 : 0)));
    marl::write_stats(out, e.stats);
  }
  return out.str();
}
std::vector<FinetuneEpisode> decode_episodes(const std::string& bytes) {
  std::istringstream in(bytes);
  bin::expect_tag(in, "spd.finetune_episodes.v1");
  // Each record holds at least 53 bytes (two int32, a float, the flags, five doubles).
  std::vector<FinetuneEpisode> out(bin::read_count(in, "the episode count", bytes.size() / 53));
  for (FinetuneEpisode& e : out) {
    e.candidate = bin::read<std::int32_t>(in, "the candidate");
    e.steps = bin::read<std::int32_t>(in, "the steps");
    e.env_return = bin::read<float>(in, "the return");
    const auto flags = bin::read<std::uint8_t>(in, "the episode flags");
    e.won = (flags & 1) != 0;
    e.trained = (flags & 2) != 0;
    e.stats = marl::read_stats(in);
  }
  return out;
}
std::string encode_tests(const std::vector<CandidateTest>& tests) {
  std::ostringstream out;
  bin::write_tag(out, "spd.candidate_tests.v1");
  bin::write<std::uint64_t>(out, tests.size());
  for (const CandidateTest& t : tests) {
    bin::write<std::int32_t>(out, t.candidate);
    bin::write<std::int32_t>(out, t.episodes);
    for (double v : {t.return_mean, t.return_std, t.win_rate}) bin::write<double>(out, v);
  }
  return out.str();
}
std::vector<CandidateTest> decode_tests(const std::string& bytes) {
  std::istringstream in(bytes);
  bin::expect_tag(in, "spd.candidate_tests.v1");
  std::vector<CandidateTest> out(bin::read_count(in, "the test count", bytes.size() / 32));  // 2 int32, 3 doubles
  for (CandidateTest& t : out) {
    t.candidate = bin::read<std::int32_t>(in, "the candidate");
    t.episodes = bin::read<std::int32_t>(in, "the episodes");
    for (double* v : {&t.return_mean, &t.return_std, &t.win_rate}) *v = bin::read<double>(in, "a test result");
  }
  return out;
}

}  // namespace

Finetuner::Finetuner(std::unique_ptr<envs::MultiAgentEnv> env, std::unique_ptr<envs::MultiAgentEnv> test_env,
                     const marl::QmixConfig& qmix, const FinetuneConfig& config, std::vector<int> labels,
                     std::uint64_t seed)
    : Finetuner(std::move(env), std::move(test_env), qmix, config, std::move(labels), seed, false, nullptr) {}

Finetuner::Finetuner(const EnvMaker& make_env, const marl::QmixConfig& qmix, const FinetuneConfig& config,
                     std::vector<int> labels, std::uint64_t seed, ProcessGroup* group)
    : Finetuner(make_env(seed), make_env(seed + 7919), qmix, config, std::move(labels), seed, true, group) {
  if (!rounds()) return;
  const marl::AgentInputLayout layout = marl::agent_input_layout(spec_, qmix);
  for (int k = 0; k < candidates(); ++k) {
    const std::uint64_t train = stream_seed(seed, k), test = stream_seed(seed ^ 0x9FB21C651E98DF25ull, k);
    for (auto [streams, s] : {std::pair{&train_streams_, train}, std::pair{&test_streams_, test}}) {
      std::unique_ptr<envs::MultiAgentEnv> e = make_env(s);
      if (!envs::same_shape(envs::spec_of(e, "Finetuner"), spec_))
        throw std::invalid_argument("Finetuner: candidate " + std::to_string(k) + "'s environment differs in shape");
      streams->emplace_back(std::move(e), spec_, layout, qmix.rnn_hidden_dim, s ^ 0x2545F4914F6CDD1Dull);
    }
    if (owner_of(k) == group_->rank()) owned_.push_back(k);
  }
  single_threaded_products();
}

Finetuner::Finetuner(std::unique_ptr<envs::MultiAgentEnv> env, std::unique_ptr<envs::MultiAgentEnv> test_env,
                     const marl::QmixConfig& qmix, const FinetuneConfig& config, std::vector<int> labels,
                     std::uint64_t seed, bool rounds_streams, ProcessGroup* group)
    : spec_(envs::spec_of(env, "Finetuner")),
      qmix_(qmix),
      cfg_(config),
      labels_(std::move(labels)),
      select_schedule_{config.select_epsilon_start, config.select_epsilon_finish, config.select_epsilon_anneal_time},
      main_schedule_{qmix.epsilon_start, qmix.epsilon_finish, qmix.epsilon_anneal_time} {
  if (!test_env) throw std::invalid_argument("Finetuner: no test environment");
  const envs::EnvSpec& t = test_env->spec();
  if (!envs::same_shape(t, spec_))
    throw std::invalid_argument("Finetuner: the test environment's shape differs from the training one");
  if (labels_.empty()) throw std::invalid_argument("Finetuner: no candidate team");
  qmix.validate();
  config.validate();
  if (rounds() && !rounds_streams)
    throw std::invalid_argument("Finetuner: finetune.schedule = rounds needs environments per candidate (the EnvMaker constructor)");
  if (!group) alone_ = std::make_unique<SingleProcess>();
  group_ = group ? group : alone_.get();
  const int R = group_->size();
  const std::string why = processes_problem(cfg_.schedule, "finetune.schedule", static_cast<int>(labels_.size()),
                                            "candidate", "the candidate teams", R,
                                            "Finetuner: " + std::to_string(R) + " processes");
  if (!why.empty()) throw std::invalid_argument(why);
  const marl::AgentInputLayout layout = marl::agent_input_layout(spec_, qmix);
  main_ = std::make_unique<SkillStream>(std::move(env), spec_, layout, qmix.rnn_hidden_dim, seed ^ 0x2545F4914F6CDD1Dull);
  test_ = std::make_unique<SkillStream>(std::move(test_env), spec_, layout, qmix.rnn_hidden_dim, seed ^ 0x9FB21C651E98DF25ull);
  for (std::size_t k = 0; k < labels_.size(); ++k) {
    teams_.emplace_back(spec_, qmix, seed * 1000003ull + k);
  }
  scores_.assign(labels_.size(), 0.0);
  team_updates_.assign(labels_.size(), 0);
  if (labels_.size() == 1) chosen_ = 0;  // nothing to select: train the one team from the start
}

Finetuner::~Finetuner() = default;

marl::QmixLearner& Finetuner::learner(int candidate) {
  marl::Team& t = teams_.at(std::size_t(candidate));
  if (!t.learner) throw std::logic_error("Finetuner: candidate " + std::to_string(candidate) + " was dropped");
  return *t.learner;
}

long long Finetuner::updates() const {
  long long n = dropped_updates_;
  for (std::size_t k = 0; k < teams_.size(); ++k)
    if (teams_[k].learner) n += team_updates_[k];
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
  chosen_ = leader();  // the same on every process: the scores are
  if (rounds() && group_->size() > 1) {
    // Rank 0 takes every candidate's state (the dropped ones' streams stay in its checkpoints),
    // then hands the chosen one to every process, which all train it alike from here on.
    gather_candidates();
    std::string bytes;
    if (group_->rank() == 0) {
      std::ostringstream out;
      write_candidate(out, chosen_);
      bytes = out.str();
    }
    bytes = group_->broadcast(bytes, 0);
    if (group_->rank() != 0) {
      std::istringstream in(bytes);
      read_candidate(in, chosen_);
    }
  }
  for (int k = 0; k < candidates(); ++k) {
    if (k == chosen_) continue;
    marl::Team& t = teams_[std::size_t(k)];
    if (t.learner) dropped_updates_ += team_updates_[std::size_t(k)];
    t.learner.reset();
    t.buffer.reset();
  }
  main_start_t_ = cfg_.judge_t;  // the reference measures phase 2 from judge_t, not from now
}

FinetuneEpisode Finetuner::play_and_learn(int k, double epsilon, long long episode_number, SkillStream& s) {
  FinetuneEpisode out;
  marl::Team& team = teams_[std::size_t(k)];
  marl::RolloutOptions opt;
  opt.epsilon = epsilon;
  opt.bootstrap_time_limit = qmix_.bootstrap_time_limit;
  out.candidate = k;
  out.steps = marl::run_episode(*s.env, team.learner->agent(), s.controller, opt, s.rng, s.episode);
  out.env_return = s.episode.episode_return;
  out.won = s.episode.won;
  team.buffer->insert(s.episode);
  if (const auto stats = team.update_if_ready(qmix_.batch_size, s.rng, s.batch, episode_number)) {
    out.stats = *stats;
    out.trained = true;
  }
  return out;
}

FinetuneEpisode Finetuner::train_episode() {
  if (rounds() && selecting()) throw std::logic_error("Finetuner::train_episode: a rounds selection plays train_step");
  bool chose_now = false;
  int next = chosen_ >= 0 ? chosen_ : (current_ + 1) % candidates();
  if (selecting() && t_env_ >= cfg_.judge_t && next == 0) {
    choose();
    next = chosen_;
    chose_now = true;
  }
  current_ = next;
  const double eps = epsilon();
  ++episode_;
  FinetuneEpisode out = play_and_learn(current_, eps, episode_, rounds() ? train_streams_[std::size_t(current_)] : *main_);
  out.chose_now = chose_now;
  t_env_ += out.steps;
  if (out.trained) ++team_updates_[std::size_t(current_)];
  return out;
}

std::vector<FinetuneEpisode> Finetuner::train_step() {
  if (!rounds()) return {train_episode()};
  bool chose_now = false;
  if (selecting() && t_env_ >= cfg_.judge_t) {  // the first round to start past judge_t
    choose();
    chose_now = true;
  }
  if (!selecting()) {
    FinetuneEpisode e = train_episode();
    e.chose_now = e.chose_now || chose_now;
    return {e};
  }
  const int K = candidates();
  const double eps = epsilon();
  std::vector<FinetuneEpisode> mine(owned_.size());
  for_each_parallel(static_cast<int>(owned_.size()), cfg_.workers, [&](int i) {
    const int k = owned_[std::size_t(i)];
    mine[std::size_t(i)] = play_and_learn(k, eps, episode_ + k + 1, train_streams_[std::size_t(k)]);
  });
  std::vector<FinetuneEpisode> out(static_cast<std::size_t>(K));
  std::vector<bool> seen(static_cast<std::size_t>(K), false);
  for (const std::string& part : group_->allgather(encode_episodes(mine)))
    for (const FinetuneEpisode& e : decode_episodes(part)) {
      if (e.candidate < 0 || e.candidate >= K || seen[std::size_t(e.candidate)] || e.steps < 1)
        throw std::runtime_error("Finetuner: a round's exchange holds a bad or repeated episode of candidate " +
                                 std::to_string(e.candidate));
      seen[std::size_t(e.candidate)] = true;
      out[std::size_t(e.candidate)] = e;
    }
  for (const FinetuneEpisode& e : out) {
    t_env_ += e.steps;
    if (e.trained) ++team_updates_[std::size_t(e.candidate)];
  }
  episode_ += K;
  current_ = K - 1;
  return out;
}

CandidateTest Finetuner::test_candidate(int k, int episodes, SkillStream& s) const {
  marl::RolloutOptions opt;  // greedy
  const marl::TestInfo played =
      marl::play_test_episodes(*s.env, teams_[std::size_t(k)].learner->agent(), s.controller, opt, s.rng, s.episode, episodes);
  CandidateTest r;
  r.candidate = k;
  r.episodes = episodes;
  if (episodes > 0) {
    r.return_mean = played.return_mean;
    r.return_std = played.return_std;
    r.win_rate = double(played.wins) / episodes;
  }
  return r;
}

std::vector<CandidateTest> Finetuner::test(int episodes) {
  std::vector<int> playing;
  for (int k = 0; k < candidates(); ++k)
    if (teams_[std::size_t(k)].learner) playing.push_back(k);
  std::vector<CandidateTest> out(playing.size());
  if (rounds() && selecting()) {  // each process tests the candidates it plays; all get every result
    std::vector<int> mine;
    for (const int k : owned_)
      if (teams_[std::size_t(k)].learner) mine.push_back(k);
    std::vector<CandidateTest> tested(mine.size());
    for_each_parallel(static_cast<int>(mine.size()), cfg_.workers, [&](int i) {
      const int k = mine[std::size_t(i)];
      tested[std::size_t(i)] = test_candidate(k, episodes, test_streams_[std::size_t(k)]);
    });
    std::vector<bool> seen(playing.size(), false);
    for (const std::string& part : group_->allgather(encode_tests(tested)))
      for (const CandidateTest& t : decode_tests(part)) {
        const auto at = std::find(playing.begin(), playing.end(), t.candidate);
        if (at == playing.end() || seen[std::size_t(at - playing.begin())])
          throw std::runtime_error("Finetuner: a test exchange holds a bad or repeated candidate " + std::to_string(t.candidate));
        seen[std::size_t(at - playing.begin())] = true;
        out[std::size_t(at - playing.begin())] = t;
      }
  } else if (rounds()) {  // the chosen candidate, held by every process
    for (std::size_t i = 0; i < playing.size(); ++i)
      out[i] = test_candidate(playing[i], episodes, test_streams_[std::size_t(playing[i])]);
  } else {
    for (std::size_t i = 0; i < playing.size(); ++i) out[i] = test_candidate(playing[i], episodes, *test_);
  }
  if (selecting() && episodes > 0)
    for (const CandidateTest& r : out)
      scores_[std::size_t(r.candidate)] =
          cfg_.reward_alpha * scores_[std::size_t(r.candidate)] + (1.0 - cfg_.reward_alpha) * r.return_mean;
  tested_once_ = true;
  last_test_t_ = t_env_;
  return out;
}

void Finetuner::write_candidate(std::ostream& out, int k) const {
  teams_[std::size_t(k)].save(out);
  for (const SkillStream* st : {&train_streams_[std::size_t(k)], &test_streams_[std::size_t(k)]}) {
    marl::bin::write_string(out, marl::bin::rng_text(st->rng));
    marl::bin::write_string(out, st->env->rng_state());
  }
}

void Finetuner::read_candidate(std::istream& in, int k) {
  teams_[std::size_t(k)].load(in);
  for (SkillStream* st : {&train_streams_[std::size_t(k)], &test_streams_[std::size_t(k)]}) {
    marl::bin::set_rng(st->rng, marl::bin::read_string(in, "candidate rng"));
    st->env->set_rng_state(marl::bin::read_string(in, "candidate env rng"));
  }
}

void Finetuner::collect_candidates() {
  if (group_->size() > 1 && selecting()) gather_candidates();  // once chosen, every process holds the team
}

void Finetuner::gather_candidates() {
  std::ostringstream mine;
  marl::bin::write<std::int32_t>(mine, static_cast<std::int32_t>(owned_.size()));
  for (const int k : owned_) {
    marl::bin::write<std::int32_t>(mine, k);
    write_candidate(mine, k);
  }
  const std::vector<std::string> parts = group_->gather(mine.str(), 0);
  if (group_->rank() != 0) return;
  for (std::size_t r = 1; r < parts.size(); ++r) {
    std::istringstream in(parts[r]);
    const int n = marl::bin::read<std::int32_t>(in, "the candidate count of a process");
    for (int i = 0; i < n; ++i) {
      const int k = marl::bin::read<std::int32_t>(in, "a candidate");
      if (k < 0 || k >= candidates() || owner_of(k) != int(r))
        throw std::runtime_error("Finetuner: process " + std::to_string(r) + " sent candidate " + std::to_string(k) +
                                 ", which it does not play");
      read_candidate(in, k);
    }
  }
}

void Finetuner::save(std::ostream& out) const {
  // Sequential keeps the layout it always had; rounds adds every candidate's streams at the end.
  bin::write_tag(out, rounds() ? "spd.finetuner.rounds.v1" : "spd.finetuner.v1");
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
  bin::write_string(out, marl::bin::rng_text(main_->rng));
  bin::write_string(out, marl::bin::rng_text(test_->rng));
  bin::write_string(out, main_->env->rng_state());
  bin::write_string(out, test_->env->rng_state());
  for (const marl::Team& t : teams_) {
    bin::write<std::uint8_t>(out, t.learner ? 1 : 0);
    if (t.learner) t.save(out);
  }
  for (std::size_t k = 0; k < train_streams_.size(); ++k)
    for (const SkillStream* st : {&train_streams_[k], &test_streams_[k]}) {
      bin::write_string(out, marl::bin::rng_text(st->rng));
      bin::write_string(out, st->env->rng_state());
    }
}

void Finetuner::load(std::istream& in) {
  bin::expect_tag(in, rounds() ? "spd.finetuner.rounds.v1" : "spd.finetuner.v1");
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
  marl::bin::set_rng(main_->rng, bin::read_string(in, "finetuner rng"));
  marl::bin::set_rng(test_->rng, bin::read_string(in, "test rng"));
  main_->env->set_rng_state(bin::read_string(in, "env rng"));
  test_->env->set_rng_state(bin::read_string(in, "test env rng"));
  for (marl::Team& t : teams_) {
    if (bin::read<std::uint8_t>(in, "team flag") == 0) {
      t.learner.reset();
      t.buffer.reset();
      continue;
    }
    if (!t.learner) throw std::runtime_error("checkpoint: a dropped team is present");
    t.load(in);
  }
  for (std::size_t k = 0; k < teams_.size(); ++k)
    team_updates_[k] = teams_[k].learner ? teams_[k].learner->updates() : 0;
  for (std::size_t k = 0; k < train_streams_.size(); ++k)
    for (SkillStream* st : {&train_streams_[k], &test_streams_[k]}) {
      marl::bin::set_rng(st->rng, bin::read_string(in, "candidate rng"));
      st->env->set_rng_state(bin::read_string(in, "candidate env rng"));
    }
}

}  // namespace spd::url
