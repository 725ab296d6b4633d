// The GW objective of gromov_objective.hpp, shared by the CG and entropic solvers: the
// tensor-product decomposition L (x) T = c1 1^T + 1 c2^T - h1(C1) T h2(C2)^T (dense, low-rank
// factored or sparse), its products, gradient and value, and how it is built from the inputs.
#include <cmath>
#include <string>
#include <type_traits>

#include "gromov_objective.hpp"
#include "low_rank_factor.hpp"
#include "sinkhorn_kernels.hpp"
#include "symmetry_check.hpp"
#include "validate.hpp"

namespace gwot::detail {

namespace {
/// Threads only from 2^14 plan entries on: a smaller sparse product costs less than waking them.
int product_threads(Index nn, Index mm) { return nn * mm >= (1 << 14) ? omp_get_max_threads() : 1; }

/// out = S1 * tmp row by row, out(i, :) = sum_k S1(i, k) tmp(k, :): the last step of every
/// sparse product, S1 row-major so that each thread writes its own rows.
template <class S>
void sparse_left_product(const SparseMatrix<S>& S1, const Matrix<S>& tmp, Matrix<S>& out, int threads) {
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Index i = 0; i < out.rows(); ++i) {
    auto oi = out.row(i);
    oi.setZero();
    for (typename SparseMatrix<S>::InnerIterator it(S1, i); it; ++it) oi.noalias() += it.value() * tmp.row(it.col());
  }
}
}  // namespace

// ---------------------------------------------------------------------------------------------
template <class S>
void GWPart<S>::product(const Matrix<S>& T, Matrix<S>& out, Matrix<S>& tmp) const {
  const Index nn = n(), mm = m();
  out.resize(nn, mm);
  if (!sparse) {
    if (low_rank1 && low_rank2) {
      const Matrix<S> X = V1.transpose() * T;                  // r1 x m
      const Matrix<S> Y = (X * U2) * V2.transpose();           // r1 x m
      out.noalias() = U1 * Y;
    } else if (low_rank1) {
      const Matrix<S> X = (V1.transpose() * T) * H2T;          // r1 x m
      out.noalias() = U1 * X;
    } else if (low_rank2) {
      const Matrix<S> W = H1 * (T * U2);                       // n x r2
      out.noalias() = W * V2.transpose();
    } else {
      tmp.noalias() = T * H2T;
      out.noalias() = H1 * tmp;
    }
    return;
  }
  tmp.resize(nn, mm);
  // tmp = T * S2T, row by row: tmp(i, :) = sum_l T(i, l) S2T(l, :).
  const int threads = product_threads(nn, mm);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Index i = 0; i < nn; ++i) {
    auto ti = tmp.row(i);
    ti.setZero();
    for (Index l = 0; l < mm; ++l) {
      const S t = T(i, l);
      if (t == S(0)) continue;
      for (typename SparseMatrix<S>::InnerIterator it(S2T, l); it; ++it) ti[it.col()] += t * it.value();
    }
  }
  sparse_left_product(S1, tmp, out, threads);
}

template <class S>
void GWPart<S>::product_flow(const std::vector<FlowEntry<S>>& flow, Matrix<S>& out, Matrix<S>& tmp) const {
  const Index nn = n(), mm = m();
  tmp.setZero(nn, mm);
  out.resize(nn, mm);
  if (!sparse) {
    if (low_rank2) {
      // G H2T = (G U2) V2^T with G sparse
      Matrix<S> GU = Matrix<S>::Zero(nn, U2.cols());
      for (const auto& e : flow) GU.row(e.i).noalias() += e.mass * U2.row(e.j);
      tmp.noalias() = GU * V2.transpose();
    } else {
      for (const auto& e : flow) tmp.row(e.i).noalias() += e.mass * H2T.row(e.j);
    }
    if (low_rank1) {
      const Matrix<S> X = V1.transpose() * tmp;
      out.noalias() = U1 * X;
    } else {
      out.noalias() = H1 * tmp;
    }
    return;
  }
  for (const auto& e : flow)
    for (typename SparseMatrix<S>::InnerIterator it(S2T, e.j); it; ++it) tmp(e.i, it.col()) += e.mass * it.value();
  sparse_left_product(S1, tmp, out, product_threads(nn, mm));
}

