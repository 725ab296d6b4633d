// Entropic Wasserstein barycenter of histograms on a common support (POT's ot.barycenter,
// method 'sinkhorn').
//
// Problem: for k histograms a_1 .. a_k (the columns of A, n x k), weights w (summing to 1)
// and a cost M (n x n) between the support points,
//     b* = argmin_b  sum_l w_l W_reg(b, a_l),
// W_reg the entropic OT cost of sinkhorn.hpp. Algorithm: iterative Bregman projections
// (J.-D. Benamou, G. Carlier, M. Cuturi, L. Nenna, G. Peyre, "Iterative Bregman projections
// for regularized transportation problems", SIAM J. Sci. Comput. 37(2), 2015), with POT's
// update and stopping rule: scalings U (n x k), each iteration
//     UKv = U (.) K (A (/) K U),   U = U (.) b (/) UKv,   b = exp(log(UKv) w),
// two n x n x k products (Eigen's, multithreaded); every 10 iterations (at 1, 11, 21, ...)
// err = sum_i std_l(UKv(i, l)) is compared with tol. As POT, both products use K, which is
// exact for a symmetric M (the usual case: distances between the support points).
//
// The start: U = 1 (Benamou et al.'s). POT 0.8.2 starts from U = g (/) UKv_0, g the
// *unweighted* geometric mean of UKv_0 = K (A (/) colsum K); the iterations keep
// prod_l U(:, l)^w_l fixed, so with non-uniform weights POT's iterates converge to a point that
// is not the weighted barycenter (the first-order condition sum_l w_l f_l = constant fails by
// about 1e-2 on the test case; with uniform weights both starts give the same barycenter).
// BarycenterOptions::pot_start reproduces POT's iterates.
#pragma once

#include <string>

#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// Options of barycenter (defaults: POT's ot.barycenter).
struct BarycenterOptions {
  /// Maximum number of iterations (POT numItermax = 10000).
  int max_iter = 10000;
  /// Stop when err < tol (POT stopThr = 1e-4), checked at iterations 1, 11, 21, ...
  double tol = 1e-4;
  /// Start from POT 0.8.2's scalings instead of U = 1: the same iterates as POT, but with
  /// non-uniform weights a fixed point that is not the barycenter (see the header comment).
  bool pot_start = false;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// What barycenter returns: the barycenter, iterations, the last error and a status.
template <class Scalar>
struct BarycenterResult {
  Status status = Status::MaxIterations;  ///< Converged, MaxIterations or NumericalFailure
  int iterations = 0;     ///< iterations run (POT's log['niter'] is this minus 1)
  double error = 0.0;     ///< the last err of the stopping rule
  Vector<Scalar> barycenter;  ///< b (n), the weighted geometric mean of the columns of UKv
  std::string message;    ///< human-readable summary of the run

  /// True for Status::Converged.
  bool converged() const noexcept { return status == Status::Converged; }
};

/// Entropic barycenter of the columns of A (n x k, non-negative, finite, each of total mass
/// 1 within 1e-6), for the cost M (n x n, finite), reg > 0 and weights w (k, non-negative,
/// summing to 1 within 1e-6; empty = uniform 1/k). Throws gwot::invalid_argument.
BarycenterResult<double> barycenter(MatrixCRef<double> A, MatrixCRef<double> M, double reg,
                                    VectorCRef<double> weights, const BarycenterOptions& options = {});
/// \overload
BarycenterResult<float> barycenter(MatrixCRef<float> A, MatrixCRef<float> M, double reg,
                                   VectorCRef<float> weights, const BarycenterOptions& options = {});

}  // namespace gwot
