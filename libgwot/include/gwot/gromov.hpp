// Gromov-Wasserstein (GW) optimal transport between two metric-measure spaces or graphs.
//
// Problem: given structure matrices C1 (n x n), C2 (m x m) and node weights p (n), q (m), find
//     T* = argmin_{T in Pi(p, q)}  GW(T) = sum_{i,j,k,l} L(C1_ik, C2_jl) T_ij T_kl.
// GW(T*) is the squared-loss *discrepancy* POT reports; the GW distance of Memoli (2011) is
// gw_distance(value) = 0.5 * sqrt(value) for the square loss.
//
// Losses L(a, b) = f1(a) + f2(b) - h1(a) h2(b) use the tensor-product decomposition of
// G. Peyre, M. Cuturi, J. Solomon, "Gromov-Wasserstein averaging of kernel and distance
// matrices", ICML 2016, Prop. 1:  L (x) T = constC - h1(C1) T h2(C2)^T  with
// constC = f1(C1) p 1^T + 1 q^T f2(C2)^T, so each evaluation costs two matrix products
// (O(n^2 m + n m^2)) and no n^2 m^2 tensor is ever formed.
//   Square: f1 = a^2, f2 = b^2, h1 = a, h2 = 2b.      KL: f1 = a log a - a, f2 = b, h1 = a,
//   h2 = log b (1e-15 added inside the logs, as POT).
// Dense h1(C1) or h2(C2) of low rank r (e.g. squared distances of points in R^d: r <= d + 2)
// are detected and factored exactly (relative residual <= 1e-12), so the products cost
// O(n m r); other matrices use dense products.
// Asymmetric C1 or C2 (directed graphs) use the symmetrised gradient
// (grad(C1, C2) + grad(C1^T, C2^T)) / 2, POT 0.9 semantics.
//
// Solvers
//  * gromov_wasserstein: exact (unregularised) GW by conditional gradient (Frank-Wolfe):
//    linearise, solve an exact OT problem (network simplex, warm-started from the previous
//    basis), closed-form quadratic line search (POT's gromov_wasserstein; Vayer et al. 2019).
//    Each iteration costs one dense matrix product: the product h1 G h2^T is updated
//    incrementally from the sparse OT vertex.
//  * entropic_gromov_wasserstein, solver PGD: projected (mirror) gradient with a Sinkhorn
//    projection, T <- Sinkhorn(p, q, grad GW(T), epsilon) (Peyre et al. 2016; POT 'PGD').
//  * entropic_gromov_wasserstein, solver PPA: proximal point with a KL proximal term,
//    T <- argmin <grad GW(T_k), T> + epsilon KL(T | T_k), i.e. Sinkhorn on the kernel
//    exp(-grad / epsilon) (.) T_k (H. Xu, D. Luo, H. Zha, L. Carin, "Gromov-Wasserstein
//    learning for graph matching and node embedding", ICML 2019; POT 'PPA').
//    Convention: POT feeds grad = 2 L (x) T to the prox step with weight epsilon; the
//    GWL / S-GWL / SPD code feeds L (x) T with weight beta. They coincide for
//    epsilon = 2 beta: use epsilon_from_gwl_beta(beta).
//  * fused variants: objective (1 - alpha) <M, T> + alpha GW(T) (Vayer et al. 2019).
#pragma once

#include <string>
#include <vector>

#include "gwot/emd.hpp"
#include "gwot/sinkhorn.hpp"
#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// The loss L of Gromov-Wasserstein: square or Kullback-Leibler.
enum class GWLoss { Square, KL };

/// Whether C1 and C2 are symmetric. Auto tests both with |C - C^T| <= 1e-10 (POT's test).
enum class Symmetry { Auto, Symmetric, Asymmetric };

