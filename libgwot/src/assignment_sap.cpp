// Rectangular shortest augmenting path: D. F. Crouse, "On implementing 2D rectangular
// assignment algorithms", IEEE Trans. Aerospace and Electronic Systems 52(4), 2016.
//
// Rows are inserted one at a time. For the new row a Dijkstra search over reduced costs
// c_ij - u_i - v_j (non-negative by the invariant) grows a tree of rows and columns until it
// reaches an unassigned column; the duals of the tree are then shifted so that the path
// becomes tight, and the matching is flipped along it. A search that runs out of finite
// distances proves that the rows seen so far cannot all be matched: the problem is
// infeasible.
//
// Tie rules (those of the scipy family): among columns at the same distance an unassigned one
// is preferred; the unscanned columns are kept in a list initialised in reverse column order
// and compacted by moving the last entry into the hole, so a constant square matrix is
// solved by the identity.
#include <algorithm>
#include <limits>
#include <vector>

#include "assignment_impl.hpp"

namespace gwot::detail {

bool lsa_shortest_augmenting_path(const double* cost, Index nr, Index nc, Index ld,
                                  Index* row_to_col, Index* col_to_row, double* u, double* v) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  clear_assignment(nr, nc, row_to_col, col_to_row, u, v);
  if (nr == 0) return true;

  const std::size_t ncols = static_cast<std::size_t>(nc);
  std::vector<double> dist(ncols);
  std::vector<Index> via(ncols), todo(ncols), tree_rows, tree_cols;
  tree_rows.reserve(std::size_t(nr));
  tree_cols.reserve(std::size_t(nc));

  for (Index start = 0; start < nr; ++start) {
    std::fill(dist.begin(), dist.end(), inf);
    for (Index k = 0; k < nc; ++k) todo[std::size_t(k)] = nc - 1 - k;
    Index ntodo = nc;
    tree_rows.clear();
    tree_cols.clear();

    Index i = start, sink = -1;
    double reach = 0.0;  // distance of the column last added to the tree
    while (sink < 0) {
      tree_rows.push_back(i);
      const double* ci = cost + i * ld;
      const double base = reach - u[i];
      double best = inf;
      Index best_k = -1;
      for (Index k = 0; k < ntodo; ++k) {
        const Index j = todo[std::size_t(k)];
        const double r = base + ci[j] - v[j];
        double& dj = dist[std::size_t(j)];
        if (r < dj) {
          dj = r;
          via[std::size_t(j)] = i;
        }
        if (dj < best || (dj == best && col_to_row[j] < 0)) {
          best = dj;
          best_k = k;
        }
      }
      if (!(best < inf)) return false;  // nothing reachable: rows 0..start cannot all match
      reach = best;
      const Index j = todo[std::size_t(best_k)];
      todo[std::size_t(best_k)] = todo[std::size_t(--ntodo)];
      tree_cols.push_back(j);
      if (col_to_row[j] < 0)
        sink = j;
      else
        i = col_to_row[j];
    }

    // Dual update: the path to the sink becomes tight, reduced costs stay non-negative.
    u[start] += reach;
    for (const Index r : tree_rows)
      if (r != start) u[r] += reach - dist[std::size_t(row_to_col[r])];
    for (const Index c : tree_cols) v[c] -= reach - dist[std::size_t(c)];

    // Flip the matching along the path.
    for (Index j = sink;;) {
      const Index r = via[std::size_t(j)];
      col_to_row[j] = r;
      std::swap(j, row_to_col[r]);
      if (r == start) break;
    }
  }
  return true;
}

}  // namespace gwot::detail
