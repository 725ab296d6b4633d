// Primal network simplex on the complete bipartite graph (see network_simplex.hpp).
#include "network_simplex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace gwot::detail {

#if defined(__AVX2__)
namespace {
inline __m256d load4(const double* p) { return _mm256_loadu_pd(p); }
inline __m256d load4(const float* p) { return _mm256_cvtps_pd(_mm_loadu_ps(p)); }

// min_j (x[j] - y[j]) for len >= 8 (exact: no fused operations).
template <class S>
double detail_min_diff(const S* x, const double* y, Index len) {
  __m256d m0 = _mm256_set1_pd(std::numeric_limits<double>::infinity()), m1 = m0;
  Index k = 0;
  for (; k + 8 <= len; k += 8) {
    m0 = _mm256_min_pd(m0, _mm256_sub_pd(load4(x + k), _mm256_loadu_pd(y + k)));
    m1 = _mm256_min_pd(m1, _mm256_sub_pd(load4(x + k + 4), _mm256_loadu_pd(y + k + 4)));
  }
  m0 = _mm256_min_pd(m0, m1);
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, m0);
  double mn = std::min(std::min(lanes[0], lanes[1]), std::min(lanes[2], lanes[3]));
  for (; k < len; ++k) mn = std::min(mn, double(x[k]) - y[k]);
  return mn;
}
}  // namespace
#endif

void NetworkSimplex::reset(const double* a, Index n, const double* b, Index m) {
  n_ = n;
  m_ = m;
  root_ = n + m;
  a_.assign(a, a + n);
  b_.assign(b, b + m);
  const Index N = n + m + 1;
  parent_.assign(N, -1);
  thread_.assign(N, 0);
  rev_thread_.assign(N, 0);
  succ_.assign(N, 1);
  last_.assign(N, 0);
  flow_.assign(N, 0.0);
  pi_.assign(N, 0.0);
  path_.reserve(N);
  a_end_.resize(N);
  b_start_.resize(N);
  b_end_.resize(N);
  old_last_.resize(N);
  // Block size of the pivot search: about sqrt(#arcs), at least 16 and at most every arc.
  const double arcs = double(n) * double(m);
  block_ = std::max<Index>(std::min<Index>(16, n * m), Index(std::ceil(std::sqrt(arcs))));
  block_ = std::min(block_, n * m);
  next_arc_ = 0;
  pivots_ = 0;
  has_basis_ = false;
}

// North-west corner start. The arcs are added in staircase order; each one brings in a new
// node that hangs below an existing one. When a row and a column run out together the zero
// arc (i + 1, j) is added: the new source then hangs below sink j through an arc that points
// to the root, so every zero-flow arc of the tree points to the root (strong feasibility).
// In the last row (column) the arc takes the whole remaining demand (supply), so rounding in
// the totals never creates a zero-flow (or negative) arc that points away from the root.
void NetworkSimplex::cold_start() {
  std::vector<Index> rows(static_cast<size_t>(n_)), cols(static_cast<size_t>(m_));
  for (Index i = 0; i < n_; ++i) rows[size_t(i)] = i;
  for (Index j = 0; j < m_; ++j) cols[size_t(j)] = j;
  cold_start(rows, cols);
}

void NetworkSimplex::cold_start(const std::vector<Index>& rows, const std::vector<Index>& cols) {
  const Index n = n_, m = m_;
  std::fill(parent_.begin(), parent_.end(), Index(-1));
  std::fill(flow_.begin(), flow_.end(), 0.0);
  Index i = 0, j = 0;  // positions in the orders
  auto src = [&](Index k) { return rows[size_t(k)]; };
  auto snk = [&](Index k) { return n + cols[size_t(k)]; };
  parent_[src(0)] = root_;
  flow_[src(0)] = 0.0;
  parent_[snk(0)] = src(0);
  Index cur = snk(0);  // node whose parent arc is the current arc (i, j)
  double ra = a_[size_t(src(0))], rb = b_[size_t(cols[0])];
  for (;;) {
    // The last column takes all the remaining supply of its rows and the last row all the
    // remaining demand of its columns; the final cell takes the amount of the node it adds.
    double f;
    if (i == n - 1 && j == m - 1) f = cur >= n ? rb : ra;
    else if (j == m - 1) f = ra;
    else if (i == n - 1) f = rb;
    else f = std::min(ra, rb);
    flow_[size_t(cur)] = f;
    ra -= f;
    rb -= f;
    if (i == n - 1 && j == m - 1) break;
    const bool down = (j == m - 1) ? true : (i == n - 1) ? false : !(ra > 0);
    if (down) {
      ++i;
      parent_[size_t(src(i))] = snk(j);
      cur = src(i);
      ra = a_[size_t(cur)];
    } else {
      ++j;
      parent_[size_t(snk(j))] = src(i);
      cur = snk(j);
      rb = b_[size_t(cols[size_t(j)])];
    }
  }
  rebuild_thread();
  next_arc_ = 0;
  has_basis_ = true;
}

