// Internal interface between the linear-sum-assignment front end (assignment.cpp) and the
// three solvers (assignment_jv.cpp, assignment_sap.cpp, assignment_hungarian.cpp).
//
// Every solver works on the normalised problem the front end prepares:
//  * minimisation,
//  * nr <= nc (the front end transposes a tall matrix),
//  * row-major storage, entry (i, j) at cost[i * ld + j],
//  * entries finite or +inf (forbidden); NaN and -inf have been rejected.
// Outputs (caller-allocated): row_to_col[nr], col_to_row[nc] (-1 for an unmatched column),
// u[nr], v[nc] with u_i + v_j <= c_ij on allowed pairs, equality on matched pairs and
// v_j == 0 on unmatched columns. A solver returns false when no matching of all nr rows
// through allowed entries exists; the outputs are then unspecified.
#pragma once

#include <algorithm>

#include "gwot/types.hpp"

namespace gwot::detail {

/// The empty matching with zero duals, where the rectangular solvers start from (and what
/// they return for nr == 0).
inline void clear_assignment(Index nr, Index nc, Index* row_to_col, Index* col_to_row, double* u,
                             double* v) {
  std::fill(row_to_col, row_to_col + nr, Index(-1));
  std::fill(col_to_row, col_to_row + nc, Index(-1));
  std::fill(u, u + nr, 0.0);
  std::fill(v, v + nc, 0.0);
}

/// LAPJV for a square n x n matrix with all entries finite.
bool lsa_jonker_volgenant(const double* cost, Index n, Index ld, Index* row_to_col,
                          Index* col_to_row, double* u, double* v);

/// Rectangular shortest augmenting path (Crouse 2016), nr <= nc, +inf allowed.
bool lsa_shortest_augmenting_path(const double* cost, Index nr, Index nc, Index ld,
                                  Index* row_to_col, Index* col_to_row, double* u, double* v);

/// Kuhn-Munkres with potentials, nr <= nc, +inf allowed.
bool lsa_hungarian(const double* cost, Index nr, Index nc, Index ld, Index* row_to_col,
                   Index* col_to_row, double* u, double* v);

}  // namespace gwot::detail
