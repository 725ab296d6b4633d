// GW objective pieces shared by the CG and entropic solvers, input checks, options, helpers
// and gradients (see gwot/gromov.hpp and gromov_objective.hpp).
#include <cmath>
#include <random>

#include <Eigen/QR>
#include <string>

#include "gromov_objective.hpp"
#include "sinkhorn_kernels.hpp"
#include "validate.hpp"

namespace gwot {

std::string_view to_string(GWLoss loss) noexcept { return loss == GWLoss::Square ? "square" : "kl"; }
std::string_view to_string(EntropicSolver s) noexcept { return s == EntropicSolver::PGD ? "PGD" : "PPA"; }

double gw_distance(double value) { return 0.5 * std::sqrt(std::max(0.0, value)); }

bool GromovOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (max_iter < 1) return fail("max_iter must be >= 1");
  if (!(tol_rel >= 0) || !std::isfinite(tol_rel)) return fail("tol_rel must be finite and >= 0");
  if (!(tol_abs >= 0) || !std::isfinite(tol_abs)) return fail("tol_abs must be finite and >= 0");
  if (!(mass_tol >= 0) || !std::isfinite(mass_tol)) return fail("mass_tol must be finite and >= 0");
  std::string inner;
  if (!emd.is_valid(&inner)) {
    if (why) *why = "emd." + inner;
    return false;
  }
  return true;
}

void GromovOptions::validate() const { detail::validate_options("GromovOptions", *this); }

bool EntropicGromovOptions::is_valid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (max_iter < 1) return fail("max_iter must be >= 1");
  if (!(tol >= 0) || !std::isfinite(tol)) return fail("tol must be finite and >= 0");
  if (check_every < 1) return fail("check_every must be >= 1");
  if (!(relative_l1_tol >= 0) || !std::isfinite(relative_l1_tol))
    return fail("relative_l1_tol must be finite and >= 0 (0 = off)");
  if (!(mass_tol >= 0) || !std::isfinite(mass_tol)) return fail("mass_tol must be finite and >= 0");
  std::string inner;
  if (!sinkhorn.is_valid(&inner)) {
    if (why) *why = "sinkhorn." + inner;
    return false;
  }
  return true;
}

void EntropicGromovOptions::validate() const { detail::validate_options("EntropicGromovOptions", *this); }