// Orders for a cost-aware north-west corner start. For a squared Euclidean cost
// M(i, j) = |x_i - y_j|^2, the difference of two columns M(i, j1) - M(i, j0) is an affine
// function of the projection of x_i on y_j1 - y_j0, and likewise for two rows, so sorting by
// such differences orders both clouds along (about) one direction and the north-west corner
// rule then gives the 1-D optimal plan of the projections. For other costs it is just another
// order; any order gives a feasible strongly feasible start.
template <class S>
void NetworkSimplex::cost_aware_orders(const S* M, Index ld, std::vector<Index>& rows,
                                       std::vector<Index>& cols) const {
  const Index n = n_, m = m_;
  rows.resize(size_t(n));
  cols.resize(size_t(m));
  for (Index i = 0; i < n; ++i) rows[size_t(i)] = i;
  for (Index j = 0; j < m; ++j) cols[size_t(j)] = j;
  if (n < 2 || m < 2) return;
  auto at = [&](Index i, Index j) { return double(M[i * ld + j]); };
  Index j0 = 0, j1 = 0;
  for (Index j = 1; j < m; ++j) {
    if (at(0, j) < at(0, j0)) j0 = j;
    if (at(0, j) > at(0, j1)) j1 = j;
  }
  std::vector<double> key_r(static_cast<size_t>(n)), key_c(static_cast<size_t>(m));
  Index i0 = 0, i1 = 0;
  for (Index i = 0; i < n; ++i) {
    key_r[size_t(i)] = at(i, j1) - at(i, j0);
    if (key_r[size_t(i)] < key_r[size_t(i0)]) i0 = i;
    if (key_r[size_t(i)] > key_r[size_t(i1)]) i1 = i;
  }
  // Rows ascending in M(i, j1) - M(i, j0) ~ descending in <x_i, y_j1 - y_j0>; x_i1 - x_i0
  // points against y_j1 - y_j0, so columns descending in M(i1, j) - M(i0, j) match.
  for (Index j = 0; j < m; ++j) key_c[size_t(j)] = at(i1, j) - at(i0, j);
  std::stable_sort(rows.begin(), rows.end(), [&](Index x, Index y) { return key_r[size_t(x)] < key_r[size_t(y)]; });
  std::stable_sort(cols.begin(), cols.end(), [&](Index x, Index y) { return key_c[size_t(x)] > key_c[size_t(y)]; });
}

// Preorder (thread), subtree sizes and last descendants from the parent array.
void NetworkSimplex::rebuild_thread() {
  const Index N = n_ + m_ + 1;
  std::vector<Index> start(N + 1, 0), kids(N > 0 ? N - 1 : 0);
  for (Index x = 0; x < N; ++x)
    if (x != root_) ++start[parent_[x] + 1];
  for (Index x = 0; x < N; ++x) start[x + 1] += start[x];
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index x = 0; x < N; ++x)
      if (x != root_) kids[fill[parent_[x]]++] = x;
  }
  std::vector<Index> order;
  order.reserve(N);
  std::vector<Index> stack;
  stack.reserve(N);
  stack.push_back(root_);
  while (!stack.empty()) {
    const Index x = stack.back();
    stack.pop_back();
    order.push_back(x);
    for (Index k = start[x + 1]; k-- > start[x];) stack.push_back(kids[k]);
  }
  for (Index k = 0; k < N; ++k) {
    const Index x = order[k], y = order[(k + 1) % N];
    thread_[x] = y;
    rev_thread_[y] = x;
  }
  std::fill(succ_.begin(), succ_.end(), Index(1));
  for (Index k = N; k-- > 1;) succ_[parent_[order[k]]] += succ_[order[k]];
  for (Index k = 0; k < N; ++k) last_[order[k]] = order[k + succ_[order[k]] - 1];
}

template <class S>
void NetworkSimplex::compute_potentials(const S* M, Index ld) {
  pi_[root_] = 0.0;
  for (Index x = thread_[root_]; x != root_; x = thread_[x]) {
    const Index p = parent_[x];
    if (p == root_) {
      pi_[x] = 0.0;  // artificial arc source 0 -> root, cost 0
    } else if (x < n_) {
      // arc x -> p: M + pi_x - pi_p = 0
      pi_[x] = pi_[p] - double(M[x * ld + (p - n_)]);
    } else {
      // arc p -> x: M + pi_p - pi_x = 0
      pi_[x] = pi_[p] + double(M[p * ld + (x - n_)]);
    }
  }
}

