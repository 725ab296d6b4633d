#pragma once
// The discrepancy of synergy patterns (d_sp) of Table 1 on the greedy samples: gwot::dsp_metric
// on each skill's synergy graphs, under both GW numerics, with the scale-free d_sp beside it
// (docs/evaluation.md).
#include <cstdint>
#include <string>
#include <vector>

#include <gwot/graph_set.hpp>

#include "common/validity.hpp"
#include "url/greedy_play.hpp"

namespace spd::url {

struct DspOptions : Validated<DspOptions> {
  int repeats = 150;  // draws per skill
  int samples = 25;   // graphs per skill and draw (the reference: 2500 // 100)
  std::uint64_t seed = 0;
  // The GW solver and matching; the defaults are the reference parameters (proximal, beta 0.1,
  // 100 x 50 iterations, tolerances 1e-3, squared GW value, optimal matching) with gwot's Safe
  // numerics and per-problem stopping. set.gw.numerics decides which numerics give d_sp; the
  // other is computed on the same draws too (DspResult::d_sp_numerics_safe, d_sp_numerics_reference).
  gwot::GraphSetOptions set = {};

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

struct DspResult {
  // Mean over skills z of: mean over draws of min_{k != z} sum_t GW(G_t, G^k_rho(t)) between
  // `samples` graphs of z and `samples` of k under the optimal matching rho (gwot::dsp_metric).
  double d_sp = 0.0;
  std::vector<double> per_skill_mean, per_skill_std;  // over the draws
  int samples = 0;
  // d_sp under each numerics on the same draws (one of them is d_sp), and the share of the
  // draws' pairwise GW problems that collapse under the reference's numerics (value <= 1e-9
  // where Safe numerics give more; docs/evaluation.md).
  double d_sp_numerics_safe = 0.0, d_sp_numerics_reference = 0.0;
  double collapsed_share = 0.0;
  long long pair_problems = 0;
  // Not in the reference, to tell shape from size: the mean distance between two synergy nodes
  // (over all graphs of all skills), and d_sp of the same draws on graphs divided by their own
  // mean distance (squared GW grows with the square of the scale; this one does not), always
  // with Safe numerics (the measure is ours, and the reference's would collapse).
  double mean_edge = 0.0;
  double d_sp_scale_free = 0.0;
};

// Throws std::invalid_argument when a skill has fewer than options.samples samples.
DspResult synergy_pattern_discrepancy(const EvaluationData& data, const DspOptions& options);

}  // namespace spd::url
