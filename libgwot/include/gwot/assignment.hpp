// Linear sum assignment: given an nr x nc cost matrix C, find a matching of rows to columns
// that assigns min(nr, nc) pairs, each row and column at most once, minimising (or
// maximising) the sum of the matched entries.
//
// Algorithms
//  * JonkerVolgenant: LAPJV (R. Jonker, A. Volgenant, "A shortest augmenting path algorithm
//    for dense and sparse linear assignment problems", Computing 38:325-340, 1987): column
//    reduction, reduction transfer and two passes of augmenting row reduction, then
//    Dijkstra-like shortest augmenting paths for the rows still free. O(n^3) worst case,
//    usually far less on random costs. Square problems with finite costs.
//  * ShortestAugmentingPath: one Dijkstra-like shortest augmenting path per row, the
//    rectangular formulation of D. F. Crouse, "On implementing 2D rectangular assignment
//    algorithms", IEEE Trans. Aerospace and Electronic Systems 52(4):1679-1696, 2016, the
//    algorithm family of scipy.optimize.linear_sum_assignment. O(nr^2 nc). Handles forbidden
//    (+inf) entries and rectangular matrices.
//  * Hungarian: the Kuhn-Munkres method (H. W. Kuhn, "The Hungarian method for the assignment
//    problem", Naval Research Logistics Quarterly 2:83-97, 1955; J. Munkres, 1957) in its
//    O(n^2 m) potential form. Simple and independent of the two above: kept as a cross-check
//    and because the SPD paper names it.
//  * Auto (default): JonkerVolgenant for square matrices without forbidden entries,
//    ShortestAugmentingPath otherwise.
//
// Conventions (those of scipy.optimize.linear_sum_assignment)
//  * +inf marks a forbidden pair when minimising, -inf when maximising. NaN, and an infinity
//    of the other sign, are invalid entries: gwot::invalid_argument.
//  * A problem in which min(nr, nc) pairs cannot be matched through allowed entries is
//    reported as Status::Infeasible, never as a partial or wrong answer.
//  * A matrix with a zero dimension has the empty matching as its (optimal) solution.
//  * Ties are broken deterministically; a constant square matrix gives the identity.
#pragma once

#include <string>
#include <vector>

#include "gwot/error.hpp"
#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// The algorithms of linear_sum_assignment (see the header comment).
enum class AssignmentAlgorithm { Auto, JonkerVolgenant, ShortestAugmentingPath, Hungarian };

/// Options of linear_sum_assignment (defaults: scipy's).
struct AssignmentOptions {
  /// Maximise the total instead of minimising it (scipy's maximize=True).
  bool maximize = false;
  /// Which algorithm to run; see the header comment.
  AssignmentAlgorithm algorithm = AssignmentAlgorithm::Auto;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// What linear_sum_assignment returns: the matching, its cost, the duals and a status.
struct AssignmentResult {
  /// Status::Optimal or Status::Infeasible.
  Status status = Status::Infeasible;
  /// Algorithm that ran (Auto resolved).
  AssignmentAlgorithm algorithm = AssignmentAlgorithm::Auto;
  /// Column matched to each row, -1 for a row left unmatched (only when nr > nc).
  Indices row_to_col;
  /// Row matched to each column, -1 for a column left unmatched (only when nc > nr).
  Indices col_to_row;
  /// Sum of the matched entries of the original matrix (+inf, or -inf when maximising, for an
  /// infeasible problem; u and v are then empty and both maps all -1).
  double cost = 0.0;
  /// Dual potentials: u (rows) and v (columns) with u_i + v_j <= C_ij for every allowed pair
  /// and equality on matched pairs (for maximize: u_i + v_j >= C_ij); the potentials of the
  /// side with more elements are 0 on its unmatched elements and sum(u) + sum(v) == cost.
  Vector<double> u;  ///< row potentials
  Vector<double> v;  ///< column potentials
  /// Human-readable summary, e.g. "optimal: 1000 x 1000, cost 1.6" or why it is infeasible.
  std::string message;  ///< human-readable summary of the run

  /// True for Status::Optimal.
  bool optimal() const noexcept { return status == Status::Optimal; }
  /// scipy's (row_ind, col_ind) convention: the matched pairs with rows in increasing order.
  std::vector<std::pair<Index, Index>> pairs() const;
};

/// Solves the linear sum assignment problem for a dense cost matrix (see the header comment).
/// Throws gwot::invalid_argument for NaN or wrong-signed infinite entries or invalid options.
AssignmentResult linear_sum_assignment(MatrixCRef<double> cost, const AssignmentOptions& options = {});
/// \overload
AssignmentResult linear_sum_assignment(MatrixCRef<float> cost, const AssignmentOptions& options = {});

/// The Kuhn-Munkres (Hungarian) solver: linear_sum_assignment with
/// algorithm = AssignmentAlgorithm::Hungarian.
AssignmentResult hungarian(MatrixCRef<double> cost, bool maximize = false);
/// \overload
AssignmentResult hungarian(MatrixCRef<float> cost, bool maximize = false);

/// "auto", "jonker_volgenant", "shortest_augmenting_path", "hungarian".
std::string_view to_string(AssignmentAlgorithm a) noexcept;

}  // namespace gwot
