// Exact (unregularised) optimal transport — the earth mover's distance — by the network
// simplex method on the complete bipartite graph.
//
// Problem: min_{T >= 0, T 1 = a, T^T 1 = b} <T, M> for histograms a (n), b (m) of equal mass.
// Algorithm: primal network simplex with a spanning-tree basis and block-search pivoting
// (G. B. Dantzig 1951; the block search rule of LEMON's NetworkSimplex, P. Kovacs,
// "Minimum-cost flow algorithms: an experimental evaluation", Optimization Methods and
// Software 30(1), 2015, which POT's ot.emd also derives from). Strongly polynomial in
// practice; each pivot costs O(n + m) plus the search. All indices are 64-bit, so problems
// with n * m above 2^31 entries are handled (POT before 0.9.1 silently truncated them).
//
// A solved basis can be reused: EmdSolver keeps the spanning tree of its last solve and
// starts the next one (same a and b, new M) from it, which is what conditional-gradient
// Gromov-Wasserstein needs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// Options of emd and EmdSolver (defaults: POT's ot.emd).
struct EmdOptions {
  /// Maximum number of simplex pivots (POT numItermax = 100000 by default; 0 = no limit).
  Index max_iter = 100000;
  /// Relative tolerance on |sum a - sum b| / max(sum a, sum b); larger mismatches are invalid
  /// input (POT check_marginals; never below 100 ulps of the scalar type).
  double mass_tol = 1e-6;
  /// The duals are unique only up to a constant c (u + c, v - c). As POT's center_dual
  /// (ot.lp.center_ot_dual): choose c so that a . u == b . v.
  bool center_dual = true;
  /// Fill the dense n x m plan in the result (the sparse flow is always returned).
  bool dense_plan = true;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// One non-zero entry of a transport plan.
template <class Scalar>
struct FlowEntry {
  Index i;      ///< row (source point)
  Index j;      ///< column (target point)
  Scalar mass;  ///< mass moved from i to j
};

/// What emd and EmdSolver::solve return: plan, flow, duals, cost and a status.
template <class Scalar>
struct EmdResult {
  /// Optimal; MaxIterations (the plan is feasible but not proven optimal); Infeasible is not
  /// possible on a complete bipartite graph with equal masses and is never returned here.
  Status status = Status::MaxIterations;
  Index iterations = 0;              ///< simplex pivots
  Matrix<Scalar> plan;               ///< n x m (empty when options.dense_plan is false)
  std::vector<FlowEntry<Scalar>> flow;  ///< the non-zero entries of the plan (<= n + m - 1)
  /// Row duals: u_i + v_j <= M_ij, equality where T_ij > 0, up to the simplex's optimality
  /// tolerance 1e-12 max|M| (with costs spanning 1 to 1e12, that is 1: docs/reliability.md).
  Vector<Scalar> u;
  Vector<Scalar> v;                  ///< column duals
  double cost = 0.0;                 ///< <T, M>
  std::string message;  ///< human-readable summary of the run

  /// True for Status::Optimal.
  bool optimal() const noexcept { return status == Status::Optimal; }
};

/// Exact OT. a (n), b (m): non-negative, equal total mass (empty = uniform, as in POT);
/// M: n x m, finite. Throws gwot::invalid_argument for invalid input or options.
EmdResult<double> emd(VectorCRef<double> a, VectorCRef<double> b, MatrixCRef<double> M,
                      const EmdOptions& options = {});
/// \overload
EmdResult<float> emd(VectorCRef<float> a, VectorCRef<float> b, MatrixCRef<float> M,
                     const EmdOptions& options = {});

/// Reusable exact OT solver for a fixed pair of histograms: solve(M) warm-starts from the
/// spanning tree of the previous solve (the basis stays primal feasible when only M changes).
template <class Scalar>
class EmdSolver {
 public:
  /// A solver for the histograms a (n) and b (m), checked as emd checks them.
  EmdSolver(VectorCRef<Scalar> a, VectorCRef<Scalar> b, const EmdOptions& options = {});
  ~EmdSolver();
  EmdSolver(EmdSolver&&) noexcept;             ///< moves the solver and its basis
  EmdSolver& operator=(EmdSolver&&) noexcept;  ///< moves the solver and its basis
  EmdSolver(const EmdSolver&) = delete;
  EmdSolver& operator=(const EmdSolver&) = delete;

  /// Solves for cost M (n x m), starting from the previous basis when there is one.
  EmdResult<Scalar> solve(MatrixCRef<Scalar> M);
  /// Forget the previous basis (the next solve starts cold).
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

extern template class EmdSolver<double>;
extern template class EmdSolver<float>;

}  // namespace gwot
