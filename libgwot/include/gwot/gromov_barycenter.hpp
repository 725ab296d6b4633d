// Gromov-Wasserstein barycenters of S structure matrices (POT's ot.gromov.gromov_barycenters
// and entropic_gromov_barycenters).
//
// Problem: for structure matrices C_1 .. C_S (n_s x n_s) with node weights p_s, a barycenter
// size N with node weights p and weights lambda_s (summing to 1), find
//     C* = argmin_{C in R^{N x N}}  sum_s lambda_s GW(C_s, C, p_s, p),
// GW the discrepancy of gromov.hpp with C in the *second* argument. Algorithm: block coordinate
// descent (G. Peyre, M. Cuturi, J. Solomon, "Gromov-Wasserstein averaging of kernel and
// distance matrices", ICML 2016, Sec. 4): each iteration solves the S GW problems T_s =
// argmin GW(C_s, C) (exact conditional gradient or entropic PGD/PPA), then minimises over C
// with the plans fixed, which has the closed form
//     C = sum_s lambda_s T_s^T C_s T_s (/) p p^T
// for both losses: d/db of (a - b)^2 and of a log(a / b) - a + b vanish at b = a, so the
// T-weighted mean of the C_s entries is the minimiser when C is the second argument of L.
// POT 0.8.2 updates C = exp(sum_s lambda_s T_s^T C_s T_s (/) p p^T) for the KL loss (the exp of
// Peyre et al.'s Prop. 4, which is for C in the *first* argument and applies log to C_s); that
// point does not minimise the objective for the plans, and the iteration can drift from the
// barycenter. GromovBarycenterOptions::pot_kl_update reproduces it.
// Cost per iteration: S GW solves plus S products T^T C_s T (O(n_s^2 N + n_s N^2)).
// Stopping rule (POT's): every check_every iterations, at 0, 10, 20, ..., stop when
// ||C - C_prev||_F <= tol.
//
// Start: init_C, or (empty) the squared Euclidean distances of N points drawn from a standard
// normal in R^2, divided by their maximum (POT's construction; the random stream is gwot's:
// mt19937_64 from `seed` with a Box-Muller transform, the same on every platform, not NumPy's).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gwot/gromov.hpp"
#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// Options of gromov_barycenters and entropic_gromov_barycenters (defaults: POT's).
struct GromovBarycenterOptions {
  /// The inner conditional-gradient options by default: POT 0.8.2 calls gromov_wasserstein
  /// with numItermax = the outer max_iter (1000) and stopThr = 1e-5 (relative), stopThr2 = 1e-9.
  static GromovOptions inner_gw_defaults() {
    GromovOptions o;
    o.max_iter = 1000;
    o.tol_rel = 1e-5;
    o.record_history = false;
    return o;
  }
  /// The inner entropic options by default: POT 0.8.2 calls entropic_gromov_wasserstein with
  /// max_iter = the outer max_iter (1000) and tol = 1e-4.
  static EntropicGromovOptions inner_entropic_defaults() {
    EntropicGromovOptions o;
    o.max_iter = 1000;
    o.tol = 1e-4;
    o.record_history = false;
    return o;
  }