/// Options of the conditional-gradient GW solvers (gromov_wasserstein and its fused form; defaults: POT's).
struct GromovOptions {
  GWLoss loss = GWLoss::Square;        ///< the loss L of GW (square or KL)
  Symmetry symmetry = Symmetry::Auto;  ///< whether C1, C2 are symmetric (Auto: checked)
  /// Maximum number of conditional-gradient iterations (POT >= 0.9: 10000; POT 0.8.2: 200).
  int max_iter = 10000;
  /// Stop when the relative or the absolute change of the objective is below these (strict, as
  /// POT's tol_rel, tol_abs).
  double tol_rel = 1e-9;
  double tol_abs = 1e-9;  ///< see tol_rel
  /// Options of the exact OT sub-problems (POT numItermaxEmd = 100000).
  EmdOptions emd = {};
  /// Reuse the network-simplex basis between iterations (same result, fewer pivots).
  bool warm_start_emd = true;
  /// Relative tolerance on |sum p - sum q| and of the start plan's marginals (never below 100
  /// ulps of the scalar type: 1.2e-5 for float).
  double mass_tol = 1e-6;
  /// Record the objective after every iteration in the result's history.
  bool record_history = true;  ///< fill GromovResult::history

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// Iterations of entropic_gromov_wasserstein: PGD (entropic, POT's) or PPA (proximal point).
enum class EntropicSolver { PGD, PPA };

/// Options of the entropic and proximal GW solvers (entropic_gromov_wasserstein and its fused form).
struct EntropicGromovOptions {
  /// The inner Sinkhorn options by default: SinkhornOptions with check_every = 1.
  static SinkhornOptions inner_sinkhorn_defaults() {
    SinkhornOptions o;
    o.check_every = 1;
    return o;
  }

  GWLoss loss = GWLoss::Square;                ///< the loss L of GW (square or KL)
  Symmetry symmetry = Symmetry::Auto;          ///< whether C1, C2 are symmetric (Auto: checked)
  EntropicSolver solver = EntropicSolver::PGD;  ///< PGD (entropic, POT's) or PPA (proximal)
  /// Outer iterations (POT max_iter = 1000) and the stopping rule: every check_every outer
  /// iterations, stop when ||T - T_prev||_F <= tol (POT: every 10, tol 1e-9).
  int max_iter = 1000;
  double tol = 1e-9;      ///< see max_iter
  int check_every = 10;   ///< see max_iter
  /// Additional stopping rule of the GWL / S-GWL code: also stop when
  /// ||T - T_prev||_1 / ||T_prev||_1 < relative_l1_tol, checked every iteration (0 = off); the
  /// result's final_error then holds that relative change.
  double relative_l1_tol = 0.0;
  /// Inner Sinkhorn solver: POT's 1000 iterations and tol 1e-9, but the stopping rule is
  /// checked every iteration (POT: every 10), because the fused iteration computes the column
  /// sums it needs anyway; set sinkhorn.check_every = 10 to reproduce POT's inner iteration
  /// counts exactly. For PPA, POT and Xu et al. suggest inner max_iter = 1. method Auto picks
  /// the log domain when epsilon is small against the cost range.
  SinkhornOptions sinkhorn = inner_sinkhorn_defaults();
  /// Keep the Sinkhorn dual (log-scalings) from one outer iteration to the next (POT
  /// warmstart; the GWL code always does this for PPA). Changes the inner iterates only, not
  /// the fixed points.
  bool warm_start_duals = true;
  /// Relative tolerance on |sum p - sum q| (never below 100 ulps of the scalar type).
  double mass_tol = 1e-6;
  bool record_history = true;  ///< fill GromovResult::history

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// POT's PPA epsilon equivalent to the beta of the GWL / S-GWL / SPD code.
constexpr double epsilon_from_gwl_beta(double beta) noexcept { return 2.0 * beta; }

/// What the GW solvers return: plan, value and its parts, duals, iterations and a status.
template <class Scalar>
struct GromovResult {
  Status status = Status::MaxIterations;  ///< Converged, MaxIterations or NumericalFailure
  int iterations = 0;                     ///< outer iterations run
  Matrix<Scalar> plan;                    ///< the transport plan T (n x m)
  /// GW(T) = <L (x) T, T> (no entropy term): POT's log['gw_dist']. For fused problems this is
  /// the fused objective (1 - alpha) <M, T> + alpha GW(T); gw_part and linear_part split it.
  double value = 0.0;
  double gw_part = 0.0;      ///< GW(T) of a fused problem (= value otherwise)
  double linear_part = 0.0;  ///< <M, T> of a fused problem (0 otherwise)
  /// Objective after each iteration (CG) or at each check (entropic): GW(T), or the fused
  /// objective for fused problems.
  std::vector<double> history;
  /// Duals of the last linear sub-problem (CG: exact OT duals of the linearised cost;
  /// entropic: Sinkhorn potentials f, g of the last projection). Their centred versions are
  /// the gradients of the value with respect to p and q (POT).
  Vector<Scalar> u;
  Vector<Scalar> v;  ///< see u
  /// Last stopping quantity (CG: relative change of the objective; entropic: ||dT||_F).
  double final_error = 0.0;
  /// Inner iterations summed over the run (Sinkhorn iterations or simplex pivots).
  long long inner_iterations = 0;
  std::string message;  ///< human-readable summary of the run