namespace detail {

// ---------------------------------------------------------------------------------------------
template <class S>
void GWPart<S>::product(const Matrix<S>& T, Matrix<S>& out, Matrix<S>& tmp) const {
  const Index nn = n(), mm = m();
  tmp.resize(nn, mm);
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
  // tmp = T * S2T, row by row: tmp(i, :) = sum_l T(i, l) S2T(l, :).
  const int threads = nn * mm >= (1 << 14) ? omp_get_max_threads() : 1;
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
  // out = S1 * tmp: out(i, :) = sum_k S1(i, k) tmp(k, :).
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Index i = 0; i < nn; ++i) {
    auto oi = out.row(i);
    oi.setZero();
    for (typename SparseMatrix<S>::InnerIterator it(S1, i); it; ++it) oi.noalias() += it.value() * tmp.row(it.col());
  }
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
  const int threads = nn * mm >= (1 << 14) ? omp_get_max_threads() : 1;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (Index i = 0; i < nn; ++i) {
    auto oi = out.row(i);
    oi.setZero();
    for (typename SparseMatrix<S>::InnerIterator it(S1, i); it; ++it) oi.noalias() += it.value() * tmp.row(it.col());
  }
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
double GWObjective<S>::gw_term(const Matrix<S>& T, const Matrix<S>& H0) const {
  const auto& P = parts[0];
  const Vector<S> r = T.rowwise().sum();
  const Vector<S> c = T.colwise().sum().transpose();
  Vector<S> f1r, f2c;
  if (P.sparse) {
    f1r = P.SF1 * r;
    f2c = P.SF2 * c;
  } else {
    f1r = P.F1 * r;
    f2c = P.F2 * c;
  }
  const double cc = r.template cast<double>().dot(f1r.template cast<double>()) +
                    c.template cast<double>().dot(f2c.template cast<double>());
  return cc - (H0.template cast<double>().array() * T.template cast<double>().array()).sum();
}

template <class S>
double GWObjective<S>::linear_term(const Matrix<S>& T) const {
  if (!M.size()) return 0.0;
  return (M.template cast<double>().array() * T.template cast<double>().array()).sum();
}

// ---------------------------------------------------------------------------------------------
template <class S>
static Vector<S> resolve_weights(const char* fn, const char* name, const VectorCRef<S>& w, Index n,
                                 const char* what) {
  if (w.size() == 0) return Vector<S>::Constant(n, S(1) / S(n));
  require_size(fn, name, w.size(), n, what);
  return w;
}

// p, q (empty = uniform) checked as histograms of equal mass, stored in `in`.
template <class S>
static void resolve_histograms(const char* fn, const VectorCRef<S>& p, const VectorCRef<S>& q, Index n, Index m,
                               double mass_tol, GWInputs<S>& in) {
  in.p = resolve_weights<S>(fn, "p", p, n, "the size of C1");
  in.q = resolve_weights<S>(fn, "q", q, m, "the size of C2");
  in.mass = require_histogram(fn, "p", in.p);
  const double mq = require_histogram(fn, "q", in.q);
  require_equal_mass(fn, "p", in.mass, "q", mq, mass_tolerance<S>(mass_tol));
}

template <class S>
GWInputs<S> check_dense_inputs(const char* fn, const MatrixCRef<S>& C1, const MatrixCRef<S>& C2,
                               const VectorCRef<S>& p, const VectorCRef<S>& q, GWLoss loss,
                               double mass_tol) {
  if (C1.rows() == 0) throw_invalid_arg(fn, "C1", "is empty");
  if (C2.rows() == 0) throw_invalid_arg(fn, "C2", "is empty");
  if (C1.rows() != C1.cols())
    throw_invalid_arg(fn, "C1", "must be square, got " + std::to_string(C1.rows()) + " x " + std::to_string(C1.cols()));
  if (C2.rows() != C2.cols())
    throw_invalid_arg(fn, "C2", "must be square, got " + std::to_string(C2.rows()) + " x " + std::to_string(C2.cols()));
  require_finite(fn, "C1", C1);
  require_finite(fn, "C2", C2);
  if (loss == GWLoss::KL) {
    if (C1.minCoeff() < 0) throw_invalid_arg(fn, "C1", "has negative entries; the KL loss needs C1 >= 0");
    if (C2.minCoeff() < 0) throw_invalid_arg(fn, "C2", "has negative entries; the KL loss needs C2 >= 0");
  }
  GWInputs<S> in;
  in.C1 = &C1;
  in.C2 = &C2;
  resolve_histograms(fn, p, q, C1.rows(), C2.rows(), mass_tol, in);
  return in;
}

template <class S>
GWInputs<S> check_sparse_inputs(const char* fn, const SparseMatrix<S>& C1, const SparseMatrix<S>& C2,
                                const VectorCRef<S>& p, const VectorCRef<S>& q, double mass_tol) {
  if (C1.rows() == 0) throw_invalid_arg(fn, "C1", "is empty");
  if (C2.rows() == 0) throw_invalid_arg(fn, "C2", "is empty");
  if (C1.rows() != C1.cols()) throw_invalid_arg(fn, "C1", "must be square");
  if (C2.rows() != C2.cols()) throw_invalid_arg(fn, "C2", "must be square");
  for (Index k = 0; k < C1.nonZeros(); ++k)
    if (!std::isfinite(C1.valuePtr()[k])) throw_invalid_arg(fn, "C1", "has a NaN or infinite stored entry");
  for (Index k = 0; k < C2.nonZeros(); ++k)
    if (!std::isfinite(C2.valuePtr()[k])) throw_invalid_arg(fn, "C2", "has a NaN or infinite stored entry");
  GWInputs<S> in;
  in.S1 = &C1;
  in.S2 = &C2;
  resolve_histograms(fn, p, q, C1.rows(), C2.rows(), mass_tol, in);
  return in;
}

template <class S>
void check_fused(const char* fn, const MatrixCRef<S>& M, Index n, Index m, double alpha) {
  if (M.rows() != n || M.cols() != m)
    throw_invalid_arg(fn, "M", "has shape " + std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                                   " but must be " + std::to_string(n) + " x " + std::to_string(m) +
                                   " (rows of C1 x rows of C2)");
  require_finite(fn, "M", M);
  if (!(alpha >= 0 && alpha <= 1)) throw_invalid_arg(fn, "alpha", "must be in [0, 1], got " + std::to_string(alpha));
}

template <class S>
void check_start_plan(const char* fn, const MatrixCRef<S>& G0, const GWInputs<S>& in,
                      bool require_marginals, double tol) {
  if (G0.size() == 0) return;
  const Index n = in.p.size(), m = in.q.size();
  if (G0.rows() != n || G0.cols() != m)
    throw_invalid_arg(fn, "G0", "has shape " + std::to_string(G0.rows()) + " x " + std::to_string(G0.cols()) +
                                    " but must be " + std::to_string(n) + " x " + std::to_string(m));
  require_nonnegative_finite(fn, "G0", G0);
  if (!require_marginals) return;
  const double er = (G0.rowwise().sum() - in.p).template cast<double>().cwiseAbs().maxCoeff();
  const double ec = (G0.colwise().sum().transpose() - in.q).template cast<double>().cwiseAbs().maxCoeff();
  if (std::max(er, ec) > tol * in.mass)
    throw_invalid_arg(fn, "G0", "does not have marginals p and q (max deviation " + std::to_string(std::max(er, ec)) + ")");
}

template <class S>
static bool dense_symmetric(const MatrixCRef<S>& C) {
  return (C - C.transpose()).cwiseAbs().maxCoeff() <= S(1e-10);
}
template <class S>
static bool sparse_symmetric(const SparseMatrix<S>& C) {
  const SparseMatrix<S> d = C - SparseMatrix<S>(C.transpose());
  for (Index k = 0; k < d.nonZeros(); ++k)
    if (std::abs(d.valuePtr()[k]) > S(1e-10)) return false;
  return true;
}

// H = U V^T exactly (relative Frobenius residual below 1e-12 in double, 1e-6 in float) with
// at most n / 8 columns, found by a randomized range finder with a fixed seed; false when H
// is not of low rank (the dense products are used then).
template <class S>
static bool low_rank_factor(const Matrix<S>& H, Matrix<S>& U, Matrix<S>& V) {
  const Index n = H.rows();
  const Index k = std::min<Index>(24, n / 8);
  // The test holds a double copy of H and of the residual: skip it for very large matrices.
  if (k < 4 || n > 8192) return false;
  const Matrix<double> A = H.template cast<double>();
  std::mt19937 rng(12345);
  std::normal_distribution<double> N(0.0, 1.0);
  Matrix<double> Omega(A.cols(), k);
  for (Index i = 0; i < Omega.rows(); ++i)
    for (Index j = 0; j < k; ++j) Omega(i, j) = N(rng);
  const Matrix<double> Y = A * Omega;
  Eigen::HouseholderQR<Matrix<double>> qr(Y);
  const Matrix<double> Q = qr.householderQ() * Matrix<double>::Identity(n, k);
  const Matrix<double> B = Q.transpose() * A;  // k x n
  const double norm = A.norm();
  const double resid = (A - Q * B).norm();
  const double tol = sizeof(S) >= 8 ? 1e-12 : 1e-6;
  if (!(resid <= tol * norm)) return false;
  U = Q.template cast<S>();
  V = B.transpose().template cast<S>();
  return true;
}

template <class S>
static GWPart<S> dense_part(const MatrixCRef<S>& C1, const MatrixCRef<S>& C2, const Vector<S>& p,
                            const Vector<S>& q, GWLoss loss, bool transposed) {
  GWPart<S> P;
  const Matrix<S> A = transposed ? Matrix<S>(C1.transpose()) : Matrix<S>(C1);
  const Matrix<S> B = transposed ? Matrix<S>(C2.transpose()) : Matrix<S>(C2);
  const S tiny = S(1e-15);
  if (loss == GWLoss::Square) {
    P.F1 = A.array().square().matrix();
    P.F2 = B.array().square().matrix();
    P.H1 = A;
    P.H2T = S(2) * B.transpose();
  } else {
    P.F1 = (A.array() * (A.array() + tiny).log() - A.array()).matrix();
    P.F2 = B;
    P.H1 = A;
    P.H2T = (B.array() + tiny).log().matrix().transpose();
  }
  P.c1 = P.F1 * p;
  P.c2 = P.F2 * q;
  P.low_rank1 = low_rank_factor(P.H1, P.U1, P.V1);
  P.low_rank2 = low_rank_factor(P.H2T, P.U2, P.V2);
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
  for (int s = 0; s < nparts; ++s) {
    obj.parts.push_back(in.C1 ? dense_part(*in.C1, *in.C2, in.p, in.q, loss, s == 1)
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
  template GWInputs<S> check_dense_inputs<S>(const char*, const MatrixCRef<S>&, const MatrixCRef<S>&, \
                                             const VectorCRef<S>&, const VectorCRef<S>&, GWLoss, double); \
  template GWInputs<S> check_sparse_inputs<S>(const char*, const SparseMatrix<S>&, const SparseMatrix<S>&, \
                                              const VectorCRef<S>&, const VectorCRef<S>&, double);   \
  template void check_fused<S>(const char*, const MatrixCRef<S>&, Index, Index, double);          \
  template void check_start_plan<S>(const char*, const MatrixCRef<S>&, const GWInputs<S>&, bool, double); \
  template GWObjective<S> make_objective<S>(const GWInputs<S>&, GWLoss, Symmetry, const MatrixCRef<S>*, double);
GWOT_INSTANTIATE(double)
GWOT_INSTANTIATE(float)
#undef GWOT_INSTANTIATE

}  // namespace detail

// --- public helpers --------------------------------------------------------------------------
namespace {

template <class S>
Matrix<S> tensor_product_impl(MatrixCRef<S> C1, MatrixCRef<S> C2, VectorCRef<S> p, VectorCRef<S> q,
                              MatrixCRef<S> T, GWLoss loss) {
  const char* fn = "gw_tensor_product";
  const auto in = detail::check_dense_inputs(fn, C1, C2, p, q, loss, 1e-6);
  if (T.rows() != C1.rows() || T.cols() != C2.rows()) detail::throw_invalid_arg(fn, "T", "must be rows(C1) x rows(C2)");
  detail::require_finite(fn, "T", T);
  const auto obj = detail::make_objective<S>(in, loss, Symmetry::Symmetric, nullptr, 1.0);
  Matrix<S> H, tmp;
  obj.parts[0].product(Matrix<S>(T), H, tmp);
  Matrix<S> out = -H;
  out.colwise() += obj.parts[0].c1;
  out.rowwise() += obj.parts[0].c2.transpose();
  return out;
}

template <class S>
GromovGradients<S> gradients_impl(MatrixCRef<S> C1, MatrixCRef<S> C2, VectorCRef<S> p, VectorCRef<S> q,
                                  const GromovResult<S>& r, GWLoss loss) {
  const char* fn = "gromov_gradients";
  const auto in = detail::check_dense_inputs(fn, C1, C2, p, q, loss, 1e-6);
  const Matrix<S>& T = r.plan;
  if (T.rows() != C1.rows() || T.cols() != C2.rows())
    detail::throw_invalid_arg(fn, "result", "has a plan whose shape does not match C1 and C2");
  GromovGradients<S> g;
  const Matrix<S> pp = in.p * in.p.transpose(), qq = in.q * in.q.transpose();
  const S tiny = S(1e-15);
  if (loss == GWLoss::Square) {
    g.dC1 = S(2) * C1.cwiseProduct(pp) - S(2) * T * C2 * T.transpose();
    g.dC2 = S(2) * C2.cwiseProduct(qq) - S(2) * T.transpose() * C1 * T;
  } else {
    // Derivatives of the decomposed loss a log(a + e) - a + b - a log(b + e), e = 1e-15.
    const Matrix<S> logC2 = (C2.array() + tiny).log().matrix();
    const Matrix<S> dA = ((C1.array() + tiny).log() + C1.array() / (C1.array() + tiny) - S(1)).matrix();
    g.dC1 = dA.cwiseProduct(pp) - T * logC2 * T.transpose();
    const Matrix<S> TCT = T.transpose() * C1 * T;
    g.dC2 = qq - (TCT.array() / (C2.array() + tiny)).matrix();
  }
  if (r.u.size() == in.p.size()) g.dp = (r.u.array() - r.u.mean()).matrix();
  if (r.v.size() == in.q.size()) g.dq = (r.v.array() - r.v.mean()).matrix();
  return g;
}

}  // namespace

Matrix<double> gw_tensor_product(MatrixCRef<double> C1, MatrixCRef<double> C2, VectorCRef<double> p,
                                 VectorCRef<double> q, MatrixCRef<double> T, GWLoss loss) {
  return tensor_product_impl<double>(C1, C2, p, q, T, loss);
}
Matrix<float> gw_tensor_product(MatrixCRef<float> C1, MatrixCRef<float> C2, VectorCRef<float> p,
                                VectorCRef<float> q, MatrixCRef<float> T, GWLoss loss) {
  return tensor_product_impl<float>(C1, C2, p, q, T, loss);
}
double gw_loss(MatrixCRef<double> C1, MatrixCRef<double> C2, VectorCRef<double> p, VectorCRef<double> q,
               MatrixCRef<double> T, GWLoss loss) {
  return (tensor_product_impl<double>(C1, C2, p, q, T, loss).array() * T.array()).sum();
}
double gw_loss(MatrixCRef<float> C1, MatrixCRef<float> C2, VectorCRef<float> p, VectorCRef<float> q,
               MatrixCRef<float> T, GWLoss loss) {
  return (tensor_product_impl<float>(C1, C2, p, q, T, loss).template cast<double>().array() *
          T.template cast<double>().array()).sum();
}
GromovGradients<double> gromov_gradients(MatrixCRef<double> C1, MatrixCRef<double> C2, VectorCRef<double> p,
                                         VectorCRef<double> q, const GromovResult<double>& r, GWLoss loss) {
  return gradients_impl<double>(C1, C2, p, q, r, loss);
}
GromovGradients<float> gromov_gradients(MatrixCRef<float> C1, MatrixCRef<float> C2, VectorCRef<float> p,
                                        VectorCRef<float> q, const GromovResult<float>& r, GWLoss loss) {
  return gradients_impl<float>(C1, C2, p, q, r, loss);
}

}  // namespace gwot
