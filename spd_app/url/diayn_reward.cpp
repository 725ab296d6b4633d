#include "url/diayn_reward.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "marl/binary_io.hpp"
#include "url/sampling.hpp"

namespace spd::url {

namespace bin = spd::marl::bin;

DiaynDiscriminatorReward::DiaynDiscriminatorReward(const UrlConfig& config, int nodes)
    : config_(checked_reward_config(config, nodes, Algorithm::Diayn, "diayn", "DiaynDiscriminatorReward")), nodes_(nodes), cache_(2 * nodes, config.cache_size),
      last_loss_(std::numeric_limits<double>::quiet_NaN()) {}

DiaynDiscriminatorReward::DiaynDiscriminatorReward(const UrlConfig& config, int nodes, std::mt19937_64& init_rng) : DiaynDiscriminatorReward(config, nodes) {
  ensure_discriminator(init_rng);
}

Discriminator& DiaynDiscriminatorReward::ensure_discriminator(std::mt19937_64& rng) {
  if (!disc_) disc_ = std::make_unique<Discriminator>(2 * nodes_, config_.skills, config_.disc_hidden, config_.disc_lr, rng);
  return *disc_;
}

void DiaynDiscriminatorReward::observe(int skill, std::span<const float> positions) {
  if (skill < 0 || skill >= config_.skills) throw std::out_of_range("DiaynDiscriminatorReward::observe: skill " + std::to_string(skill));
  cache_.push(positions, skill);
}

RewardInfo DiaynDiscriminatorReward::segment_rewards(int skill, const SegmentView& segment, std::span<float> rewards,
                                                     std::mt19937_64&) const {
  if (skill < 0 || skill >= config_.skills)
    throw std::out_of_range("DiaynDiscriminatorReward::segment_rewards: skill " + std::to_string(skill));
  if (segment.nodes != nodes_ || segment.steps < 1 || segment.positions == nullptr ||
      rewards.size() != static_cast<std::size_t>(segment.steps))
    throw std::invalid_argument("DiaynDiscriminatorReward::segment_rewards: a segment of " + std::to_string(segment.steps) +
                                " steps, " + std::to_string(segment.nodes) + " nodes and " +
                                std::to_string(rewards.size()) + " reward slots (features have " +
                                std::to_string(nodes_) + " nodes)");
  if (!disc_) throw std::logic_error("DiaynDiscriminatorReward::segment_rewards before prepare(): no discriminator yet");
  const Discriminator& d = *disc_;
  const int T = segment.steps;
  const Eigen::Map<const nn::Matrix> x(segment.positions, T, 2 * nodes_);
  const std::vector<int> labels(static_cast<std::size_t>(T), skill);
  const auto logq = d.log_prob(x, labels);
  const double log_p = std::log(1.0 / double(config_.skills));
  const double floor = 10.0 * log_p;
  RewardInfo info;
  double sum_logq = 0.0, total = 0.0;
  for (int t = 0; t < T; ++t) {
    const double lq = logq[static_cast<std::size_t>(t)];
    sum_logq += lq;
    const double r = config_.diayn_reward == DiaynReward::Floored ? std::max(lq, floor) : lq - log_p;
    rewards[static_cast<std::size_t>(t)] = static_cast<float>(config_.beta_r * r);
    total += double(rewards[static_cast<std::size_t>(t)]);
  }
  info.rewarded = true;
  info.d_sp = sum_logq / double(T);
  info.pseudo_return = total;
  return info;
}

void DiaynDiscriminatorReward::end_of_episode(std::mt19937_64& rng) {
  Discriminator& d = ensure_discriminator(rng);
  const int b = config_.disc_batch;
  if (cache_.size() < b) return;
  const auto idx = sample_without_replacement(rng, cache_.size(), b);
  nn::Matrix x(b, 2 * nodes_);
  std::vector<int> labels(static_cast<std::size_t>(b));
  for (int i = 0; i < b; ++i) {
    const int r = idx[static_cast<std::size_t>(i)];
    const auto row = cache_.row(r);
    x.row(i) = Eigen::Map<const Eigen::RowVectorXf>(row.data(), static_cast<Eigen::Index>(row.size()));
    labels[static_cast<std::size_t>(i)] = cache_.label(r);
  }
  last_loss_ = d.fit_step(x, labels);
}

void DiaynDiscriminatorReward::save(std::ostream& out) const {
  bin::write_tag(out, "spd.url.diayn_reward.v1");
  bin::write<std::uint8_t>(out, disc_ ? 1 : 0);
  if (disc_) disc_->save(out);
  bin::write<double>(out, last_loss_);
  cache_.save(out);
}

void DiaynDiscriminatorReward::load(std::istream& in) {
  bin::expect_tag(in, "spd.url.diayn_reward.v1");
  const auto has = bin::read<std::uint8_t>(in, "the discriminator flag");
  if (has > 1) throw std::runtime_error("DIAYN checkpoint corrupt: discriminator flag " + std::to_string(has));
  std::unique_ptr<Discriminator> d;
  if (has) {
    // Built with throwaway weights of the right shape; load() overwrites them all.
    std::mt19937_64 scratch(0);
    d = std::make_unique<Discriminator>(2 * nodes_, config_.skills, config_.disc_hidden, config_.disc_lr, scratch);
    d->load(in);
  }
  const double loss = bin::read<double>(in, "the discriminator's last loss");
  RowFifo cache = cache_;
  cache.load(in);
  disc_ = std::move(d);
  last_loss_ = loss;
  cache_ = std::move(cache);
}

}  // namespace spd::url
