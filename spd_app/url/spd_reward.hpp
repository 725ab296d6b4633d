#pragma once
// SPD's pseudo-reward (paper Eq. 3-5 and 7; docs/unsupervised-rewards.md, "SPD"): the T
// graphs of a segment of skill z against the target batch (B graphs) of every other skill k:
// pairwise GW values d_gw[k, t, b] (proximal solver), optimal injective matching rho_k by
// rectangular assignment, S_k = sum_t d_gw[k, t, rho_k(t)], k* = argmin_k S_k, and
// r_t = beta_r d_gw[k*, t, rho_k*(t)]. Ablations: sparse return, identity matching,
// a matching from a solver with fewer outer iterations, root GW values. Options: the
// reference's GW numerics and batch-wide stopping, graphs divided by their mean distance (see
// docs/unsupervised-rewards.md).
#include <iosfwd>
#include <mutex>
#include <random>
#include <span>
#include <vector>

#include <gwot/graph_set.hpp>
#include "url/graph_cache.hpp"
#include "url/synergy_graph.hpp"
#include "url/unsupervised_reward.hpp"

namespace spd::url {

// The gwot options of UrlConfig's solver parameters and ablations.
gwot::GraphSetOptions spd_graph_set_options(const UrlConfig& config);

class SpdReward final : public UnsupervisedReward {
 public:
  // config must be valid (UrlConfig::validate); nodes in [1, 16] (gwot's batched solver).
  SpdReward(const UrlConfig& config, int nodes, SynergyFunction zeta = euclidean_synergy);

  void observe(int skill, std::span<const float> positions) override;
  // Declines (rewarded = false, rewards left as they are) when T > B or when any other skill
  // has fewer than B graphs: the reference fails on both (ragged shapes, or an assignment that
  // cannot give every step its own match) and gives the segment no reward.
  RewardInfo segment_rewards(int skill, const SegmentView& segment, std::span<float> rewards,
                             std::mt19937_64& rng) const override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  const SkillCaches& caches() const { return caches_; }
  // The gwot result of the last rewarded segment (its k indexes the other skills in
  // increasing skill order, z left out), for diagnostics and tests; a copy, as concurrent calls
  // of segment_rewards replace it.
  gwot::GraphSetResult<double> last_result() const;

 private:
  UrlConfig config_;
  int nodes_;
  SynergyFunction zeta_;
  gwot::GraphSetOptions options_;
  SkillCaches caches_;
  std::vector<float> graph_;  // observe()'s scratch
  mutable std::mutex last_mutex_;
  mutable gwot::GraphSetResult<double> last_;
};

}  // namespace spd::url
