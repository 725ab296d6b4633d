// The GW objective f(T) = (1 - alpha) <M, T> + alpha <L (x) T, T> and its gradient, built on
// the tensor-product decomposition L (x) T = c1 1^T + 1 c2^T - h1(C1) T h2(C2)^T.
// Structure matrices may be dense or sparse (CSR); the plan is always dense.
#pragma once

#include <omp.h>

#include <vector>

#include "gwot/emd.hpp"
#include "gwot/gromov.hpp"

namespace gwot::detail {

/// One tensor-product decomposition: constC = c1 1^T + 1 c2^T, product H1 T H2T.
template <class S>
struct GWPart {
  Vector<S> c1, c2;
  bool sparse = false;
  // Dense h1(C1) (n x n) and h2(C2)^T (m x m); stored only when not factored below.
  Matrix<S> H1, H2T;
  // Dense f1(C1), f2(C2) (the constant term, exact for any marginals). The square loss keeps
  // none: f = C^2 entrywise is read from the caller's matrices (sq1, sq2; transposed for the
  // second part of an asymmetric problem), so no n x n copy is made.
  Matrix<S> F1, F2;
  const MatrixCRef<S>* sq1 = nullptr;
  const MatrixCRef<S>* sq2 = nullptr;
  bool sq_transposed = false;
  SparseMatrix<S> S1, S2T;     // sparse: the same, CSR
  SparseMatrix<S> SF1, SF2;
  // Exact low-rank factors when h1(C1) or h2(C2)^T has small rank r (squared distances of
  // points in R^d have rank <= d + 2): H1 = U1 V1^T, H2T = U2 V2^T, products in O(n m r).
  bool low_rank1 = false, low_rank2 = false;
  Matrix<S> U1, V1, U2, V2;
  double weight = 1.0;         // weight in the gradient (2 symmetric, 1 + 1 asymmetric)

  Index n() const { return c1.size(); }
  Index m() const { return c2.size(); }

  /// f1(C1) r and f2(C2) c.
  Vector<S> f1_times(const Vector<S>& r) const;
  Vector<S> f2_times(const Vector<S>& c) const;

  /// out = H1 T H2T (tmp: n x m scratch).
  void product(const Matrix<S>& T, Matrix<S>& out, Matrix<S>& tmp) const;
  /// out = H1 G H2T for a sparse plan G given by its non-zero entries.
  void product_flow(const std::vector<FlowEntry<S>>& flow, Matrix<S>& out, Matrix<S>& tmp) const;
};

template <class S>
struct GWObjective {
  std::vector<GWPart<S>> parts;  // 1 part (symmetric) or 2 (asymmetric: C and C^T)
  Matrix<S> lin;                 // (1 - alpha) M, or empty
  Matrix<S> M;                   // the unscaled linear cost (for reporting), or empty
  double alpha = 1.0;            // weight of the GW term
  Index n = 0, m = 0;

  /// grad = lin + alpha * sum_s w_s (constC_s - H_s), H_s = product_s(T).
  void gradient(const std::vector<Matrix<S>>& H, Matrix<S>& grad) const;
  /// The same in place: G holds H_0 on entry and the gradient on return; H1 is H_1 for an
  /// asymmetric objective (else null). Saves an n x m buffer (and its page faults).
  void gradient_in_place(Matrix<S>& G, const Matrix<S>* H1) const;
  /// GW(T) = sum L(C1_ik, C2_jl) T_ij T_kl given H_0 = product_0(T), exact for any T: the
  /// constant part uses T's own marginals r, c (r . f1(C1) r + c . f2(C2) c), so a plan whose
  /// marginals are off (an unconverged inner Sinkhorn) still gets its true value, never the
  /// negative numbers of POT issue #406.
  double gw_term(const Matrix<S>& T, const Matrix<S>& H0) const;
  /// <M, T> (0 without a linear term).
  double linear_term(const Matrix<S>& T) const;
  double value(const Matrix<S>& T, const Matrix<S>& H0) const {
    return (1.0 - alpha) * linear_term(T) + alpha * gw_term(T, H0);
  }
};

/// Inputs of any GW solver, validated. Dense or sparse structure.
template <class S>
struct GWInputs {
  const MatrixCRef<S>* C1 = nullptr;
  const MatrixCRef<S>* C2 = nullptr;
  const SparseMatrix<S>* S1 = nullptr;
  const SparseMatrix<S>* S2 = nullptr;
  Vector<S> p, q;  // resolved (uniform when given empty)
  double mass = 1.0;
};

/// Validates C1, C2 (dense), p, q, resolving empty weights to uniform; returns the inputs.
template <class S>
GWInputs<S> check_dense_inputs(const char* fn, const MatrixCRef<S>& C1, const MatrixCRef<S>& C2,
                               const VectorCRef<S>& p, const VectorCRef<S>& q, GWLoss loss,
                               double mass_tol);
template <class S>
GWInputs<S> check_sparse_inputs(const char* fn, const SparseMatrix<S>& C1, const SparseMatrix<S>& C2,
                                const VectorCRef<S>& p, const VectorCRef<S>& q, double mass_tol);
/// Validates an n x m linear cost and alpha in [0, 1].
template <class S>
void check_fused(const char* fn, const MatrixCRef<S>& M, Index n, Index m, double alpha);
/// Validates a start plan (empty allowed); with require_marginals, it must lie in Pi(p, q).
template <class S>
void check_start_plan(const char* fn, const MatrixCRef<S>& G0, const GWInputs<S>& in,
                      bool require_marginals, double tol);

/// Builds the objective: symmetric or not per `symmetry`, loss, optional linear cost.
template <class S>
GWObjective<S> make_objective(const GWInputs<S>& in, GWLoss loss, Symmetry symmetry,
                              const MatrixCRef<S>* M, double alpha);

}  // namespace gwot::detail
