// LAPJV: R. Jonker and A. Volgenant, "A shortest augmenting path algorithm for dense and
// sparse linear assignment problems", Computing 38:325-340, 1987.
//
// Phases, each keeping the invariant "every assigned row i attains min_j (c_ij - v_j) at its
// own column x_i" (so u_i := c_{i,x_i} - v_{x_i} and v are feasible duals, tight on the
// partial matching):
//  1. column reduction: v_j = min_i c_ij, each column offered to the row attaining its
//     minimum, columns visited from last to first;
//  2. reduction transfer: for a row holding exactly one column, lower that column's price
//     by the row's second-best reduced cost;
//  3. augmenting row reduction, two passes: a free row takes its best column, lowering the
//     column's price to its second-best reduced cost, and evicts the previous owner;
//  4. one Dijkstra-like shortest augmenting path per row still free, with the 'cols'
//     partition of the paper: [0, lo) scanned, [lo, up) at the current minimum distance,
//     [up, n) the rest.
//
// Implementation notes: rows of the row-major cost matrix are contiguous, so every phase
// reads whole rows; column minima are computed in one row-major sweep instead of n strided
// column walks; the min / second-min search of phases 2 and 3 skips, with a vectorised block
// minimum, the blocks that cannot improve the running second minimum; no allocation happens
// after the set-up.
#include <algorithm>
#include <climits>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "assignment_impl.hpp"

namespace gwot::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBlock = 16;

/// Minimum of r[j] - v[j] over j in [begin, end).
inline double reduced_min(const double* r, const double* v, int begin, int end) {
  double m = kInf;
#pragma omp simd reduction(min : m)
  for (int j = begin; j < end; ++j) m = std::min(m, r[j] - v[j]);
  return m;
}

/// Smallest and second smallest of h_j = r[j] - v[j], j in [0, n), n >= 2: h_{j1} = m1 with
/// j1 the first index attaining the minimum, m2 the minimum over j != j1 attained at j2.
struct TwoMin {
  double m1, m2;
  int j1, j2;
};

inline void scan_two_min(const double* r, const double* v, int begin, int end, TwoMin& t) {
  for (int j = begin; j < end; ++j) {
    const double h = r[j] - v[j];
    if (h < t.m2) {
      if (h >= t.m1) {
        t.m2 = h;
        t.j2 = j;
      } else {
        t.m2 = t.m1;
        t.j2 = t.j1;
        t.m1 = h;
        t.j1 = j;
      }
    }
  }
}

inline TwoMin two_min(const double* r, const double* v, int n) {
  TwoMin t{kInf, kInf, -1, -1};
  int j0 = 0;
  // The first block seeds m2 so that the block test below rejects most later blocks.
  const int first = std::min(n, kBlock);
  scan_two_min(r, v, 0, first, t);
  for (j0 = first; j0 + kBlock <= n; j0 += kBlock) {
    if (reduced_min(r, v, j0, j0 + kBlock) < t.m2) scan_two_min(r, v, j0, j0 + kBlock, t);
  }
  scan_two_min(r, v, j0, n, t);
  return t;
}

}  // namespace

