// Discrepancy between empirical distributions of graphs (SPD paper, Definition 4.2, Eq. 3-5).
//
// Given one set of T graphs {G_t} and K sets of B_k >= T graphs {G^k_b}, the discrepancy to
// set k is the optimally matched sum
//     S_k = min_rho  sum_t GW(G_t, G^k_rho(t))          (rho injective: T -> B_k)
// computed from the T x B_k matrix of pairwise GW values (batched solver) and a rectangular
// linear assignment. The nearest set is k* = argmin_k S_k and the per-graph costs under its
// matching, c_t = GW(G_t, G^k*_rho(t)), are SPD's pseudo-rewards. The API is generic: it
// compares any two empirical distributions of small graphs.
//
// Ablations of the paper: identity matching (rho(t) = t), matching computed on a
// reduced-accuracy solver, sparse return (the whole S_k* on the last graph), root instead of
// squared GW values.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gwot/batched.hpp"

namespace gwot {

/// Which value graph_set_discrepancy compares: GW or its square root.
enum class GraphSetValue {
  Squared,  ///< the squared-loss GW value (what the reference code uses)
  Root,     ///< its square root
};

/// Options of graph_set_discrepancy.
struct GraphSetOptions {
  /// Solver of the pairwise GW values (defaults: the SPD reference parameters).
  BatchedGWOptions gw = {};
  /// Optimal matching rho by rectangular assignment (true) or the identity rho(t) = t (false).
  bool optimal_matching = true;
  /// When set, the matching is computed on the values of this solver (e.g. 25 instead of 100
  /// outer iterations: the paper's "sub-optimal matching"); the costs reported come from gw.
  std::optional<BatchedGWOptions> matching_gw;
  /// Put the whole S_k* on the last graph and 0 elsewhere (paper's sparse-return ablation).
  bool sparse_return = false;
  GraphSetValue value = GraphSetValue::Squared;  ///< the GW value or its square root

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// What graph_set_discrepancy returns: the pairwise costs, the matching and the discrepancy.
template <class Scalar>
struct GraphSetResult {
  std::vector<Matrix<Scalar>> costs;          ///< K matrices of size T x B_k
  std::vector<Indices> matching;  ///< rho_k: for each t, the matched b
  Vector<double> matched_sum;                 ///< S_k under the chosen matching
  Index nearest = -1;                         ///< k*
  double discrepancy = 0;                     ///< S_k*
  /// min_k S_k under the optimal matching, whatever the matching option (the value the
  /// reference code logs as d_sp).
  double optimal_discrepancy = 0;
  Vector<Scalar> per_graph;                   ///< T per-graph costs (pseudo-rewards)
  Index problems = 0;                         ///< GW problems solved
  double flops = 0;                           ///< floating-point operations executed
  std::string message;  ///< human-readable summary of the run
};

/// Throws gwot::invalid_argument when a set has fewer graphs than `current`, sizes differ
/// within a side, K = 0, T = 0, or options are invalid.
GraphSetResult<double> graph_set_discrepancy(const GraphBatch<double>& current,
                                             const std::vector<GraphBatch<double>>& others,
                                             const GraphSetOptions& options = {});
/// \overload
GraphSetResult<float> graph_set_discrepancy(const GraphBatch<float>& current,
                                            const std::vector<GraphBatch<float>>& others,
                                            const GraphSetOptions& options = {});

/// The d_sp evaluation metric of the SPD authors' evaluator (docs/evaluation.md, "d_sp"):
/// for each set z, `repeats` times, sample `subset` graphs of z and `subset` of every other
/// set uniformly without replacement and take min_{k != z} S_k (optimal matching); average.
struct DspMetricOptions {
  Index subset = 0;   ///< graphs sampled per set (0 = smallest set size / 100, at least 1)
  int repeats = 150;        ///< draws per set (the reference's 150)
  std::uint64_t seed = 0;   ///< seed of the draws
  GraphSetOptions set = {};  ///< how each draw's discrepancy is computed
  /// When set, every draw is solved a second time with these solver settings (the same graphs,
  /// the same matching rule): DspMetricResult::compare_* then hold that solver's metric, and each
  /// pairwise problem is compared, counting where one solver's value is <= collapse_threshold
  /// while the other's is above it. With set.gw.numerics = Reference and compare_gw the same but
  /// Safe, DspMetricResult::collapsed counts the pairs the reference's numerics lose (its
  /// +1e-10 guards drain the plan of a pair of large graphs and report about 0).
  std::optional<BatchedGWOptions> compare_gw;
  double collapse_threshold = 1e-9;  ///< a GW value at or below this counts as collapsed

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// What dsp_metric returns: the d_sp metric per set and overall.
struct DspMetricResult {
  Vector<double> per_set_mean;  ///< mean over repeats for each set z
  Vector<double> per_set_std;   ///< standard deviation over repeats for each set z
  double mean = 0;              ///< mean over sets (the reference's gwd_score)
  Index subset = 0;             ///< graphs sampled per set (the resolved option)
  Index problems = 0;           ///< pairwise GW problems of the draws (per solver)
  // Only with DspMetricOptions::compare_gw (otherwise empty, NaN and 0):
  Vector<double> compare_per_set_mean;  ///< per_set_mean under compare_gw
  Vector<double> compare_per_set_std;   ///< per_set_std under compare_gw
  double compare_mean = 0;              ///< mean under compare_gw
  Index collapsed = 0;          ///< value <= collapse_threshold under set.gw, above it under compare_gw
  Index compare_collapsed = 0;  ///< the other way round
};

/// The d_sp metric of sets of graphs (DspMetricOptions says how it is computed).
DspMetricResult dsp_metric(const std::vector<GraphBatch<double>>& sets, const DspMetricOptions& options = {});
/// \overload
DspMetricResult dsp_metric(const std::vector<GraphBatch<float>>& sets, const DspMetricOptions& options = {});

/// "squared" / "root".
std::string_view to_string(GraphSetValue v) noexcept;

}  // namespace gwot
