#pragma once
// WURL's pseudo-reward as the SPD reference runs it (docs/unsupervised-rewards.md, "WURL"):
// the feature of a step is the concatenation of the nodes' absolute positions; a segment of
// skill z (T features) is compared with the target batch (B features) of every other skill k by
// the sliced transport estimator (sliced_transport.hpp) with wurl_projections fresh directions
// per k, k* = argmin_k sum_t cost[k, t] and r_t = beta_r (B / T) cost[k*, t].
#include <iosfwd>
#include <random>
#include <span>
#include <vector>

#include "url/graph_cache.hpp"
#include "url/unsupervised_reward.hpp"

namespace spd::url {

class WurlReward final : public UnsupervisedReward {
 public:
  WurlReward(const UrlConfig& config, int nodes);

  void observe(int skill, std::span<const float> positions) override;
  // Declines when any other skill has fewer than B features (the reference's ragged batch).
  // T > B is fine for this estimator. d_sp = sum_t cost[k*, t] (before beta_r and B/T).
  RewardInfo segment_rewards(int skill, const SegmentView& segment, std::span<float> rewards,
                             std::mt19937_64& rng) const override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  const SkillCaches& caches() const { return caches_; }

 private:
  UrlConfig config_;
  int nodes_;
  SkillCaches caches_;
};

}  // namespace spd::url