bool lsa_jonker_volgenant(const double* cost, Index n_, Index ld, Index* row_to_col,
                          Index* col_to_row, double* u_out, double* v_out) {
  if (n_ > INT_MAX) throw std::length_error("linear_sum_assignment: matrix too large for LAPJV");
  const int n = int(n_);
  if (n == 0) return true;
  auto row = [cost, ld](int i) { return cost + Index(i) * ld; };
  if (n == 1) {
    row_to_col[0] = 0;
    col_to_row[0] = 0;
    u_out[0] = 0.0;
    v_out[0] = row(0)[0];
    return true;
  }

  std::vector<int> x(n, -1), y(n, -1), owner(n, 0), free_rows;
  std::vector<long long> pred(n);
  std::vector<unsigned char> times(n, 0);
  std::vector<double> v(n), d(n);
  free_rows.reserve(n);
  double* vp = v.data();
  double* dp = d.data();

  // 1. Column reduction. v_j = min_i c_ij with the last row attaining it as owner[j] (with
  //    the tie rules of phases 3 and 4 this solves a constant matrix by the identity).
  {
    const double* r0 = row(0);
    std::copy(r0, r0 + n, vp);
    int* op = owner.data();
    for (int i = 1; i < n; ++i) {
      const double* r = row(i);
#pragma omp simd
      for (int j = 0; j < n; ++j) {
        const bool lower = r[j] <= vp[j];  // ties: the last row attaining the minimum
        vp[j] = lower ? r[j] : vp[j];
        op[j] = lower ? i : op[j];
      }
    }
    for (int j = n - 1; j >= 0; --j) {
      const int i = owner[j];
      if (times[i] < 2) ++times[i];
      if (x[i] < 0) {
        x[i] = j;
        y[j] = i;
      }
    }
  }

  // 2. Reduction transfer for the rows holding exactly one column; collect the free rows.
  for (int i = 0; i < n; ++i) {
    if (times[i] == 0) {
      free_rows.push_back(i);
    } else if (times[i] == 1) {
      const double* r = row(i);
      const int j1 = x[i];
      const double mu = std::min(reduced_min(r, vp, 0, j1), reduced_min(r, vp, j1 + 1, n));
      vp[j1] = r[j1] - mu;
    }
  }

  // 3. Augmenting row reduction, two passes. A row whose best and second-best reduced costs
  //    differ lowers its best column's price and evicts the owner, which is processed next;
  //    on a tie it takes a free one of the two tied columns, or else waits for the next pass
  //    (or the augmentation phase) without evicting anybody. Near-ties can make a pass lower prices by tiny amounts for a
  //    long time, so each pass has an iteration budget; rows still free afterwards are left to
  //    the augmentation phase, which handles any number of them.
  const long long budget = 8LL * n + 64;
  for (int pass = 0; pass < 2 && !free_rows.empty(); ++pass) {
    const int prev = int(free_rows.size());
    int k = 0, nfree = 0;
    long long iterations = 0;
    while (k < prev && iterations < budget) {
      ++iterations;
      const int i = free_rows[std::size_t(k++)];
      const double* r = row(i);
      const TwoMin t = two_min(r, vp, n);
      int j1 = t.j1;
      int i0 = y[j1];
      const bool strict = t.m1 < t.m2;
      if (strict) {
        vp[j1] -= t.m2 - t.m1;
      } else if (i0 >= 0) {
        j1 = t.j2;
        i0 = y[j1];
        if (i0 >= 0) {
          // Both tied columns are taken: evicting an owner gains nothing, so the row waits
          // (for the next pass or the augmentation, which prefers free columns among ties).
          free_rows[std::size_t(nfree++)] = i;
          continue;
        }
      }
      x[i] = j1;
      y[j1] = i;
      if (i0 >= 0) {
        x[i0] = -1;
        free_rows[std::size_t(--k)] = i0;
      }
    }
    // Free rows: free_rows[0, nfree) and the unprocessed free_rows[k, prev).
    std::copy(free_rows.begin() + k, free_rows.begin() + prev, free_rows.begin() + nfree);
    free_rows.resize(std::size_t(nfree + (prev - k)));
  }

  // 4. Shortest augmenting paths for the remaining free rows, Dijkstra over reduced costs
  //    with the three column sets of the paper: SCAN (rows already expanded), "todo" set (at the
  //    current minimum distance mn, not yet expanded) and the rest. The rest is kept dense
  //    instead of as a permuted index list, so that relaxing a row is one contiguous,
  //    vectorised sweep: a column leaving the rest has its price parked in 'done' and
  //    replaced by -inf (so its relaxed distance is +inf and never accepted) and its distance
  //    set to +inf (so the minimum searches skip it).
  int* yp = y.data();
  long long* pp = pred.data();
  // Minimum distance of each block of kBlock columns (a lower bound once a column of the
  // block has left the rest), so the search for the columns at the minimum distance visits
  // only the blocks that can hold one.
  const int nblocks = (n + kBlock - 1) / kBlock;
  std::vector<double> bmin(static_cast<std::size_t>(nblocks));
  std::vector<int> ties;
  ties.reserve(std::size_t(n));
  struct Done {
    int j;
    double v, d;
  };
  std::vector<Done> done;
  done.reserve(std::size_t(n));
  auto take = [&](int j) {
    done.push_back({j, vp[j], dp[j]});
    vp[j] = -kInf;
    dp[j] = kInf;
  };
  for (const int f : free_rows) {
    const double* rf = row(f);
    double m = kInf;
    for (int b = 0; b < nblocks; ++b) {
      const int j0 = b * kBlock, j1 = std::min(n, j0 + kBlock);
      double bm = kInf;
#pragma omp simd reduction(min : bm)
      for (int j = j0; j < j1; ++j) {
        const double h = rf[j] - vp[j];
        dp[j] = h;
        pp[j] = f;
        bm = std::min(bm, h);
      }
      bmin[std::size_t(b)] = bm;
      m = std::min(m, bm);
    }
    done.clear();
    std::size_t todo_begin = 0;  // todo set = done[todo_begin, end); SCAN = done[0, todo_begin)
    double mn = m;
    int sink = -1;
    for (;;) {
      if (m <= mn || todo_begin == done.size()) {
        // Columns of the rest at the minimum distance join the todo set; an unassigned one ends the
        // search. mn never decreases (m < mn can only be rounding), so the dual update below
        // never raises a price.
        if (todo_begin == done.size()) mn = std::max(mn, m);
        ties.clear();
        for (int b = 0; b < nblocks; ++b) {
          if (bmin[std::size_t(b)] > mn) continue;
          const int j0 = b * kBlock, j1 = std::min(n, j0 + kBlock);
          for (int j = j0; j < j1; ++j)
            if (dp[j] <= mn) ties.push_back(j);
        }
        for (const int j : ties)
          if (yp[j] < 0) {
            sink = j;
            break;
          }
        if (sink >= 0) break;
        for (const int j : ties) take(j);
      }
      // Expand the row owning the next column of the todo set.
      const Done& c = done[todo_begin++];
      const int i = yp[c.j];
      const double* ri = row(i);
      const double u1 = ri[c.j] - c.v - mn;
      m = kInf;
      for (int b = 0; b < nblocks; ++b) {
        const int j0 = b * kBlock, j1 = std::min(n, j0 + kBlock);
        double bm = kInf;
#pragma omp simd reduction(min : bm)
        for (int j = j0; j < j1; ++j) {
          const double h = ri[j] - vp[j] - u1;
          const bool better = h < dp[j];
          const double dj = better ? h : dp[j];
          dp[j] = dj;
          pp[j] = better ? i : pp[j];
          bm = std::min(bm, dj);
        }
        bmin[std::size_t(b)] = bm;
        m = std::min(m, bm);
      }
    }
    // Dual update on the columns taken out of the rest (those still in the todo set have d == mn and
    // keep their price), then augment along pred.
    for (const Done& c : done) vp[c.j] = c.v + (c.d - mn);
    int j = sink;
    for (;;) {
      const int i = int(pp[j]);
      y[j] = i;
      std::swap(j, x[i]);
      if (i == f) break;
    }
  }

  for (int i = 0; i < n; ++i) {
    row_to_col[i] = x[i];
    col_to_row[x[i]] = i;
    u_out[i] = row(i)[x[i]] - vp[x[i]];
  }
  std::copy(vp, vp + n, v_out);
  return true;
}

}  // namespace gwot::detail
