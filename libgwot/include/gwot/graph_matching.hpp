// Graph matching on the sparse proximal GW solver of gwot/gromov.hpp. Part of the graph API
// (gwot/graph.hpp includes it).
//
// Graph matching (match_graphs)
//   Given two graphs, find the node correspondence that best preserves adjacency: solve the
//   square-loss GW problem between their adjacency matrices by proximal point iterations
//   (GWL's solver), then round the transport plan to a one-to-one map. With GWL's
//   convention, each outer iteration is
//       T <- argmin_{T in Pi(p, q)}  <L (x) T_k + P, T> + beta KL(T | T_k),
//   solved inexactly by `inner_iterations` Sinkhorn sweeps, where L (x) T is the square-loss
//   tensor product and P an optional linear prior (below). GWL feeds L (x) T with weight
//   beta, POT feeds the gradient 2 L (x) T with weight epsilon: without a prior this is
//   entropic_gromov_wasserstein(..., epsilon = epsilon_from_gwl_beta(beta)) with solver PPA.
//
//   Node prior (S-GWL's `node_prior`): S-GWL adds P_ij = node_prior (p_i - q_j)^2 to its
//   constant cost term cost_st, so that nodes of similar weight (similar degree, when the
//   weights are degree-proportional) are encouraged to match. The iteration above is then a
//   proximal step on  GW(T) + 2 <P, T>  (gradient 2 L (x) T + 2 P, step 2 beta). It is run
//   through the fused solver, objective (1 - alpha) <M, T> + alpha GW(T), with
//       alpha = 1/2,  M = 2 P,  epsilon = beta,
//   since then the PPA kernel exponent (alpha 2 L (x) T + (1 - alpha) M) / epsilon equals
//   GWL's (L (x) T + P) / beta exactly, and the fused objective is (GW(T) + 2 <P, T>) / 2.
//   A user prior cost matrix (prior_cost) enters P in the same way, scaled by
//   prior_cost_weight.
//
//   Rounding: Assignment (default) solves the linear assignment problem maximising the sum
//   of the matched plan entries (gwot::linear_sum_assignment, maximize) - the one-to-one map
//   the plan supports best. Greedy is S-GWL's node_pair_assignment: for each node t of G2 in
//   turn, the not yet matched node s of G1 with the largest T_st / p_s. An optional swap
//   local search (refinement_sweeps, refine_correspondence) can follow; it is not part of
//   GWL / S-GWL and is off by default.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gwot/anchor_matching.hpp"
#include "gwot/error.hpp"
#include "gwot/graph_structure.hpp"
#include "gwot/gromov.hpp"
#include "gwot/matching_metrics.hpp"
#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// How match_graphs turns its plan into a correspondence.
enum class MatchingRounding {
  Assignment,  ///< optimal assignment maximising the sum of matched plan entries (default)
  Greedy,      ///< S-GWL's node_pair_assignment (greedy by T_st / p_s, G2's nodes in order)
};

/// Which algorithm match_graphs runs.
enum class GraphMatchingScheme {
  Auto,     ///< Dense when the larger graph has at most dense_max_nodes nodes, else Anchors
  Dense,    ///< the proximal GW of this header: an n1 x n2 plan (memory and time O(n1 n2))
  Anchors,  ///< match_large_graphs (gwot/anchor_matching.hpp): memory O(E + V K), no plan
};

/// The scalar type match_graphs computes in.
enum class MatchingPrecision { Double, Float };

/// Options of match_graphs. The defaults are the ones tuned on the yeast PPI benchmark
/// (docs/graph-matching.md): uniform weights, beta 0.0025, 200 outer x 2 inner iterations,
/// optimal-assignment rounding. GWL's own PPI setting is beta 0.025, 2000 x 2 iterations,
/// node prior 1e3, degree weights, greedy rounding (gwl_reference_options()).
/// beta is absolute, not relative to the costs: the costs L (x) T scale like the edge
/// weights squared times the node weights (about degree / n for unit edges), so a graph
/// much smaller or denser than the 1004-node PPI graphs wants a proportionally larger beta.
struct GraphMatchingOptions {
  /// The algorithm: Auto picks Dense up to dense_max_nodes nodes (the larger graph), Anchors
  /// above (docs/graph-matching.md, "Large graphs": at 5000 nodes the dense plan and its
  /// buffers hold about 1 GB and 200 outer iterations take minutes).
  GraphMatchingScheme scheme = GraphMatchingScheme::Auto;
  Index dense_max_nodes = 5000;  ///< see scheme
  /// Options of the Anchors scheme. Of the options below, symmetrize and num_threads apply to
  /// both schemes (they override anchor_options' own), the others to the Dense scheme only.
  AnchorMatchingOptions anchor_options = {};

