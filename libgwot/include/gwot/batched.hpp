// Batched Gromov-Wasserstein for many small graphs (n, m <= 16 nodes), the hot path of SPD:
// every (source graph, target graph) pair is an independent GW problem with uniform node
// weights and the square loss.
//
// Algorithm (per problem; Xu et al. 2019 proximal point, the SPD reference code's solver):
//   T0 = p q^T; repeat up to outer_iter times:
//     L = c_s 1^T + 1 c_t^T - 2 Cs T0 Ct^T                  (L (x) T0, Peyre et al. 2016)
//     K = exp(-L / beta) (.) T0        (proximal)   or   exp(-L / beta)   (entropic)
//     a = 1/n; repeat up to inner_iter times: b = q / K^T a, a' = p / K b,
//       stop when |a' - a|_1 / |a|_1 <= inner_tol;  T = diag(a) K diag(b)
//     stop when |T - T0|_1 / |T0|_1 <= outer_tol;  T0 = T
//   value = sum L(T) (.) T.
// beta follows the GWL / SPD convention (cost L, not 2 L): POT's PPA epsilon = 2 beta.
//
// Layout and speed: problems are processed in blocks of W (8 doubles or 16 floats, one
// AVX-512 register per matrix entry): structure of arrays, every arithmetic operation acts on
// W problems at once; OpenMP splits the blocks across threads.
//
// Stopping: Stopping::PerProblem (default) freezes each problem when its own criterion is met
// (results equal solving it alone) and a block stops once all its problems are done;
// Stopping::BatchWide reproduces the reference code, which iterates the whole batch until
// every problem has converged (results then depend on the batch).
//
// Numerical safety: Numerics::Safe (default) shifts L by its row minima before the exp (the
// shift is absorbed by a) and re-solves any problem whose kernel still under- or overflows in
// the log domain, so no NaN and no silently empty plan. Numerics::Reference does exactly what
// the reference does: plain exp and +1e-10 in each division. Where the kernel entries lie far
// below 1e-10 the guards drain the plan's mass and the value comes out ~0, in float64 and
// float32 alike (the guards, not an exp underflow). For 4-node graphs this happens roughly
// when the GW cost of the starting plan p q^T exceeds 33 beta; see docs/batched-gw.md.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// A batch of `count` square matrices of size n x n stored contiguously, row-major, one after
/// the other (a [count, n, n] C-contiguous array). Does not own the data.
template <class Scalar>
struct GraphBatch {
  const Scalar* data = nullptr;  ///< the first entry of the first matrix
  Index count = 0;               ///< number of matrices
  Index n = 0;                   ///< size of each (n x n)
  /// The k-th matrix, row-major.
  const Scalar* graph(Index k) const { return data + k * n * n; }
};

/// GW iterations of the batched solvers: proximal point (the reference's) or entropic.
enum class BatchedSolver { Proximal, Entropic };
/// When the batched solvers stop: each problem on its own, or the batch together.
enum class BatchedStopping { PerProblem, BatchWide };
/// Numerics of the batched solvers: Safe (log-domain fallback) or Reference (the reference code's guards).
enum class BatchedNumerics { Safe, Reference };

/// Options of the batched GW solvers (defaults: the SPD reference parameters).
struct BatchedGWOptions {
  /// Proximal point (the reference's, default) or entropic GW iterations.
  BatchedSolver solver = BatchedSolver::Proximal;
  /// Regularisation weight, GWL / SPD convention (the reference's hard-coded 0.1).
  double beta = 0.1;
  int outer_iter = 100;  ///< outer (proximal / entropic) iterations at most
  int inner_iter = 50;   ///< Sinkhorn iterations per outer iteration at most
  double outer_tol = 1e-3;  ///< relative L1 change of the plan
  double inner_tol = 1e-3;  ///< relative L1 change of the dual a
  /// Each problem stops on its own (PerProblem) or the batch stops together (BatchWide).
  BatchedStopping stopping = BatchedStopping::PerProblem;
  /// Safe (log-domain fallback) or Reference (the reference code's guards, docs/batched-gw.md).
  BatchedNumerics numerics = BatchedNumerics::Safe;
  /// Report GW(T) of the returned plan computed with its own marginals (exact for any plan).
  /// When false, the reference's formula sum L(T) (.) T with uniform p, q is used (the two
  /// agree when the plan's marginals are exact). Numerics::Reference implies false.
  bool exact_value = true;
  /// OpenMP threads (0 = OpenMP default); batches below parallel_min_problems use one.
  int num_threads = 0;
  Index parallel_min_problems = 512;  ///< smaller batches run on one thread

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// What the batched GW solvers return: one value per problem, and counts.
template <class Scalar>
struct BatchedGWResult {
  /// values(i) for the i-th problem (all-pairs: row-major sources x targets).
  Vector<Scalar> values;
  /// Outer iterations each problem used (PerProblem) or the batch used (BatchWide).
  Eigen::VectorXi outer_iterations;
  Index converged = 0;            ///< problems that met the outer tolerance
  Index log_domain_fallbacks = 0; ///< problems re-solved in the log domain (Safe)
  double flops = 0;               ///< floating-point operations executed (SIMD lanes included)
  std::string message;  ///< human-readable summary of the run
};

/// GW between every source and every target graph: values has sources.count * targets.count
/// entries, values(s * targets.count + t) for source s and target t.
BatchedGWResult<double> batched_gw_all_pairs(const GraphBatch<double>& sources,
                                             const GraphBatch<double>& targets,
                                             const BatchedGWOptions& options = {});
/// \overload
BatchedGWResult<float> batched_gw_all_pairs(const GraphBatch<float>& sources,
                                            const GraphBatch<float>& targets,
                                            const BatchedGWOptions& options = {});

/// GW for the listed (source index, target index) pairs.
BatchedGWResult<double> batched_gw(const GraphBatch<double>& sources, const GraphBatch<double>& targets,
                                   const std::vector<std::pair<Index, Index>>& pairs,
                                   const BatchedGWOptions& options = {});
/// \overload
BatchedGWResult<float> batched_gw(const GraphBatch<float>& sources, const GraphBatch<float>& targets,
                                  const std::vector<std::pair<Index, Index>>& pairs,
                                  const BatchedGWOptions& options = {});

/// "proximal" / "entropic", "per_problem" / "batch_wide", "safe" / "reference".
std::string_view to_string(BatchedSolver s) noexcept;
/// The lower-case name of the value (as the Python module and spd_app spell it).
std::string_view to_string(BatchedStopping s) noexcept;
/// The lower-case name of the value (as the Python module and spd_app spell it).
std::string_view to_string(BatchedNumerics n) noexcept;

}  // namespace gwot
