// Kuhn-Munkres (Hungarian) method in its O(n^2 m) potential form (H. W. Kuhn 1955,
// J. Munkres 1957; the potential formulation as in Lawler's "Combinatorial Optimization").
//
// Written independently of the JV and SAP solvers so that it can cross-check them: a
// virtual column 0 holds the row being inserted; each step marks one more column, moves
// every marked row/column potential by the smallest slack delta of the unmarked columns,
// and follows the column attaining it, until that column is unassigned. The potentials are
// kept in full (no lazy distance bookkeeping), and 'slack' holds, for each unmarked column,
// the smallest reduced cost from any marked row.
#include <algorithm>
#include <limits>
#include <vector>

#include "assignment_impl.hpp"

namespace gwot::detail {

bool lsa_hungarian(const double* cost, Index nr, Index nc, Index ld, Index* row_to_col,
                   Index* col_to_row, double* u_out, double* v_out) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  clear_assignment(nr, nc, row_to_col, col_to_row, u_out, v_out);
  if (nr == 0) return true;

  // 1-based columns, column 0 virtual; owner[j] is the 1-based row matched to column j.
  const std::size_t m = std::size_t(nc) + 1;
  std::vector<double> pu(std::size_t(nr) + 1, 0.0), pv(m, 0.0), slack(m);
  std::vector<Index> owner(m, 0), back(m, 0);
  std::vector<char> marked(m);

  for (Index row = 1; row <= nr; ++row) {
    owner[0] = row;
    Index j0 = 0;
    std::fill(slack.begin(), slack.end(), inf);
    std::fill(marked.begin(), marked.end(), char(0));
    do {
      marked[std::size_t(j0)] = 1;
      const Index i0 = owner[std::size_t(j0)];
      const double* ci = cost + (i0 - 1) * ld;
      double delta = inf;
      Index j1 = -1;
      for (std::size_t j = 1; j < m; ++j) {
        if (marked[j]) continue;
        const double cur = ci[j - 1] - pu[std::size_t(i0)] - pv[j];
        if (cur < slack[j]) {
          slack[j] = cur;
          back[j] = j0;
        }
        if (slack[j] < delta) {
          delta = slack[j];
          j1 = Index(j);
        }
      }
      if (j1 < 0) return false;  // every unmarked column is forbidden from the marked rows
      for (std::size_t j = 0; j < m; ++j) {
        if (marked[j]) {
          pu[std::size_t(owner[j])] += delta;
          pv[j] -= delta;
        } else {
          slack[j] -= delta;
        }
      }
      j0 = j1;
    } while (owner[std::size_t(j0)] != 0);
    // Flip the alternating path ending at the free column j0.
    do {
      const Index j1 = back[std::size_t(j0)];
      owner[std::size_t(j0)] = owner[std::size_t(j1)];
      j0 = j1;
    } while (j0 != 0);
  }

  for (std::size_t j = 1; j < m; ++j) {
    if (owner[j] != 0) {
      row_to_col[owner[j] - 1] = Index(j) - 1;
      col_to_row[j - 1] = owner[j] - 1;
    }
    v_out[j - 1] = pv[j];
  }
  for (Index i = 0; i < nr; ++i) u_out[i] = pu[std::size_t(i) + 1];
  return true;
}

}  // namespace gwot::detail