template <class S>
bool NetworkSimplex::find_entering(const S* M, Index ld, double eps, Index& ei, Index& ej,
                                   double& rc) {
  const Index total = n_ * m_;
  Index i = next_arc_ / m_, j = next_arc_ % m_;
  const double* pit = pi_.data() + n_;
  double best = -eps;
  Index bi = -1, bj = -1;
  Index scanned = 0, in_block = 0;
  while (scanned < total) {
    const Index len = std::min({m_ - j, block_ - in_block, total - scanned});
    const S* row = M + i * ld;
    const double pii = pi_[i];
    double thr = best - pii;
    Index found = -1;
    Index jj = j;
    const Index end = j + len;
#if defined(__AVX2__)
    // Vector minimum of M(i, j) - pi_j over the chunk; the index is located only when it
    // beats the block's best (the subtraction rounds the same way in both passes).
    if (len >= 16) {
      const double mn = detail_min_diff(row + j, pit + j, len);
      if (mn < thr) {
        for (; jj < end; ++jj)
          if (double(row[jj]) - pit[jj] == mn) break;
        thr = mn;
        found = jj;
      }
      jj = end;
    }
#endif
    for (; jj < end; ++jj) {
      const double val = double(row[jj]) - pit[jj];
      if (val < thr) {
        thr = val;
        found = jj;
      }
    }
    if (found >= 0) {
      best = thr + pii;
      bi = i;
      bj = found;
    }
    j += len;
    scanned += len;
    in_block += len;
    if (j == m_) {
      j = 0;
      if (++i == n_) i = 0;
    }
    if (in_block == block_) {
      if (bi >= 0) break;
      in_block = 0;
    }
  }
  if (bi < 0) return false;
  next_arc_ = i * m_ + j;
  ei = bi;
  ej = bj;
  rc = double(M[bi * ld + bj]) + pi_[bi] - pit[bj];
  return true;
}