  /// Symmetrise both graphs first, 0.5 (A + A^T), as GWL / S-GWL do.
  bool symmetrize = true;

  /// Node weights p, q and their parameters (see node_weights()). Uniform matched more
  /// nodes on the PPI benchmark than S-GWL's degree-proportional weights.
  NodeWeighting node_weights = NodeWeighting::Uniform;
  double degree_power = 1.0;   ///< exponent of the degree (Degree weights)
  double degree_offset = 1.0;  ///< added to the degree (Degree weights)

  /// Proximal weight of the final stage, in GWL's convention (see the header comment).
  double beta = 0.0025;
  /// Epsilon annealing: when beta_start > beta, the outer iterations are split into
  /// annealing_stages stages whose beta decreases geometrically from beta_start to beta,
  /// each stage warm-started from the previous plan. beta_start = 0 means one stage at beta.
  double beta_start = 0.0;
  int annealing_stages = 1;  ///< see beta_start
  /// Outer (proximal) iterations in all, and Sinkhorn sweeps per outer iteration.
  int outer_iterations = 200;
  int inner_iterations = 2;  ///< see outer_iterations
  /// Stop early when ||T - T_prev||_1 / ||T_prev||_1 < relative_tol (GWL's iter_bound;
  /// 0 = never, run all outer iterations).
  double relative_tol = 0.0;

  /// S-GWL's node prior: P_ij += node_prior (p_i - q_j)^2 (0 = off). It has no effect with
  /// uniform weights on graphs of equal size (p_i = q_j), only with Degree weights.
  double node_prior = 1e3;
  /// Optional user prior cost (n1 x n2, finite; empty = none): P += prior_cost_weight *
  /// prior_cost.
  Matrix<double> prior_cost;
  double prior_cost_weight = 1.0;  ///< see prior_cost

  /// How the plan becomes a correspondence (an optimal assignment by default).
  MatchingRounding rounding = MatchingRounding::Assignment;
  /// Local search after the rounding (not part of GWL / S-GWL; 0 = off): up to this many
  /// sweeps of pairwise swaps of the correspondence, each swap taken only when it increases
  /// the edge overlap sum_ij C1_ij C2_{pi(i) pi(j)} (see refine_correspondence()).
  int refinement_sweeps = 0;
  /// Scalar type of the GW iterations (Float halves memory traffic; the rounding is double).
  MatchingPrecision precision = MatchingPrecision::Double;
  /// OpenMP threads of the Sinkhorn sweeps (0 = OpenMP's default).
  int num_threads = 0;
  /// Return the transport plan in the result (n1 x n2 doubles).
  bool keep_plan = false;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  void validate() const;  ///< throws gwot::invalid_argument naming the option
};

/// GWL's own PPI setting (cmp_two_graph_matching_PPI.py): beta 0.025, 2000 x 2 iterations,
/// node prior 1e3, degree-proportional weights (offset 0), greedy rounding.
GraphMatchingOptions gwl_reference_options();

