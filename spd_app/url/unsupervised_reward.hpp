#pragma once
// What SPD, DIAYN and WURL have in common for the pretraining loop: they see every step of every
// skill's episodes (positions of the synergy-graph nodes), and at the end of a segment of skill
// z's steps they write one pseudo-reward per step, or decline (too little data yet).
#include <iosfwd>
#include <memory>
#include <random>
#include <span>

#include "url/url_config.hpp"

namespace spd::url {

// Positions of one step: nodes x 2 floats (node-major: x0, y0, x1, y1, ...).
struct SegmentView {
  int steps = 0, nodes = 0;
  const float* positions = nullptr;  // steps x nodes x 2
};

struct RewardInfo {
  bool rewarded = false;   // false: not enough data; rewards untouched (zero)
  int nearest_skill = -1;  // k* (SPD, WURL)
  double d_sp = 0.0;       // SPD: matched sum to k*; WURL: transport cost to k*; DIAYN: mean log q
  double pseudo_return = 0.0;  // sum of the rewards written
};

class UnsupervisedReward {
 public:
  virtual ~UnsupervisedReward() = default;
  // Every recorded step of skill z (training and test episodes, as the reference).
  virtual void observe(int skill, std::span<const float> positions) = 0;
  // What segment_rewards needs built before its first call, from rng (DIAYN: the discriminator's
  // initial weights); a no-op afterwards.
  virtual void prepare(std::mt19937_64& rng) { (void)rng; }
  // Pseudo-rewards (beta_r already applied) for a finished segment of skill z into rewards
  // (segment.steps entries), after prepare(). Reads only other skills' data, never z's own, and
  // writes nothing shared: concurrent calls (each with its own rng) are safe while no other
  // member runs (the rounds schedule).
  virtual RewardInfo segment_rewards(int skill, const SegmentView& segment, std::span<float> rewards,
                                     std::mt19937_64& rng) const = 0;
  // Once per training episode after t_start (DIAYN: one discriminator update).
  virtual void end_of_episode(std::mt19937_64& rng) { (void)rng; }
  virtual void save(std::ostream& out) const = 0;
  virtual void load(std::istream& in) = 0;
};

// What every reward's constructor checks first (before any member is built, so a bad config is
// reported by its key): config is valid and names `algorithm` (`word`, e.g. "spd"), and graphs
// have nodes >= 1. Throws std::invalid_argument "<who>: ..." otherwise; returns config.
const UrlConfig& checked_reward_config(const UrlConfig& config, int nodes, Algorithm algorithm, const char* word,
                                       const char* who);

// The algorithm of config.algorithm for Z skills and graphs of `nodes` nodes.
std::unique_ptr<UnsupervisedReward> make_unsupervised_reward(const UrlConfig& config, int nodes);

}  // namespace spd::url