void NetworkSimplex::pivot(Index s_node, Index sink, double rc) {
  const Index s = s_node, t = n_ + sink;
  Index* parent = parent_.data();
  double* flow = flow_.data();
  // Join of the cycle: climb from the endpoint with the smaller subtree.
  Index u = s, v = t;
  while (u != v) {
    if (succ_[u] < succ_[v]) u = parent[u];
    else v = parent[v];
  }
  const Index join = u;
  // The cycle runs join -> ... -> s -> t -> ... -> join. On the s-side path a source's arc
  // (pointing up) is traversed backwards and blocks; on the t-side path a sink's arc does.
  // Cunningham's rule: the last blocking arc from the join, i.e. on ties the one nearest s on
  // the s side, and any t-side arc (nearest the join) over an s-side one.
  double delta = std::numeric_limits<double>::infinity();
  Index q = -1;
  bool t_side = false;
  for (Index x = s; x != join; x = parent[x])
    if (x < n_ && flow[x] < delta) {
      delta = flow[x];
      q = x;
    }
  for (Index x = t; x != join; x = parent[x])
    if (x >= n_ && flow[x] <= delta) {
      delta = flow[x];
      q = x;
      t_side = true;
    }
  if (delta > 0) {
    for (Index x = s; x != join; x = parent[x]) flow[x] += (x < n_) ? -delta : delta;
    for (Index x = t; x != join; x = parent[x]) flow[x] += (x < n_) ? delta : -delta;
  }

  // The subtree of q is cut off and hung below u_out through the entering arc.
  const Index u_in = t_side ? t : s, u_out = t_side ? s : t;
  const double sigma = t_side ? rc : -rc;
  const Index size = succ_[q];
  if (2 * size <= n_ + m_ + 1) {
    Index x = q;
    for (Index k = 0; k < size; ++k) {
      pi_[x] += sigma;
      x = thread_[x];
    }
  } else {
    // Potentials matter only up to a constant: shift the smaller rest of the tree instead.
    for (Index x = thread_[last_[q]]; x != q; x = thread_[x]) pi_[x] -= sigma;
  }

  // Path u_in = x_0, x_1 = parent(x_0), ..., x_k = q: it is reversed. The new preorder of the
  // subtree is D_0 D_1 ... D_k, where D_0 is the old subtree of u_in and D_r (r >= 1) is the
  // old subtree of x_r without that of x_{r-1}: the run from x_r to just before x_{r-1}
  // (piece A) and the run after the subtree of x_{r-1} to the end of that of x_r (piece B).
  path_.clear();
  for (Index x = u_in;; x = parent[x]) {
    path_.push_back(x);
    if (x == q) break;
  }
  const Index k = Index(path_.size()) - 1;
  const Index* P = path_.data();
  for (Index r = 0; r <= k; ++r) old_last_[r] = last_[P[r]];
  for (Index r = 1; r <= k; ++r) {
    a_end_[r] = rev_thread_[P[r - 1]];
    b_start_[r] = thread_[old_last_[r - 1]];
    b_end_[r] = old_last_[r];
  }
  const Index L = old_last_[k];
  const Index before = rev_thread_[q], after = thread_[L];
  const Index p_old = parent[q];

  // Cut the subtree out of the thread.
  thread_[before] = after;
  rev_thread_[after] = before;
  // Relink it in the new order.
  Index tail = old_last_[0];
  for (Index r = 1; r <= k; ++r) {
    thread_[tail] = P[r];
    rev_thread_[P[r]] = tail;
    tail = a_end_[r];
    if (old_last_[r - 1] != old_last_[r]) {
      thread_[tail] = b_start_[r];
      rev_thread_[b_start_[r]] = tail;
      tail = b_end_[r];
    }
  }
  const Index L_new = tail;
  // Insert it right after u_out (as its first child).
  {
    const Index nxt = thread_[u_out];
    thread_[u_out] = u_in;
    rev_thread_[u_in] = u_out;
    thread_[L_new] = nxt;
    rev_thread_[nxt] = L_new;
  }
  // Parents, flows, subtree sizes and last descendants along the reversed path.
  for (Index r = k; r >= 1; --r) {
    parent[P[r]] = P[r - 1];
    flow[P[r]] = flow[P[r - 1]];
    succ_[P[r]] = size - succ_[P[r - 1]];
  }
  parent[u_in] = u_out;
  flow[u_in] = delta;
  succ_[u_in] = size;
  for (Index r = 0; r <= k; ++r) last_[P[r]] = L_new;

  // Ancestors: sizes change only strictly below the join.
  for (Index a = p_old; a != join; a = parent[a]) succ_[a] -= size;
  for (Index a = u_out; a != join; a = parent[a]) succ_[a] += size;
  // Last descendants: the cut ends the subtrees that ended with L at `before`; the insertion
  // extends the subtrees that ended with u_out to L_new.
  for (Index a = p_old; a != -1 && last_[a] == L; a = parent[a]) last_[a] = before;
  for (Index a = u_out; a != -1 && last_[a] == u_out; a = parent[a]) last_[a] = L_new;
}

template <class S>
NetworkSimplex::Outcome NetworkSimplex::solve(const S* M, Index ld, Index max_pivots,
                                              double rel_eps) {
  if (!has_basis_) {
    std::vector<Index> rows, cols;
    cost_aware_orders(M, ld, rows, cols);
    cold_start(rows, cols);
  }
  double scale = 0.0;
  for (Index i = 0; i < n_; ++i) {
    const S* row = M + i * ld;
    for (Index j = 0; j < m_; ++j) scale = std::max(scale, double(std::abs(row[j])));
  }
  const double eps = rel_eps * scale;
  compute_potentials(M, ld);
  pivots_ = 0;
  Index since_refresh = 0;
  const Index refresh_every = std::max<Index>(1000, n_ + m_);
  for (;;) {
    Index ei, ej;
    double rc;
    if (!find_entering(M, ld, eps, ei, ej, rc)) {
      // Confirm optimality on exact potentials (no drift from the incremental updates).
      compute_potentials(M, ld);
      since_refresh = 0;
      if (!find_entering(M, ld, eps, ei, ej, rc)) return Outcome::Optimal;
    }
    if (parent_[ei] == n_ + ej || parent_[n_ + ej] == ei || !(rc < -eps)) {
      // A tree arc (or a reduced cost above the threshold once recomputed) selected through
      // rounding drift in the potentials: refresh them and search again.
      compute_potentials(M, ld);
      since_refresh = 0;
      if (!find_entering(M, ld, eps, ei, ej, rc)) return Outcome::Optimal;
      if (parent_[ei] == n_ + ej || parent_[n_ + ej] == ei || !(rc < -eps)) return Outcome::Optimal;
    }
    if (max_pivots > 0 && pivots_ >= max_pivots) {
      compute_potentials(M, ld);
      return Outcome::MaxPivots;
    }
    pivot(ei, ej, rc);
    ++pivots_;
    if (++since_refresh >= refresh_every) {
      compute_potentials(M, ld);
      since_refresh = 0;
    }
  }
}