template <class S>
void GWObjective<S>::gradient(const std::vector<Matrix<S>>& H, Matrix<S>& grad) const {
  Vector<S> c1 = Vector<S>::Zero(n), c2 = Vector<S>::Zero(m);
  grad.resize(n, m);
  for (std::size_t s = 0; s < parts.size(); ++s) {
    const S w = S(alpha * parts[s].weight);
    c1 += w * parts[s].c1;
    c2 += w * parts[s].c2;
    if (s == 0) grad.noalias() = -w * H[s];
    else grad.noalias() -= w * H[s];
  }
  grad.colwise() += c1;
  grad.rowwise() += c2.transpose();
  if (lin.size()) grad += lin;
}

template <class S>
void GWObjective<S>::gradient_in_place(Matrix<S>& G, const Matrix<S>* H1) const {
  Vector<S> c1 = Vector<S>::Zero(n), c2 = Vector<S>::Zero(m);
  for (std::size_t s = 0; s < parts.size(); ++s) {
    const S w = S(alpha * parts[s].weight);
    c1 += w * parts[s].c1;
    c2 += w * parts[s].c2;
  }
  const S w0 = S(alpha * parts[0].weight);
  const S w1 = parts.size() > 1 ? S(alpha * parts[1].weight) : S(0);
  const bool has_lin = lin.size() != 0;
  for (Index i = 0; i < n; ++i) {
    auto g = G.row(i).array();
    g = (c1[i] + c2.transpose().array()) - w0 * g;
    if (H1) g -= w1 * H1->row(i).array();
    if (has_lin) g += lin.row(i).array();
  }
}

// (A o A) x, or (A o A)^T x when transposed, without forming A o A.
template <class S>
static Vector<S> square_times(const MatrixCRef<S>& A, const Vector<S>& x, bool transposed) {
  Vector<S> out;
  if (!transposed) {
    out.resize(A.rows());
    for (Index i = 0; i < A.rows(); ++i) out[i] = (A.row(i).array().square() * x.transpose().array()).sum();
  } else {
    out = Vector<S>::Zero(A.cols());
    for (Index i = 0; i < A.rows(); ++i)
      if (x[i] != S(0)) out.array() += x[i] * A.row(i).transpose().array().square();
  }
  return out;
}

template <class S>
Vector<S> GWPart<S>::f1_times(const Vector<S>& r) const {
  if (sparse) return SF1 * r;
  if (sq1) return square_times(*sq1, r, sq_transposed);
  return F1 * r;
}

template <class S>
Vector<S> GWPart<S>::f2_times(const Vector<S>& c) const {
  if (sparse) return SF2 * c;
  if (sq2) return square_times(*sq2, c, sq_transposed);
  return F2 * c;
}

template <class S>
double GWObjective<S>::gw_term(const Matrix<S>& T, const Matrix<S>& H0) const {
  const auto& P = parts[0];
  const Vector<S> r = T.rowwise().sum();
  const Vector<S> c = T.colwise().sum().transpose();
  const Vector<S> f1r = P.f1_times(r), f2c = P.f2_times(c);
  const double cc = r.template cast<double>().dot(f1r.template cast<double>()) +
                    c.template cast<double>().dot(f2c.template cast<double>());
  return cc - (H0.template cast<double>().array() * T.template cast<double>().array()).sum();
}

template <class S>
double GWObjective<S>::linear_term(const Matrix<S>& T) const {
  if (!M.size()) return 0.0;
  return (M.template cast<double>().array() * T.template cast<double>().array()).sum();
}

template <class S>
static LowRankFactor factor_structure(const MatrixCRef<S>& C) {
  const double tol = sizeof(S) >= 8 ? 1e-12 : 1e-6;
  if constexpr (std::is_same_v<S, double>) {
    return low_rank_factor(C, tol);  // C is a Ref<const Matrix<double>> already: no copy
  } else {
    return low_rank_factor(Matrix<double>(C.template cast<double>()), tol);
  }
}