  /// True for Status::Converged.
  bool converged() const noexcept { return status == Status::Converged; }
};

/// Squared-loss discrepancy -> the GW distance of Memoli (0.5 sqrt(value)); as POT advises.
double gw_distance(double value);

// --- exact GW (conditional gradient) -------------------------------------------------------
/// Empty p or q means uniform; G0 empty means p q^T, otherwise it must be in Pi(p, q).
GromovResult<double> gromov_wasserstein(MatrixCRef<double> C1, MatrixCRef<double> C2,
                                        VectorCRef<double> p, VectorCRef<double> q,
                                        const GromovOptions& options = {},
                                        MatrixCRef<double> G0 = Matrix<double>());
/// \overload
GromovResult<float> gromov_wasserstein(MatrixCRef<float> C1, MatrixCRef<float> C2,
                                       VectorCRef<float> p, VectorCRef<float> q,
                                       const GromovOptions& options = {},
                                       MatrixCRef<float> G0 = Matrix<float>());

/// Fused GW: (1 - alpha) <M, T> + alpha GW(T) by conditional gradient; M is n x m, alpha in
/// [0, 1]; p, q, G0 as gromov_wasserstein.
GromovResult<double> fused_gromov_wasserstein(MatrixCRef<double> M, MatrixCRef<double> C1,
                                              MatrixCRef<double> C2, VectorCRef<double> p,
                                              VectorCRef<double> q, double alpha = 0.5,
                                              const GromovOptions& options = {},
                                              MatrixCRef<double> G0 = Matrix<double>());
/// \overload
GromovResult<float> fused_gromov_wasserstein(MatrixCRef<float> M, MatrixCRef<float> C1,
                                             MatrixCRef<float> C2, VectorCRef<float> p,
                                             VectorCRef<float> q, double alpha = 0.5,
                                             const GromovOptions& options = {},
                                             MatrixCRef<float> G0 = Matrix<float>());

// --- entropic / proximal GW ----------------------------------------------------------------
/// G0 empty means p q^T; it need not satisfy the marginals (POT).
GromovResult<double> entropic_gromov_wasserstein(MatrixCRef<double> C1, MatrixCRef<double> C2,
                                                 VectorCRef<double> p, VectorCRef<double> q,
                                                 double epsilon,
                                                 const EntropicGromovOptions& options = {},
                                                 MatrixCRef<double> G0 = Matrix<double>());
/// \overload
GromovResult<float> entropic_gromov_wasserstein(MatrixCRef<float> C1, MatrixCRef<float> C2,
                                                VectorCRef<float> p, VectorCRef<float> q,
                                                double epsilon,
                                                const EntropicGromovOptions& options = {},
                                                MatrixCRef<float> G0 = Matrix<float>());

/// Entropic fused GW: (1 - alpha) <M, T> + alpha GW(T) with the entropic / proximal iterations;
/// the other arguments as entropic_gromov_wasserstein.
GromovResult<double> entropic_fused_gromov_wasserstein(
    MatrixCRef<double> M, MatrixCRef<double> C1, MatrixCRef<double> C2, VectorCRef<double> p,
    VectorCRef<double> q, double epsilon, double alpha = 0.5,
    const EntropicGromovOptions& options = {}, MatrixCRef<double> G0 = Matrix<double>());
/// \overload
GromovResult<float> entropic_fused_gromov_wasserstein(
    MatrixCRef<float> M, MatrixCRef<float> C1, MatrixCRef<float> C2, VectorCRef<float> p,
    VectorCRef<float> q, double epsilon, double alpha = 0.5,
    const EntropicGromovOptions& options = {}, MatrixCRef<float> G0 = Matrix<float>());

// --- sparse structure matrices (square loss) -----------------------------------------------
/// The same solvers with sparse C1, C2 (e.g. graph adjacency matrices): the products
/// C1 T C2^T are sparse-times-dense and the memory is linear in the edges plus the plan.
/// Square loss only (the KL loss needs log C2, which is dense). An empty M means no linear term.
GromovResult<double> entropic_gromov_wasserstein(const SparseMatrix<double>& C1,
                                                 const SparseMatrix<double>& C2,
                                                 VectorCRef<double> p, VectorCRef<double> q,
                                                 double epsilon,
                                                 const EntropicGromovOptions& options = {},
                                                 MatrixCRef<double> G0 = Matrix<double>());
/// \overload
GromovResult<float> entropic_gromov_wasserstein(const SparseMatrix<float>& C1,
                                                const SparseMatrix<float>& C2,
                                                VectorCRef<float> p, VectorCRef<float> q,
                                                double epsilon,
                                                const EntropicGromovOptions& options = {},
                                                MatrixCRef<float> G0 = Matrix<float>());
/// \overload
GromovResult<double> entropic_fused_gromov_wasserstein(
    MatrixCRef<double> M, const SparseMatrix<double>& C1, const SparseMatrix<double>& C2,
    VectorCRef<double> p, VectorCRef<double> q, double epsilon, double alpha = 0.5,
    const EntropicGromovOptions& options = {}, MatrixCRef<double> G0 = Matrix<double>());
/// \overload
GromovResult<float> entropic_fused_gromov_wasserstein(
    MatrixCRef<float> M, const SparseMatrix<float>& C1, const SparseMatrix<float>& C2,
    VectorCRef<float> p, VectorCRef<float> q, double epsilon, double alpha = 0.5,
    const EntropicGromovOptions& options = {}, MatrixCRef<float> G0 = Matrix<float>());
/// \overload
GromovResult<double> gromov_wasserstein(const SparseMatrix<double>& C1,
                                        const SparseMatrix<double>& C2, VectorCRef<double> p,
                                        VectorCRef<double> q, const GromovOptions& options = {},
                                        MatrixCRef<double> G0 = Matrix<double>());
/// \overload
GromovResult<float> gromov_wasserstein(const SparseMatrix<float>& C1,
                                       const SparseMatrix<float>& C2, VectorCRef<float> p,
                                       VectorCRef<float> q, const GromovOptions& options = {},
                                       MatrixCRef<float> G0 = Matrix<float>());

// --- helpers (POT's tensor_product / gwloss) and gradients --------------------------------
/// L (x) T = constC - h1(C1) T h2(C2)^T for the given loss (n x m). Empty p, q: uniform.
Matrix<double> gw_tensor_product(MatrixCRef<double> C1, MatrixCRef<double> C2,
                                 VectorCRef<double> p, VectorCRef<double> q,
                                 MatrixCRef<double> T, GWLoss loss = GWLoss::Square);
/// \overload
Matrix<float> gw_tensor_product(MatrixCRef<float> C1, MatrixCRef<float> C2, VectorCRef<float> p,
                                VectorCRef<float> q, MatrixCRef<float> T,
                                GWLoss loss = GWLoss::Square);
/// GW(T) = <L (x) T, T>.
double gw_loss(MatrixCRef<double> C1, MatrixCRef<double> C2, VectorCRef<double> p,
               VectorCRef<double> q, MatrixCRef<double> T, GWLoss loss = GWLoss::Square);
/// \overload
double gw_loss(MatrixCRef<float> C1, MatrixCRef<float> C2, VectorCRef<float> p,
               VectorCRef<float> q, MatrixCRef<float> T, GWLoss loss = GWLoss::Square);

/// Gradients of the GW value at a solution (POT's gromov_wasserstein2 gradients):
///   square: dC1 = 2 C1 (.) p p^T - 2 T C2 T^T,  dC2 = 2 C2 (.) q q^T - 2 T^T C1 T;
///   KL:     dC1 = log(C1) (.) p p^T - T log(C2) T^T,  dC2 = q q^T - (T^T C1 T) (./) C2;
///   dp = u - mean(u), dq = v - mean(v) from the duals of the result.
template <class Scalar>
struct GromovGradients {
  Matrix<Scalar> dC1;  ///< d value / d C1
  Matrix<Scalar> dC2;  ///< d value / d C2
  Vector<Scalar> dp;   ///< d value / d p
  Vector<Scalar> dq;   ///< d value / d q
};
/// The gradients above, from the inputs of a solve and its result.
GromovGradients<double> gromov_gradients(MatrixCRef<double> C1, MatrixCRef<double> C2,
                                         VectorCRef<double> p, VectorCRef<double> q,
                                         const GromovResult<double>& result,
                                         GWLoss loss = GWLoss::Square);
/// \overload
GromovGradients<float> gromov_gradients(MatrixCRef<float> C1, MatrixCRef<float> C2,
                                        VectorCRef<float> p, VectorCRef<float> q,
                                        const GromovResult<float>& result,
                                        GWLoss loss = GWLoss::Square);

/// The lower-case name of the value (as the Python module and spd_app spell it).
std::string_view to_string(GWLoss loss) noexcept;
/// The lower-case name of the value (as the Python module and spd_app spell it).
std::string_view to_string(EntropicSolver solver) noexcept;
/// "auto", "symmetric", "asymmetric".
std::string_view to_string(Symmetry s) noexcept;

}  // namespace gwot