template <class S>
bool NetworkSimplex::check(const S* M, Index ld, double tol, std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  const Index N = n_ + m_ + 1;
  if (!has_basis_) return fail("no basis");
  // Thread visits every node once, starting at the root, in an order where each node's
  // parent came before it and each subtree is a contiguous run of succ_num nodes ending at
  // last_succ.
  std::vector<Index> pos(N, -1);
  Index x = root_;
  for (Index k = 0; k < N; ++k) {
    if (pos[x] >= 0) return fail("thread revisits node " + std::to_string(x));
    pos[x] = k;
    if (rev_thread_[thread_[x]] != x) return fail("rev_thread mismatch at " + std::to_string(x));
    x = thread_[x];
  }
  if (x != root_) return fail("thread is not a cycle through the root");
  if (parent_[root_] != -1) return fail("root has a parent");
  std::vector<Index> size(N, 1);
  for (Index y = 0; y < N; ++y) {
    if (y == root_) continue;
    const Index p = parent_[y];
    if (p < 0 || p >= N) return fail("bad parent of " + std::to_string(y));
    if (p == root_ && (y >= n_ || succ_[root_] != succ_[y] + 1))
      return fail("node " + std::to_string(y) + " hangs from the root besides the start source");
    if (p != root_ && (y < n_) == (p < n_)) return fail("non-bipartite tree arc at " + std::to_string(y));
    if (pos[p] >= pos[y]) return fail("parent after child in thread at " + std::to_string(y));
  }
  // sizes via reverse preorder
  std::vector<Index> order(N);
  for (Index y = 0; y < N; ++y) order[pos[y]] = y;
  for (Index k = N; k-- > 1;) size[parent_[order[k]]] += size[order[k]];
  for (Index y = 0; y < N; ++y) {
    if (size[y] != succ_[y]) return fail("succ_num wrong at " + std::to_string(y));
    if (order[pos[y] + size[y] - 1] != last_[y]) return fail("last_succ wrong at " + std::to_string(y));
  }
  // Preorder: each node's subtree is contiguous (checked through ancestors' ranges).
  for (Index y = 0; y < N; ++y) {
    if (y == root_) continue;
    const Index p = parent_[y];
    if (!(pos[y] > pos[p] && pos[y] < pos[p] + size[p])) return fail("subtree not contiguous at " + std::to_string(y));
  }
  // Flows: non-negative, conservation.
  std::vector<double> bal(N, 0.0);
  double mass = 0.0;
  for (Index i = 0; i < n_; ++i) mass += a_[i];
  for (Index y = 0; y < n_ + m_; ++y) {
    if (!(flow_[y] >= 0)) return fail("negative flow at " + std::to_string(y));
    if (parent_[y] == root_) continue;
    const Index src = y < n_ ? y : parent_[y], snk = y < n_ ? parent_[y] : y;
    bal[src] += flow_[y];
    bal[snk] += flow_[y];
  }
  for (Index i = 0; i < n_; ++i)
    if (std::abs(bal[i] - a_[i]) > tol * mass) return fail("supply violated at source " + std::to_string(i));
  for (Index j = 0; j < m_; ++j)
    if (std::abs(bal[n_ + j] - b_[j]) > tol * mass) return fail("demand violated at sink " + std::to_string(j));
  // Strong feasibility: zero-flow arcs point to the root (i.e. belong to a source).
  for (Index y = n_; y < n_ + m_; ++y)
    if (flow_[y] == 0.0) return fail("zero-flow arc pointing away from the root at sink " + std::to_string(y - n_));
  // Potentials: tree arcs tight.
  double scale = 0.0;
  for (Index i = 0; i < n_; ++i)
    for (Index j = 0; j < m_; ++j) scale = std::max(scale, double(std::abs(M[i * ld + j])));
  for (Index y = 0; y < n_ + m_; ++y) {
    const Index p = parent_[y];
    if (p == root_) continue;
    const Index src = y < n_ ? y : p, snk = y < n_ ? p : y;
    const double r = double(M[src * ld + (snk - n_)]) + pi_[src] - pi_[snk];
    if (std::abs(r) > tol * std::max(1.0, scale)) return fail("tree arc not tight at " + std::to_string(y));
  }
  return true;
}

template NetworkSimplex::Outcome NetworkSimplex::solve<double>(const double*, Index, Index, double);
template NetworkSimplex::Outcome NetworkSimplex::solve<float>(const float*, Index, Index, double);
template bool NetworkSimplex::check<double>(const double*, Index, double, std::string*) const;
template bool NetworkSimplex::check<float>(const float*, Index, double, std::string*) const;

}  // namespace gwot::detail