// One part of the decomposition. f1 / f2: the factors of C1 and C2 (shared by both parts of
// an asymmetric problem): C = U V^T gives C^T = V U^T.
template <class S>
static GWPart<S> dense_part(const MatrixCRef<S>& C1, const MatrixCRef<S>& C2, const Vector<S>& p,
                            const Vector<S>& q, GWLoss loss, bool transposed, const LowRankFactor& f1,
                            const LowRankFactor& f2) {
  GWPart<S> P;
  const S tiny = S(1e-15);
  auto plain = [&](const MatrixCRef<S>& C) { return transposed ? Matrix<S>(C.transpose()) : Matrix<S>(C); };
  // h1(C1) = C1 for both losses.
  P.low_rank1 = f1.ok;
  if (f1.ok) {
    P.U1 = (transposed ? f1.V : f1.U).template cast<S>();
    P.V1 = (transposed ? f1.U : f1.V).template cast<S>();
  } else {
    P.H1 = plain(C1);
  }
  if (loss == GWLoss::Square) {
    P.sq1 = &C1;
    P.sq2 = &C2;
    P.sq_transposed = transposed;
    // h2(C2)^T = 2 C2^T.
    P.low_rank2 = f2.ok;
    if (f2.ok) {
      P.U2 = (S(2) * (transposed ? f2.U : f2.V).template cast<S>()).eval();
      P.V2 = (transposed ? f2.V : f2.U).template cast<S>();
    } else {
      P.H2T = S(2) * plain(C2).transpose();
    }
  } else {
    const Matrix<S> A = plain(C1), B = plain(C2);
    P.F1 = (A.array() * (A.array() + tiny).log() - A.array()).matrix();
    P.F2 = B;
    P.H2T = (B.array() + tiny).log().matrix().transpose();
    const LowRankFactor f = factor_structure<S>(P.H2T);
    P.low_rank2 = f.ok;
    if (f.ok) {
      P.U2 = f.U.template cast<S>();
      P.V2 = f.V.template cast<S>();
    }
  }
  P.c1 = P.f1_times(p);
  P.c2 = P.f2_times(q);
  return P;
}

template <class S>
static GWPart<S> sparse_part(const SparseMatrix<S>& C1, const SparseMatrix<S>& C2, const Vector<S>& p,
                             const Vector<S>& q, bool transposed) {
  GWPart<S> P;
  P.sparse = true;
  P.S1 = transposed ? SparseMatrix<S>(C1.transpose()) : C1;
  const SparseMatrix<S> B = transposed ? SparseMatrix<S>(C2.transpose()) : C2;
  P.SF1 = P.S1.cwiseAbs2();
  P.SF2 = B.cwiseAbs2();
  P.c1 = P.SF1 * p;
  P.c2 = P.SF2 * q;
  P.S2T = S(2) * SparseMatrix<S>(B.transpose());
  P.S1.makeCompressed();
  P.S2T.makeCompressed();
  return P;
}

template <class S>
GWObjective<S> make_objective(const GWInputs<S>& in, GWLoss loss, Symmetry symmetry,
                              const MatrixCRef<S>* M, double alpha) {
  GWObjective<S> obj;
  obj.n = in.p.size();
  obj.m = in.q.size();
  obj.alpha = M ? alpha : 1.0;
  bool symmetric = symmetry == Symmetry::Symmetric;
  if (symmetry == Symmetry::Auto)
    symmetric = in.C1 ? dense_symmetric(*in.C1) && dense_symmetric(*in.C2)
                      : sparse_symmetric(*in.S1) && sparse_symmetric(*in.S2);
  const int nparts = symmetric ? 1 : 2;
  LowRankFactor f1, f2;
  if (in.C1) {
    f1 = factor_structure<S>(*in.C1);
    if (loss == GWLoss::Square) f2 = factor_structure<S>(*in.C2);
  }
  for (int s = 0; s < nparts; ++s) {
    obj.parts.push_back(in.C1 ? dense_part(*in.C1, *in.C2, in.p, in.q, loss, s == 1, f1, f2)
                              : sparse_part(*in.S1, *in.S2, in.p, in.q, s == 1));
    obj.parts.back().weight = symmetric ? 2.0 : 1.0;
  }
  if (M) {
    obj.M = *M;
    obj.lin = S(1.0 - alpha) * obj.M;
  }
  return obj;
}

#define GWOT_INSTANTIATE(S)                                                                        \
  template struct GWPart<S>;                                                                       \
  template struct GWObjective<S>;                                                                  \
  template GWObjective<S> make_objective<S>(const GWInputs<S>&, GWLoss, Symmetry, const MatrixCRef<S>*, double);
GWOT_INSTANTIATE(double)
GWOT_INSTANTIATE(float)
#undef GWOT_INSTANTIATE

}  // namespace gwot::detail
