// Primal network simplex for the transportation problem on the complete bipartite graph
// (n sources with supplies a_i > 0, m sinks with demands b_j > 0, arc i -> j of cost M(i, j)).
//
// Internal to libgwot; the public front end is gwot/emd.hpp.
//
// Representation. Nodes 0..n-1 are the sources, n..n+m-1 the sinks, n+m an artificial root.
// Arcs are implicit: the arc of source i and sink j has cost M(i, j) and nothing per arc is
// stored; a basis is a spanning tree on the n+m+1 nodes whose only artificial arc joins the
// root to one source (the first of the start order; cost 0, flow 0, so it never lies on a
// pivot cycle). For every non-root
// node x the tree arc to its parent is stored as parent[x] and its flow as flow[x]; its
// orientation is implied by the node kind (a source's arc points to its parent, a sink's arc
// comes from its parent), because every real arc goes from a source to a sink.
// The tree is kept in preorder: thread[] (next node in preorder, circular through the root),
// rev_thread[], succ_num[] (subtree size) and last_succ[] (last node of the subtree in
// preorder), so a subtree is a contiguous run of the thread and the join of a cycle is found
// by climbing from the two ends by subtree size.
//
// Potentials pi with reduced cost rc(i, j) = M(i, j) + pi[i] - pi[n + j] (0 on tree arcs);
// the transport duals are u_i = -pi[i], v_j = pi[n + j].
//
// Start: the north-west corner solution, built so that its zero-flow arcs point towards the
// root, i.e. a strongly feasible tree (W. H. Cunningham, "A network simplex method",
// Mathematical Programming 11, 1976). The leaving arc is chosen by Cunningham's rule (the last
// blocking arc met when going around the cycle from its join in the direction of the entering
// arc), which keeps the tree strongly feasible and rules out cycling on degenerate pivots.
// Every basis is a feasible transport plan, so a run cut short by the pivot budget still
// returns a plan with the right marginals. Entering arcs are chosen by block search: scan the
// arcs in row-major order from where the last search stopped, in blocks of about sqrt(n m),
// and take the most negative reduced cost of the first block that has one.
#pragma once

#include <string>
#include <vector>

#include "gwot/types.hpp"

namespace gwot::detail {

class NetworkSimplex {
 public:
  enum class Outcome { Optimal, MaxPivots };

  /// New problem: supplies a (n >= 1, all > 0) and demands b (m >= 1, all > 0) with equal
  /// sums (up to rounding). Drops any previous basis.
  void reset(const double* a, Index n, const double* b, Index m);

  /// True when a basis from a previous solve (or the initial one) is available.
  bool has_basis() const noexcept { return has_basis_; }
  /// Replaces the current basis by the north-west corner start (rows and columns in index
  /// order, or in the given orders).
  void cold_start();
  void cold_start(const std::vector<Index>& rows, const std::vector<Index>& cols);
  /// Drops the basis: the next solve starts from the north-west corner solution in the orders
  /// of cost_aware_orders.
  void drop_basis() noexcept { has_basis_ = false; }

  /// Optimises for costs M (row-major, rows n, row stride ld >= m), starting from the
  /// current basis. rel_eps: reduced costs below -rel_eps * max|M| count as negative.
  /// max_pivots = 0: no limit. On return the potentials are recomputed exactly on the tree.
  template <class S>
  Outcome solve(const S* M, Index ld, Index max_pivots, double rel_eps = 1e-12);

  Index n() const noexcept { return n_; }
  Index m() const noexcept { return m_; }
  /// Pivots of the last solve.
  Index pivots() const noexcept { return pivots_; }

  /// Calls f(i, j, flow) for every real arc of the basis (n + m - 1 of them, some with 0 flow).
  template <class F>
  void for_each_basic_arc(F&& f) const {
    for (Index x = 0; x < n_ + m_; ++x) {
      const Index p = parent_[x];
      if (p == root_) continue;
      if (x < n_) f(x, p - n_, flow_[x]);
      else f(p, x - n_, flow_[x]);
    }
  }
  /// Node potentials (n + m + 1 entries, the root last).
  const std::vector<double>& potentials() const noexcept { return pi_; }

  /// Consistency check of the tree structure, flows and potentials (for tests); returns false
  /// with the reason in *why on the first violation.
  template <class S>
  bool check(const S* M, Index ld, double tol, std::string* why) const;

 private:
  template <class S>
  bool find_entering(const S* M, Index ld, double eps, Index& ei, Index& ej, double& rc);
  template <class S>
  void compute_potentials(const S* M, Index ld);
  template <class S>
  void cost_aware_orders(const S* M, Index ld, std::vector<Index>& rows, std::vector<Index>& cols) const;
  void pivot(Index ei, Index ej, double rc);
  void rebuild_thread();

  Index n_ = 0, m_ = 0, root_ = 0;
  std::vector<double> a_, b_;
  std::vector<Index> parent_, thread_, rev_thread_, succ_, last_;
  std::vector<double> flow_, pi_;
  // pivot scratch
  std::vector<Index> path_, a_end_, b_start_, b_end_, old_last_;
  Index next_arc_ = 0;
  Index block_ = 0;
  Index pivots_ = 0;
  bool has_basis_ = false;
};

}  // namespace gwot::detail
