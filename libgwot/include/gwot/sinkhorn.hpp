// Entropy-regularised optimal transport by Sinkhorn-Knopp matrix scaling.
//
// Problem: given histograms a (n), b (m) with equal mass and a cost matrix M (n x m), find
//     T* = argmin_{T >= 0, T 1 = a, T^T 1 = b}  <T, M> + reg * sum_ij T_ij log T_ij,
// whose solution is T* = diag(exp(log_u)) exp(-M / reg) diag(exp(log_v)) (R. Sinkhorn,
// P. Knopp 1967; M. Cuturi, "Sinkhorn distances", NeurIPS 2013).
//
// Methods
//  * Kernel: the classical scaling iterations v = b / (K^T u), u = a / (K v) on
//    K = exp(-(M - min M) / reg). Each iteration makes ONE pass over K: the row products K v
//    and the column products K^T u are fused row by row, so the column marginal used by the
//    stopping rule comes for free. O(nm) per iteration.
//  * Log: the same iterations on the log-scalings, stabilised by a log-sum-exp per row; one
//    exp per entry per iteration. Safe for any reg > 0.
//  * EpsilonScaling: log-domain iterations on a decreasing sequence of regularisations,
//    each warm-started from the previous one, ending at reg; for very small reg, where plain
//    iterations converge slowly.
//  * Auto (default): Kernel when the kernel range (max M - min M) / reg is small enough that
//    neither K nor the scalings can under- or overflow, EpsilonScaling when it exceeds
//    SinkhornOptions::epsilon_scaling_threshold, Log otherwise; a Kernel run that meets a
//    numerical failure resumes in the log domain from its last finite iterate.
//
// Stopping rule (POT's): every check_every iterations, the norm of the column-marginal error
// T^T 1 - b (the row marginals are exact after the u-update) is compared with tol.
// Defaults equal POT's ot.sinkhorn: 1000 iterations, tol 1e-9, L2 norm, checked every 10.
//
// Parallelism: OpenMP over rows when n * m is large; the result does not depend on the
// number of threads beyond floating-point summation order.
#pragma once

#include <string>

#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// How sinkhorn iterates (see the header comment).
enum class SinkhornMethod { Auto, Kernel, Log, EpsilonScaling };

/// Norm of the marginal error used by stopping rules.
enum class MarginalNorm { L1, L2, Linf };

/// Options of sinkhorn (defaults: POT's ot.sinkhorn).
struct SinkhornOptions {
  SinkhornMethod method = SinkhornMethod::Auto;  ///< see the header comment
  /// Maximum number of Sinkhorn iterations (POT numItermax). For EpsilonScaling, the budget
  /// of the final stage; the intermediate stages have epsilon_scaling_stage_iter each.
  int max_iter = 1000;
  /// Stop when the marginal error is below tol (POT stopThr).
  double tol = 1e-9;
  /// Check the stopping rule every check_every iterations (POT: 10).
  int check_every = 10;
  MarginalNorm norm = MarginalNorm::L2;  ///< norm of the marginal error (POT: L2)
  /// Relative tolerance on |sum a - sum b| / max(sum a, sum b); larger mismatches are
  /// rejected as invalid input (never below 100 ulps of the scalar type: 1.2e-5 for float).
  double mass_tol = 1e-6;
  /// Auto picks Kernel when (max M - min M) / reg <= this bound (0 = a bound derived from the
  /// scalar type: 200 for double, 30 for float).
  double kernel_range_limit = 0.0;
  /// Auto picks EpsilonScaling when (max M - min M) / reg exceeds this.
  double epsilon_scaling_threshold = 1e4;
  /// Regularisation of the first stage as a multiple of (max M - min M) (0 = 1.0).
  double epsilon_scaling_start = 0.0;
  /// Ratio between consecutive stages, in (0, 1).
  double epsilon_scaling_factor = 0.25;
  /// Iteration budget of each intermediate stage, and its relative tolerance.
  int epsilon_scaling_stage_iter = 100;
  double epsilon_scaling_stage_tol = 1e-4;  ///< see epsilon_scaling_stage_iter
  /// OpenMP threads (0 = OpenMP's default); problems with n * m below parallel_min_entries
  /// run on one thread.
  int num_threads = 0;
  Index parallel_min_entries = 1 << 14;  ///< see num_threads
  /// Form the n x m plan in the result (the potentials are always returned).
  bool compute_plan = true;

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  void validate() const;  ///< throws gwot::invalid_argument naming the option
};

/// Optional warm start: log-scalings (POT's `warmstart=(log u, log v)` convention, so the
/// potentials of a previous result can be passed back as they are). Empty vectors mean cold
/// start (u = 1/n, v = 1/m). Only log_u is used: the iteration recomputes v from u first;
/// log_v is accepted (size m) so that POT-style (log_u, log_v) pairs can be passed as they are.
template <class Scalar>
struct SinkhornWarmStart {
  Vector<Scalar> log_u;  ///< log u (n), or empty
  Vector<Scalar> log_v;  ///< log v (m), or empty
};

/// What sinkhorn returns: plan, scalings and potentials, costs, iterations and a status.
template <class Scalar>
struct SinkhornResult {
  Status status = Status::NumericalFailure;  ///< Converged, MaxIterations or NumericalFailure
  SinkhornMethod method = SinkhornMethod::Auto;  ///< method that produced the result
  int iterations = 0;          ///< Sinkhorn iterations run (all stages)
  double marginal_error = 0.0;  ///< last measured column-marginal error (in options.norm)
  Matrix<Scalar> plan;          ///< T (empty when options.compute_plan is false)
  Vector<Scalar> log_u;         ///< log-scalings: T = diag(e^log_u) e^{-M/reg} diag(e^log_v)
  Vector<Scalar> log_v;         ///< see log_u
  Vector<Scalar> f;             ///< dual potential f = reg * log_u
  Vector<Scalar> g;             ///< dual potential g = reg * log_v
  double transport_cost = 0.0;  ///< <T, M> (POT's sinkhorn2)
  double objective = 0.0;       ///< <T, M> + reg * sum T log T
  std::string message;  ///< human-readable summary of the run

  /// True for Status::Converged.
  bool converged() const noexcept { return status == Status::Converged; }
};

/// Sinkhorn-Knopp. a (n) and b (m) are non-negative with equal sums; an empty a (or b) means
/// uniform weights, as in POT. M is n x m and finite; reg > 0.
/// Throws gwot::invalid_argument for invalid input or options.
SinkhornResult<double> sinkhorn(VectorCRef<double> a, VectorCRef<double> b, MatrixCRef<double> M,
                                double reg, const SinkhornOptions& options = {},
                                const SinkhornWarmStart<double>& warm_start = {});
/// \overload
SinkhornResult<float> sinkhorn(VectorCRef<float> a, VectorCRef<float> b, MatrixCRef<float> M,
                               float reg, const SinkhornOptions& options = {},
                               const SinkhornWarmStart<float>& warm_start = {});

/// The lower-case name of the value (as the Python module and spd_app spell it).
std::string_view to_string(SinkhornMethod m) noexcept;
/// "l1", "l2", "linf".
std::string_view to_string(MarginalNorm n) noexcept;

}  // namespace gwot