  GWLoss loss = GWLoss::Square;  ///< the loss L of GW; overrides gw.loss and entropic.loss
  /// Outer iterations (POT max_iter = 1000) and the stopping rule: every check_every
  /// iterations (at 0, check_every, 2 check_every, ...), stop when ||C - C_prev||_F <= tol.
  int max_iter = 1000;
  double tol = 1e-9;     ///< see max_iter
  int check_every = 10;  ///< see max_iter
  /// Options of the inner exact GW solves (gromov_barycenters).
  GromovOptions gw = inner_gw_defaults();
  /// Options of the inner entropic GW solves (entropic_gromov_barycenters).
  EntropicGromovOptions entropic = inner_entropic_defaults();
  /// Start each inner solve from the previous iteration's plan (POT 0.8.2: from p_s p^T).
  bool warm_start_plans = false;
  /// KL loss only: POT 0.8.2's update exp(sum_s lambda_s T_s^T C_s T_s (/) p p^T) instead of the
  /// minimiser (see the header comment).
  bool pot_kl_update = false;
  /// Seed of the random start when init_C is empty.
  std::uint64_t seed = 0;
  /// Record ||C - C_prev||_F at every check in the result's history.
  bool record_history = true;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// What the GW barycenter solvers return: the barycenter, the last plans, its objective.
template <class Scalar>
struct GromovBarycenterResult {
  Status status = Status::MaxIterations;  ///< Converged, MaxIterations or NumericalFailure
  int iterations = 0;                     ///< outer iterations run
  Matrix<Scalar> C;                       ///< the barycenter's structure matrix (N x N)
  /// The plans T_s (n_s x N) of the last iteration, from which C was computed.
  std::vector<Matrix<Scalar>> plans;
  /// sum_s lambda_s GW(C_s, C, p_s, p) at the returned C and plans (no entropy term).
  double value = 0.0;
  /// ||C - C_prev||_F at each check (POT's log['err']).
  std::vector<double> history;
  double final_error = 0.0;  ///< the last ||C - C_prev||_F checked
  /// Inner solver iterations summed over the run (conditional-gradient or entropic outer
  /// iterations of the S solves).
  long long inner_iterations = 0;
  /// Inner solves that stopped at their iteration limit, over the run.
  long long inner_not_converged = 0;
  std::string message;  ///< human-readable summary of the run

  /// True for Status::Converged.
  bool converged() const noexcept { return status == Status::Converged; }
};

/// GW barycenter of the matrices Cs (each n_s x n_s, finite; non-negative for the KL loss) by
/// block coordinate descent with exact (conditional-gradient) GW solves. ps: one weight vector
/// per matrix (an empty list, or an empty vector, means uniform); p: the barycenter's N node
/// weights (empty = uniform); lambdas: S weights summing to 1 (empty = uniform); init_C: N x N
/// start (empty = random, see options.seed). Throws gwot::invalid_argument.
GromovBarycenterResult<double> gromov_barycenters(Index N, const std::vector<Matrix<double>>& Cs,
                                                  const std::vector<Vector<double>>& ps,
                                                  VectorCRef<double> p, VectorCRef<double> lambdas,
                                                  const GromovBarycenterOptions& options = {},
                                                  MatrixCRef<double> init_C = Matrix<double>());
/// \overload
GromovBarycenterResult<float> gromov_barycenters(Index N, const std::vector<Matrix<float>>& Cs,
                                                 const std::vector<Vector<float>>& ps, VectorCRef<float> p,
                                                 VectorCRef<float> lambdas,
                                                 const GromovBarycenterOptions& options = {},
                                                 MatrixCRef<float> init_C = Matrix<float>());

/// The same with entropic GW solves at regularisation epsilon > 0 (options.entropic: PGD or
/// PPA, as entropic_gromov_wasserstein).
GromovBarycenterResult<double> entropic_gromov_barycenters(
    Index N, const std::vector<Matrix<double>>& Cs, const std::vector<Vector<double>>& ps,
    VectorCRef<double> p, VectorCRef<double> lambdas, double epsilon,
    const GromovBarycenterOptions& options = {}, MatrixCRef<double> init_C = Matrix<double>());
/// \overload
GromovBarycenterResult<float> entropic_gromov_barycenters(
    Index N, const std::vector<Matrix<float>>& Cs, const std::vector<Vector<float>>& ps,
    VectorCRef<float> p, VectorCRef<float> lambdas, double epsilon,
    const GromovBarycenterOptions& options = {}, MatrixCRef<float> init_C = Matrix<float>());

/// The random start of the solvers above: squared distances of N standard-normal points in R^2
/// (mt19937_64 from seed, Box-Muller), divided by their maximum (all zero for N = 1).
Matrix<double> gromov_barycenter_random_start(Index N, std::uint64_t seed);

}  // namespace gwot
