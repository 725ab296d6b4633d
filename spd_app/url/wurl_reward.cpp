#include "url/wurl_reward.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "marl/binary_io.hpp"
#include "url/sliced_transport.hpp"

namespace spd::url {

namespace bin = spd::marl::bin;

WurlReward::WurlReward(const UrlConfig& config, int nodes)
    : config_(checked_reward_config(config, nodes, Algorithm::Wurl, "wurl", "WurlReward")), nodes_(nodes), caches_(config.skills, 2 * nodes, config.cache_size) {}

void WurlReward::observe(int skill, std::span<const float> positions) { caches_.push(skill, positions); }

RewardInfo WurlReward::segment_rewards(int skill, const SegmentView& segment, std::span<float> rewards,
                                       std::mt19937_64& rng) const {
  if (skill < 0 || skill >= config_.skills)
    throw std::out_of_range("WurlReward::segment_rewards: skill " + std::to_string(skill));
  if (segment.nodes != nodes_ || segment.steps < 1 || segment.positions == nullptr ||
      rewards.size() != static_cast<std::size_t>(segment.steps))
    throw std::invalid_argument("WurlReward::segment_rewards: a segment of " + std::to_string(segment.steps) +
                                " steps, " + std::to_string(segment.nodes) + " nodes and " +
                                std::to_string(rewards.size()) + " reward slots (features have " +
                                std::to_string(nodes_) + " nodes)");
  RewardInfo info;
  const int B = config_.target_batch, T = segment.steps, dim = 2 * nodes_;
  for (int k = 0; k < config_.skills; ++k)
    if (k != skill && caches_.size(k) < B) return info;

  const std::span<const float> source(segment.positions, static_cast<std::size_t>(T) * static_cast<std::size_t>(dim));
  std::vector<float> target;
  std::vector<std::vector<double>> costs(static_cast<std::size_t>(config_.skills));
  int best = -1;
  double best_sum = std::numeric_limits<double>::infinity();
  for (int k = 0; k < config_.skills; ++k) {
    if (k == skill) continue;
    target.clear();
    caches_.target_batch(k, B, config_.target_sampling, rng, target);
    const auto dirs = random_unit_directions(rng, config_.wurl_projections, dim);
    auto& c = costs[static_cast<std::size_t>(k)];
    c.assign(static_cast<std::size_t>(T), 0.0);
    sliced_transport_costs(source, T, target, B, dim, dirs, c,
                           config_.wurl_rewards == WurlRewards::Reference ? SlicedCostOrder::Gather
                                                                          : SlicedCostOrder::Aligned);
    double s = 0.0;
    for (const double x : c) s += x;
    if (s < best_sum) {
      best_sum = s;
      best = k;
    }
  }
  // The reference always applies norm_scale = B / T here (whatever norm_reward says).
  const double scale = config_.beta_r * double(B) / double(T);
  double total = 0.0;
  const auto& c = costs[static_cast<std::size_t>(best)];
  for (int t = 0; t < T; ++t) {
    rewards[static_cast<std::size_t>(t)] = static_cast<float>(scale * c[static_cast<std::size_t>(t)]);
    total += double(rewards[static_cast<std::size_t>(t)]);
  }
  info.rewarded = true;
  info.nearest_skill = best;
  info.d_sp = best_sum;
  info.pseudo_return = total;
  return info;
}

void WurlReward::save(std::ostream& out) const {
  bin::write_tag(out, "spd.url.wurl_reward.v1");
  caches_.save(out);
}

void WurlReward::load(std::istream& in) {
  bin::expect_tag(in, "spd.url.wurl_reward.v1");
  caches_.load(in);
}

}  // namespace spd::url
