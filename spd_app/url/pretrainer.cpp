#include "url/pretrainer.hpp"

#include <chrono>
#include <sstream>
#include <stdexcept>

#include "envs/env_shape.hpp"
#include "marl/binary_io.hpp"

namespace spd::url {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
const envs::EnvSpec& checked_spec(const std::unique_ptr<envs::MultiAgentEnv>& env) {
  const envs::EnvSpec& spec = envs::spec_of(env, "Pretrainer");
  if (env->synergy_nodes() < 2) throw std::invalid_argument("Pretrainer: the environment defines no synergy-graph nodes");
  return spec;
}
}  // namespace

Pretrainer::Pretrainer(std::unique_ptr<envs::MultiAgentEnv> env, const marl::QmixConfig& qmix, const UrlConfig& url,
                       std::uint64_t seed)
    : env_(std::move(env)),
      spec_(checked_spec(env_)),
      qmix_(qmix),
      url_(url),
      controller_(spec_, marl::agent_input_layout(spec_, qmix), qmix.rnn_hidden_dim),
      schedule_{qmix.epsilon_start, qmix.epsilon_finish, qmix.epsilon_anneal_time},
      rng_(seed ^ 0x5DEECE66Dull),
      episode_buf_(spec_) {
  url.validate();
  for (int z = 0; z < url.skills; ++z) {
    // Each skill its own initialisation, as Z independently constructed learners.
    skills_.emplace_back(spec_, qmix, seed * 1000003ull + std::uint64_t(z));
  }
  reward_ = make_unsupervised_reward(url, env_->synergy_nodes());
}

const marl::RnnAgent& Pretrainer::agent(int skill) const { return skills_.at(std::size_t(skill)).learner->agent(); }
marl::RnnAgent& Pretrainer::agent(int skill) { return skills_.at(std::size_t(skill)).learner->agent(); }
const marl::QmixLearner& Pretrainer::learner(int skill) const { return *skills_.at(std::size_t(skill)).learner; }

int Pretrainer::next_skill() {
  if (url_.skill_order == SkillOrder::Random)
    return std::uniform_int_distribution<int>(0, skills() - 1)(rng_);
  return (current_ + 1) % skills();
}

SkillEpisode Pretrainer::play(int skill, double epsilon, bool training) {
  SkillEpisode out;
  out.skill = skill;
  marl::RolloutTimes rt;
  marl::RolloutOptions opt;
  opt.epsilon = epsilon;
  opt.bootstrap_time_limit = qmix_.bootstrap_time_limit;
  opt.times = &rt;
  marl::Episode& ep = episode_buf_;
  out.steps = marl::run_episode(*env_, agent(skill), controller_, opt, rng_, ep);
  times_.env_s += rt.env_s;
  times_.act_s += rt.act_s;
  out.env_return = ep.episode_return;

  const double t0 = now_s();
  const int nodes = env_->synergy_nodes();
  const std::size_t per_step = std::size_t(nodes) * 2;
  positions_.resize(std::size_t(out.steps) * per_step);
  const std::size_t obs_floats = std::size_t(spec_.n_agents) * spec_.obs_dim;
  for (int t = 0; t < out.steps; ++t) {
    std::span<float> p(positions_.data() + std::size_t(t) * per_step, per_step);
    env_->synergy_positions(std::span<const float>(ep.obs_at(t), obs_floats), p);
    reward_->observe(skill, p);
  }
  // The pseudo-rewards replace the extrinsic reward (the reference's reward_scale is 0).
  std::fill(ep.reward.begin(), ep.reward.end(), 0.0f);
  bool any = false;
  double d_sp_sum = 0.0;
  int rewarded_segments = 0;
  const long long t_env_at_start = t_env_;
  if (t_env_at_start >= url_.t_start) {
    for (int begin = 0; begin < out.steps; begin += url_.max_segment) {
      const int len = std::min(url_.max_segment, out.steps - begin);
      SegmentView seg{len, nodes, positions_.data() + std::size_t(begin) * per_step};
      rewards_.assign(std::size_t(len), 0.0f);
      const RewardInfo info = reward_->segment_rewards(skill, seg, rewards_, rng_);
      if (!info.rewarded) continue;
      any = true;
      ++rewarded_segments;
      d_sp_sum += info.d_sp;
      out.reward.nearest_skill = info.nearest_skill;
      out.reward.pseudo_return += info.pseudo_return;
      for (int t = 0; t < len; ++t) ep.reward[std::size_t(begin + t)] = rewards_[std::size_t(t)];
    }
  }
  out.reward.rewarded = any;
  out.reward.d_sp = rewarded_segments > 0 ? d_sp_sum / rewarded_segments : 0.0;
  if (training && t_env_at_start >= url_.t_start) reward_->end_of_episode(rng_);
  times_.reward_s += now_s() - t0;
  return out;
}

SkillEpisode Pretrainer::train_episode() {
  current_ = next_skill();
  SkillEpisode out = play(current_, schedule_.at(t_env_), true);
  t_env_ += out.steps;
  ++episode_;
  marl::Team& s = skills_[std::size_t(current_)];
  if (out.reward.rewarded) {
    s.buffer->insert(episode_buf_);
    out.inserted = true;
  }
  if (s.buffer->can_sample(qmix_.batch_size)) {
    const double t0 = now_s();
    s.buffer->sample(qmix_.batch_size, rng_, batch_);
    out.stats = s.learner->train(batch_, episode_);
    out.trained = true;
    times_.learn_s += now_s() - t0;
  }
  return out;
}

std::vector<SkillEpisode> Pretrainer::test(int episodes) {
  std::vector<SkillEpisode> out;
  const int skill = current_ < 0 ? 0 : current_;
  for (int k = 0; k < episodes; ++k) out.push_back(play(skill, 0.0, false));
  tested_once_ = true;
  last_test_t_ = t_env_;
  return out;
}

void Pretrainer::save(std::ostream& out) const {
  marl::bin::write_tag(out, "spd.pretrainer.v1");
  marl::bin::write<std::int32_t>(out, skills());
  marl::bin::write<std::int32_t>(out, current_);
  marl::bin::write<std::int64_t>(out, t_env_);
  marl::bin::write<std::int64_t>(out, episode_);
  marl::bin::write<std::int64_t>(out, last_test_t_);
  marl::bin::write<std::uint8_t>(out, tested_once_ ? 1 : 0);
  marl::bin::write_string(out, marl::bin::rng_text(rng_));
  marl::bin::write_string(out, env_->rng_state());
  for (const marl::Team& s : skills_) s.save(out);
  reward_->save(out);
}

void Pretrainer::load(std::istream& in) {
  marl::bin::expect_tag(in, "spd.pretrainer.v1");
  const int z = marl::bin::read<std::int32_t>(in, "skill count");
  if (z != skills())
    throw std::runtime_error("checkpoint holds " + std::to_string(z) + " skills, the configuration " +
                             std::to_string(skills()));
  current_ = marl::bin::read<std::int32_t>(in, "current skill");
  t_env_ = marl::bin::read<std::int64_t>(in, "t_env");
  episode_ = marl::bin::read<std::int64_t>(in, "episode");
  last_test_t_ = marl::bin::read<std::int64_t>(in, "last test step");
  tested_once_ = marl::bin::read<std::uint8_t>(in, "tested flag") != 0;
  marl::bin::set_rng(rng_, marl::bin::read_string(in, "pretrainer rng"));
  env_->set_rng_state(marl::bin::read_string(in, "env rng"));
  for (marl::Team& s : skills_) s.load(in);
  reward_->load(in);
}

}  // namespace spd::url
