#pragma once
// DIAYN as the SPD reference runs it (docs/unsupervised-rewards.md, "DIAYN"): the feature of
// a step is the concatenation of the nodes' absolute positions; every observed step goes into
// one shared cache (capacity cache_size) of (skill, feature) pairs; after each training episode
// the discriminator takes one Adam step on disc_batch pairs drawn uniformly without
// replacement; the reward of a step of skill z is
//   Floored (reference): beta_r max(log q(z | s_t), 10 log(1/Z))
//   Paper (DIAYN):       beta_r (log q(z | s_t) - log(1/Z)).
#include <iosfwd>
#include <memory>
#include <random>
#include <span>

#include "url/discriminator.hpp"
#include "url/row_fifo.hpp"
#include "url/unsupervised_reward.hpp"

namespace spd::url {

class DiaynDiscriminatorReward final : public UnsupervisedReward {
 public:
  // The discriminator is initialised from the first generator it is handed (prepare or
  // end_of_episode), so its initial weights follow the run's seed.
  DiaynDiscriminatorReward(const UrlConfig& config, int nodes);
  // Initialised now from init_rng.
  DiaynDiscriminatorReward(const UrlConfig& config, int nodes, std::mt19937_64& init_rng);

  void observe(int skill, std::span<const float> positions) override;
  void prepare(std::mt19937_64& rng) override { ensure_discriminator(rng); }
  // Always rewards (d_sp = mean log q(z | s_t) over the segment, nearest_skill = -1); throws
  // std::logic_error before the discriminator exists (prepare).
  RewardInfo segment_rewards(int skill, const SegmentView& segment, std::span<float> rewards,
                             std::mt19937_64& rng) const override;
  // One discriminator step, skipped while the cache holds fewer than disc_batch pairs.
  void end_of_episode(std::mt19937_64& rng) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  const RowFifo& cache() const { return cache_; }
  // Null until initialised.
  const Discriminator* discriminator() const { return disc_.get(); }
  // The loss of the last discriminator step (NaN before the first).
  double last_loss() const { return last_loss_; }

 private:
  Discriminator& ensure_discriminator(std::mt19937_64& rng);
  UrlConfig config_;
  int nodes_;
  RowFifo cache_;
  std::unique_ptr<Discriminator> disc_;
  double last_loss_;
};

}  // namespace spd::url