/// What match_graphs returns: the matching, the plan it was rounded from, timings and a status.
struct GraphMatchingResult {
  /// The scheme that ran (Auto resolved). With Anchors, the fields of the dense GW
  /// (iterations, gw_value, objective, plan, p, q) stay empty (gw_value and objective NaN),
  /// and anchor_result holds that scheme's diagnostics.
  GraphMatchingScheme scheme = GraphMatchingScheme::Dense;
  AnchorMatchingResult anchor_result;  ///< see scheme
  /// Status of the GW iterations: Converged (relative_tol met), MaxIterations (all outer
  /// iterations run: the normal outcome when relative_tol = 0), NumericalFailure (the plan
  /// is the last finite iterate and the correspondence its rounding).
  Status status = Status::NumericalFailure;
  /// correspondence[i] = node of G2 matched to node i of G1 (-1 when n1 > n2 leaves i
  /// unmatched).
  std::vector<Index> correspondence;
  /// Outer iterations run (all stages) and Sinkhorn sweeps in all.
  int iterations = 0;
  long long inner_iterations = 0;  ///< see iterations
  /// GW(T) of the final plan (square loss, on the symmetrised graphs and weights p, q), and
  /// the objective minimised, GW(T) + 2 <P, T> (equal to GW(T) without a prior).
  double gw_value = 0.0;
  double objective = 0.0;  ///< see gw_value
  /// The plan (only with keep_plan) and the node weights used.
  Matrix<double> plan;
  Vector<double> p;  ///< node weights of G1
  Vector<double> q;  ///< node weights of G2
  /// Wall-clock seconds: all of match_graphs, the GW iterations, the rounding.
  double seconds = 0.0;
  double seconds_gw = 0.0;        ///< see seconds
  double seconds_rounding = 0.0;  ///< see seconds
  /// Swaps made by the refinement (refinement_sweeps > 0) and its time (in seconds_rounding).
  Index refinement_swaps = 0;
  std::string message;  ///< human-readable summary of the run
};

/// Matches G1 (n1 nodes) to G2 (n2 nodes); see the header comment. Both must be square with
/// finite entries. Throws gwot::invalid_argument for invalid input or options.
GraphMatchingResult match_graphs(const SparseMatrix<double>& G1, const SparseMatrix<double>& G2,
                                 const GraphMatchingOptions& options = {});

/// Rounds a transport plan (n1 x n2) to a correspondence (row -> column, -1 when unmatched).
/// Greedy follows S-GWL: when n1 >= n2, for t = 0..n2-1 in turn, match t to the unmatched row
/// s maximising plan(s, t) / p_s; otherwise, for s = 0..n1-1, the unmatched column t
/// maximising plan(s, t) / q_t (ties: the smallest index). Empty p or q means no scaling.
/// Assignment ignores p and q.
std::vector<Index> round_plan(MatrixCRef<double> plan, MatchingRounding rounding,
                              VectorCRef<double> p = Vector<double>(),
                              VectorCRef<double> q = Vector<double>());

/// Improves a one-to-one correspondence pi (G1 -> G2, both n x n, symmetric) by pairwise
/// swaps: for each node a, the candidate images y are the G2-neighbours of the images of a's
/// neighbours; the swap pi(a) <-> pi(b = pi^-1(y)) with the largest gain in the edge overlap
///     EC(pi) = sum_ij C1_ij C2_{pi(i) pi(j)}
/// is applied when the gain is positive. Up to max_sweeps sweeps over the nodes, stopping
/// early after a sweep without a swap. For permutations and uniform weights, maximising EC is
/// minimising the square-loss GW objective, so this is a 2-opt local search on GW restricted
/// to permutations. Cost per sweep about sum_a sum_{j ~ a} deg(pi(j)) (deg_a + deg_b) lookups.
/// Returns the number of swaps made. Throws unless pi is a permutation of 0..n-1.
Index refine_correspondence(const SparseMatrix<double>& C1, const SparseMatrix<double>& C2,
                            std::vector<Index>& correspondence, int max_sweeps);

/// Edge overlap EC(pi) = sum_ij C1_ij C2_{pi(i) pi(j)} of a correspondence (entries -1 skipped).
double edge_overlap(const SparseMatrix<double>& C1, const SparseMatrix<double>& C2,
                    const std::vector<Index>& correspondence);

/// "auto", "dense", "anchors".
std::string_view to_string(GraphMatchingScheme s) noexcept;
/// "assignment", "greedy"; "double", "float".
std::string_view to_string(MatchingRounding r) noexcept;
/// The lower-case name of the value (as the Python module and spd_app spell it).
std::string_view to_string(MatchingPrecision p) noexcept;

}  // namespace gwot
