#pragma once
// Unsupervised pretraining (SPD, DIAYN, WURL): defaults of the SPD code for MPE
// (docs/reference-code.md, "Hyperparameters"; docs/unsupervised-rewards.md). Plain data.
#include <string>

#include "common/validity.hpp"

namespace spd::url {

enum class Algorithm { Spd, Diayn, Wurl };
enum class SkillOrder { RoundRobin, Random };        // which skill plays the next episode
// Sequential: one skill's episode at a time (the reference). Rounds: every skill plays one episode
// against the caches as the previous round left them, in parallel (docs/spd_app.md, "Skills in
// parallel"); identical results for any number of workers and processes.
enum class SkillSchedule { Sequential, Rounds };
enum class TargetSampling { Recent, Uniform };       // the target batch of another skill
enum class GwValue { Squared, Root };                 // d_gw as the reference (squared) or its root
enum class DiaynReward { Floored, Paper };            // max(log q, 10 log(1/Z)) or log q - log p(z)
// SPD's GW solver numerics: gwot's safe exp and log-domain re-solve, or the reference's plain exp
// with +1e-10 guards, under which pairs of large graphs collapse to d_gw = 0
// (docs/unsupervised-rewards.md, "GW numerics").
enum class GwNumerics { Safe, Reference };
enum class GwStopping { PerProblem, BatchWide };      // each GW problem stops alone, or the batch together
enum class WurlRewards { Aligned, Reference };        // per-step WURL costs in step order, or the reference's gather order
enum class GraphScale { None, MeanDistance };         // SPD graphs as they are, or divided by their mean distance

struct UrlConfig : Validated<UrlConfig> {
  Algorithm algorithm = Algorithm::Spd;
  int skills = 10;                    // Z: separate joint policies
  SkillOrder skill_order = SkillOrder::RoundRobin;
  SkillSchedule schedule = SkillSchedule::Sequential;
  int workers = 1;                    // rounds: threads playing a round's skills (each with run.threads / workers)
  long long t_start = 5000;           // global env steps that only fill the caches
  double beta_r = 1.0;                // pseudo-reward scale (football: 10)
  int cache_size = 10000;             // graphs (features) kept per skill
  int target_batch = 50;              // B: graphs of each other skill a segment is compared with
  TargetSampling target_sampling = TargetSampling::Recent;
  int max_segment = 50;               // a segment is closed (and rewarded) at this length
  // SPD: the proximal GW solver (reference: beta 0.1, 100 outer x 50 inner, tolerances 1e-3).
  double gw_beta = 0.1;
  int gw_outer_iterations = 100;
  int gw_inner_iterations = 50;
  double gw_outer_tol = 1e-3, gw_inner_tol = 1e-3;
  // Ablations of the paper (Fig. 2).
  bool sparse_return = false;         // the whole matched sum on the segment's last step
  bool no_match = false;              // rho(t) = t instead of the optimal matching
  int suboptimal_outer_iterations = 0;  // > 0: matching computed with this many outer iterations
  GwValue gw_value = GwValue::Squared;
  GwNumerics gw_numerics = GwNumerics::Safe;
  GwStopping gw_stopping = GwStopping::PerProblem;
  // Beyond the paper: each synergy graph divided by its mean off-diagonal distance before GW, so
  // the reward measures the shape of a formation and not its size.
  GraphScale graph_scale = GraphScale::None;
  // DIAYN
  DiaynReward diayn_reward = DiaynReward::Floored;
  int disc_hidden = 256;
  double disc_lr = 3e-4;
  int disc_batch = 200;
  // WURL
  int wurl_projections = 5;
  WurlRewards wurl_rewards = WurlRewards::Aligned;

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

}  // namespace spd::url
