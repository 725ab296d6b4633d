// Entropic unbalanced optimal transport: the marginals are penalised by a Kullback-Leibler
// divergence instead of being imposed (POT's ot.sinkhorn_unbalanced, method 'sinkhorn').
//
// Problem: for non-negative a (n), b (m), any total masses, and a cost M (n x m),
//     T* = argmin_{T >= 0} <T, M> + reg * sum_ij T_ij (log T_ij - 1)
//                          + reg_m * KL(T 1 | a) + reg_m * KL(T^T 1 | b),
// KL the generalised Kullback-Leibler divergence KL(x | y) = sum x log(x / y) - x + y. (POT's
// docstring writes the entropy as sum T log T; its iterations, and these, minimise the form
// above: without the -1 the optimum would be that of M + reg, which differs when the
// marginals are free.) Its
// solution is T* = diag(u) K diag(v), K = exp(-M / reg), found by the generalised Sinkhorn
// scaling u = (a / K v)^phi, v = (b / K^T u)^phi, phi = reg_m / (reg_m + reg)
// (L. Chizat, G. Peyre, B. Schmitzer, F.-X. Vialard, "Scaling algorithms for unbalanced
// transport problems", Math. Comp. 2018; C. Frogner et al., NeurIPS 2015). Two passes over K
// per iteration, O(nm); OpenMP over rows (K and its transpose are both kept, so each pass
// reads rows).
//
// As POT: u and v start at 1/n and 1/m; the kernel is not shifted by min M (a shift would
// change the unbalanced problem, unlike the balanced one); after each iteration
// err = (|u - u'|_inf / max(|u|_inf, |u'|_inf, 1) + the same for v) / 2 is compared with tol;
// a zero in K^T u or a non-finite scaling ends the run with the previous, finite iterate
// (Status::NumericalFailure: reg too small for the kernel; raise reg or rescale M).
#pragma once

#include <string>

#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// Options of sinkhorn_unbalanced (defaults: POT's ot.sinkhorn_unbalanced).
struct UnbalancedOptions {
  /// Maximum number of scaling iterations (POT numItermax = 1000).
  int max_iter = 1000;
  /// Stop when err < tol (POT stopThr = 1e-6).
  double tol = 1e-6;
  /// OpenMP threads (0 = OpenMP's default); problems with n * m below parallel_min_entries
  /// run on one thread.
  int num_threads = 0;
  Index parallel_min_entries = 1 << 14;  ///< see num_threads
  /// Form the n x m plan in the result (the scalings and costs are always returned).
  bool compute_plan = true;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  void validate() const;  ///< throws gwot::invalid_argument naming the option
};

/// What sinkhorn_unbalanced returns: plan, scalings, costs, iterations and a status.
template <class Scalar>
struct UnbalancedResult {
  Status status = Status::MaxIterations;  ///< Converged, MaxIterations or NumericalFailure
  int iterations = 0;             ///< scaling iterations run
  double error = 0.0;             ///< the last err of the stopping rule
  Matrix<Scalar> plan;            ///< T = diag(u) K diag(v) (empty when not compute_plan)
  Vector<Scalar> log_u;           ///< log of the scalings (log(u + 1e-300), as POT's log)
  Vector<Scalar> log_v;           ///< see log_u
  double transport_cost = 0.0;    ///< <T, M> (POT's sinkhorn_unbalanced2)
  double objective = 0.0;         ///< the whole objective of the problem above, at T
  double mass = 0.0;              ///< sum T, the mass transported
  std::string message;  ///< human-readable summary of the run

  /// True for Status::Converged.
  bool converged() const noexcept { return status == Status::Converged; }
};

/// Unbalanced Sinkhorn. a (n), b (m): non-negative, finite, positive total mass each (their
/// totals may differ); empty = uniform (1/n, 1/m), as POT. M: n x m, finite. reg, reg_m:
/// finite and > 0. Throws gwot::invalid_argument for invalid input or options.
UnbalancedResult<double> sinkhorn_unbalanced(VectorCRef<double> a, VectorCRef<double> b,
                                             MatrixCRef<double> M, double reg, double reg_m,
                                             const UnbalancedOptions& options = {});
/// \overload
UnbalancedResult<float> sinkhorn_unbalanced(VectorCRef<float> a, VectorCRef<float> b,
                                            MatrixCRef<float> M, double reg, double reg_m,
                                            const UnbalancedOptions& options = {});

}  // namespace gwot
