// Semi-relaxed GW by conditional gradient, graph partitioning with it, and the partition
// scores (gwot/semirelaxed_gromov.hpp).
#include "gwot/semirelaxed_gromov.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "graph_neighbours.hpp"
#include "symmetry_check.hpp"
#include "validate.hpp"

namespace gwot {

bool SemiRelaxedGromovOptions::is_valid(std::string* why) const {
  auto fail = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (max_iter < 1) return fail("max_iter must be >= 1");
  if (!(tol_rel >= 0) || !std::isfinite(tol_rel)) return fail("tol_rel must be finite and >= 0");
  if (!(tol_abs >= 0) || !std::isfinite(tol_abs)) return fail("tol_abs must be finite and >= 0");
  return true;
}
void SemiRelaxedGromovOptions::validate() const { detail::validate_options("SemiRelaxedGromovOptions", *this); }

bool GraphPartitionOptions::is_valid(std::string* why) const {
  if (!srgw.is_valid(why)) return false;
  if (restarts < 1) {
    if (why) *why = "restarts must be >= 1";
    return false;
  }
  return true;
}
void GraphPartitionOptions::validate() const { detail::validate_options("GraphPartitionOptions", *this); }

namespace {

constexpr const char* kFn = "semirelaxed_gromov_wasserstein";

double dot(const Matrix<double>& a, const Matrix<double>& b) { return (a.array() * b.array()).sum(); }

// p^T (C1 (.) C1) p.
double first_term(MatrixCRef<double> C1, const Vector<double>& p) {
  return p.dot(C1.array().square().matrix() * p);
}
double first_term(const SparseMatrix<double>& C1, const Vector<double>& p) {
  double s = 0;
  for (Index i = 0; i < C1.outerSize(); ++i)
    for (SparseMatrix<double>::InnerIterator it(C1, i); it; ++it) s += it.value() * it.value() * p(i) * p(it.col());
  return s;
}

// M C for the m x m structure C2 (or its transpose). A small m (partitioning: m = K parts)
// takes the coefficient-based product: Eigen's blocked GEMM would start OpenMP threads for an
// n x K by K x K product, whose synchronisation cost more than the work (measured: 77 % of a
// partitioning run spin-waiting).
template <class Right>
Matrix<double> times_small(const Matrix<double>& M, const Right& C) {
  if (C.rows() <= 32) return M.lazyProduct(C);
  return M * C;
}

// C1 X and C1^T X for a vertex X (X_k,a_k = p_k, one non-zero per row), from the entries of C1
// directly: O(nnz(C1)) without a general product (Eigen's sparse product would also start
// OpenMP threads for this little work).
void times_vertex(MatrixCRef<double> C1, const std::vector<Index>& a, const Vector<double>& p, Matrix<double>& out,
                  Matrix<double>* out_t) {
  out.setZero();
  if (out_t) out_t->setZero();
  for (Index i = 0; i < C1.rows(); ++i)
    for (Index k = 0; k < C1.cols(); ++k) {
      const double v = C1(i, k);
      out(i, a[std::size_t(k)]) += v * p(k);
      if (out_t) (*out_t)(k, a[std::size_t(i)]) += v * p(i);
    }
}
void times_vertex(const SparseMatrix<double>& C1, const std::vector<Index>& a, const Vector<double>& p,
                  Matrix<double>& out, Matrix<double>* out_t) {
  out.setZero();
  if (out_t) out_t->setZero();
  for (Index i = 0; i < C1.outerSize(); ++i)
    for (SparseMatrix<double>::InnerIterator it(C1, i); it; ++it) {
      const Index k = it.col();
      out(i, a[std::size_t(k)]) += it.value() * p(k);
      if (out_t) (*out_t)(k, a[std::size_t(i)]) += it.value() * p(i);
    }
}

bool symmetric_of(MatrixCRef<double> C1) { return detail::dense_symmetric<double>(C1); }
bool symmetric_of(const SparseMatrix<double>& C1) { return detail::sparse_symmetric(C1); }

Index rows_of(MatrixCRef<double> C1) { return C1.rows(); }
Index rows_of(const SparseMatrix<double>& C1) { return C1.rows(); }
Index cols_of(MatrixCRef<double> C1) { return C1.cols(); }
Index cols_of(const SparseMatrix<double>& C1) { return C1.cols(); }

void check_finite(MatrixCRef<double> C1) { detail::require_finite(kFn, "C1", C1); }
void check_finite(const SparseMatrix<double>& C1) {
  for (Index k = 0; k < C1.nonZeros(); ++k)
    if (!std::isfinite(C1.valuePtr()[k])) detail::throw_invalid_arg(kFn, "C1", "has a non-finite entry");
}

template <class C1Type>
SemiRelaxedGromovResult solve(const C1Type& C1, MatrixCRef<double> C2, VectorCRef<double> p_in,
                              const SemiRelaxedGromovOptions& o, MatrixCRef<double> G0) {
  o.validate();
  const Index n = rows_of(C1), m = C2.rows();
  if (cols_of(C1) != n) detail::throw_invalid_arg(kFn, "C1", "is not square");
  if (C2.cols() != m || m == 0) detail::throw_invalid_arg(kFn, "C2", "is not square and non-empty");
  if (n == 0) detail::throw_invalid_arg(kFn, "C1", "is empty");
  check_finite(C1);
  detail::require_finite(kFn, "C2", C2);
  const Vector<double> p = detail::histogram_or_uniform<double>(kFn, "p", p_in, n, "the size of C1");
  const bool symmetric = o.symmetry == Symmetry::Symmetric ||
                         (o.symmetry == Symmetry::Auto && symmetric_of(C1) && detail::dense_symmetric<double>(C2));

  Matrix<double> T;
  if (G0.size() == 0) {
    T = p * Vector<double>::Constant(m, 1.0 / double(m)).transpose();
  } else {
    if (G0.rows() != n || G0.cols() != m)
      detail::throw_invalid_arg(kFn, "G0", "is " + std::to_string(G0.rows()) + " x " + std::to_string(G0.cols()) +
                                               ", expected " + std::to_string(n) + " x " + std::to_string(m));
    detail::require_nonnegative_finite(kFn, "G0", G0);
    // Relative to the total mass: an absolute 1e-6 (as before) let rows of 0 pass for weights
    // of 1e-300, and the plan kept them (found by fuzz_semirelaxed, docs/reliability.md).
    const double mass = p.sum();
    for (Index i = 0; i < n; ++i)
      if (!(std::abs(G0.row(i).sum() - p(i)) <= 1e-6 * mass)) {
        char sums[80];
        std::snprintf(sums, sizeof sums, "%.17g, not p_i = %.17g", G0.row(i).sum(), p(i));
        detail::throw_invalid_arg(kFn, "G0", "row " + std::to_string(i) + " sums to " + sums +
                                                 " (tolerance 1e-6 of the total mass)");
      }
    // Rows within the tolerance, rescaled to p exactly: the plan stays feasible (it is a
    // convex combination of T and vertices whose rows are p), so its rows are p to rounding.
    T = G0;
    for (Index i = 0; i < n; ++i) {
      const double s = T.row(i).sum();
      if (s > 0) T.row(i) *= p(i) / s;
      else T.row(i).setConstant(p(i) / double(m));
    }
  }

  const Matrix<double> C2sq = C2.array().square().matrix();
  const Matrix<double> C2sym = C2sq + C2sq.transpose();
  const double constant = first_term(C1, p);
  Vector<double> q = T.colwise().sum().transpose();
  // B = C1 T C2^T and, for asymmetric problems, Bt = C1^T T C2; both kept up to date along the
  // line search instead of recomputed.
  Matrix<double> B = times_small(Matrix<double>(C1 * T), C2.transpose()), Bt;
  if (!symmetric) Bt = times_small(Matrix<double>(C1.transpose() * T), C2);
  const auto objective = [&] { return constant + q.dot(C2sq * q) - 2.0 * dot(B, T); };

  SemiRelaxedGromovResult r;
  double value = objective();
  // Weights or structures whose squares overflow make p^T C1^2 p or q^T C2^2 q infinite, and
  // the objective inf - inf: a NaN gap ended the loop as "stationary" (found by
  // fuzz_semirelaxed, docs/reliability.md). A non-finite objective is a numerical failure.
  std::string failure;
  const auto failed = [&](double v) {
    if (std::isfinite(v)) return false;
    r.status = Status::NumericalFailure;
    failure = "the objective is not finite (" + std::to_string(v) +
                "): the squares of the structures, weighted by p and q, overflow; rescale C1, C2 or p";
    return true;
  };
  Matrix<double> G(n, m), X(n, m), BD, BDt, C1X(n, m), C1tX(n, m);
  std::vector<Index> vertex(static_cast<std::size_t>(n));
  failed(value);
  for (r.iterations = 0; r.iterations < o.max_iter && failure.empty();) {
    G = -2.0 * (symmetric ? Matrix<double>(2.0 * B) : Matrix<double>(B + Bt));
    G.rowwise() += (C2sym * q).transpose();
    X.setZero();
    double at_vertex = 0;
    for (Index i = 0; i < n; ++i) {
      Index j;
      G.row(i).minCoeff(&j);
      vertex[std::size_t(i)] = j;
      X(i, j) = p(i);
      at_vertex += p(i) * G(i, j);
    }
    r.frank_wolfe_gap = dot(G, T) - at_vertex;
    ++r.iterations;
    if (failed(r.frank_wolfe_gap)) break;
    if (!(r.frank_wolfe_gap > 0)) {  // no descent direction: stationary
      // X minimises <G, .> over the feasible set, T is in it, so the gap is >= 0 in exact
      // arithmetic; a value a few ulps below 0 is rounding (-5.6e-17 seen under clang with
      // AVX-512) and is reported as the 0 it is. NaN stays NaN.
      if (r.frank_wolfe_gap < 0) r.frank_wolfe_gap = 0.0;
      r.status = Status::Converged;
      break;
    }
    times_vertex(C1, vertex, p, C1X, symmetric ? nullptr : &C1tX);
    BD = times_small(C1X, C2.transpose()) - B;
    if (!symmetric) BDt = times_small(C1tX, C2) - Bt;
    const Matrix<double> D = X - T;
    const Vector<double> qD = D.colwise().sum().transpose();
    const double f2 = qD.dot(C2sq * qD) - 2.0 * dot(BD, D);
    const double gamma = f2 > 0 ? std::min(1.0, r.frank_wolfe_gap / (2.0 * f2)) : 1.0;
    T += gamma * D;
    q += gamma * qD;
    B += gamma * BD;
    if (!symmetric) Bt += gamma * BDt;
    const double next = objective();
    if (o.record_history) r.history.push_back(next);
    const double change = std::abs(next - value);
    value = next;
    if (failed(value)) break;
    if (change <= o.tol_abs || change <= o.tol_rel * std::abs(value)) {
      r.status = Status::Converged;
      break;
    }
  }
  // The value from the final plan afresh: q and B were updated along the line searches, whose
  // rounding follows every entry the path touched (a C2 entry of 5e11 on a column that ended
  // empty left 6e-7 relative error in fuzz_semirelaxed); one product costs an iteration.
  if (r.iterations > 0 && failure.empty()) {
    q = T.colwise().sum().transpose();
    B = times_small(Matrix<double>(C1 * T), C2.transpose());
    value = objective();
    failed(value);
  }
  r.plan = std::move(T);
  r.q = std::move(q);
  r.value = value;
  r.message = std::string(kFn) + ": " + std::string(to_string(r.status)) + " after " + std::to_string(r.iterations) +
              " iterations, srGW " + std::to_string(r.value) + ", Frank-Wolfe gap " + std::to_string(r.frank_wolfe_gap);
  if (!failure.empty()) r.message += "; " + failure;
  return r;
}

}  // namespace

SemiRelaxedGromovResult semirelaxed_gromov_wasserstein(MatrixCRef<double> C1, MatrixCRef<double> C2,
                                                       VectorCRef<double> p, const SemiRelaxedGromovOptions& options,
                                                       MatrixCRef<double> G0) {
  return solve(C1, C2, p, options, G0);
}

SemiRelaxedGromovResult semirelaxed_gromov_wasserstein(const SparseMatrix<double>& C1, MatrixCRef<double> C2,
                                                       VectorCRef<double> p, const SemiRelaxedGromovOptions& options,
                                                       MatrixCRef<double> G0) {
  return solve(C1, C2, p, options, G0);
}

GraphPartition partition_graph(const SparseMatrix<double>& A_in, Index K, const GraphPartitionOptions& options) {
  constexpr const char* fn = "partition_graph";
  options.validate();
  if (A_in.rows() != A_in.cols()) detail::throw_invalid_arg(fn, "A", "is not square");
  if (A_in.rows() == 0) detail::throw_invalid_arg(fn, "A", "is empty");
  if (K < 1) detail::throw_invalid_arg(fn, "K", "must be >= 1");
  // srGW squares the weights (p^T A^2 p): beyond 1e150 that overflows and every start fails.
  for (Index j = 0; j < A_in.outerSize(); ++j)
    for (SparseMatrix<double>::InnerIterator it(A_in, j); it; ++it)
      if (!(std::abs(it.value()) <= 1e150))
        detail::throw_invalid_arg(fn, "A", "has an entry of " + std::to_string(it.value()) +
                                               " (at most 1e150 in magnitude: srGW squares the weights)");
  SparseMatrix<double> A = A_in;
  if (options.symmetrize) {
    const SparseMatrix<double> At = A_in.transpose();
    A = (A_in + At) * 0.5;
  }
  const Index n = A.rows();
  const Vector<double> p = Vector<double>::Constant(n, 1.0 / double(n));
  const Matrix<double> I = Matrix<double>::Identity(K, K);
  GraphPartition out;
  for (int s = 0; s < options.restarts; ++s) {
    std::mt19937_64 rng(options.seed + std::uint64_t(s));
    std::uniform_real_distribution<double> u(0.5, 1.5);
    Matrix<double> G0(n, K);
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j < K; ++j) G0(i, j) = u(rng);
      G0.row(i) *= p(i) / G0.row(i).sum();
    }
    SemiRelaxedGromovResult r = semirelaxed_gromov_wasserstein(A, I, p, options.srgw, G0);
    out.iterations += r.iterations;
    if (s == 0 || r.value < out.best.value) out.best = std::move(r);
  }
  out.value = out.best.value;
  std::vector<Index> label_of(std::size_t(K), -1);
  out.labels.resize(std::size_t(n));
  for (Index i = 0; i < n; ++i) {
    Index j;
    out.best.plan.row(i).maxCoeff(&j);
    Index& l = label_of[std::size_t(j)];
    if (l < 0) l = out.parts++;
    out.labels[std::size_t(i)] = l;
  }
  return out;
}

double normalized_mutual_information(const std::vector<Index>& a, const std::vector<Index>& b) {
  constexpr const char* fn = "normalized_mutual_information";
  if (a.empty()) detail::throw_invalid_arg(fn, "a", "is empty");
  detail::require_size(fn, "b", Index(b.size()), Index(a.size()), "the size of a");
  std::map<Index, double> na, nb;
  std::map<std::pair<Index, Index>, double> nab;
  for (std::size_t i = 0; i < a.size(); ++i) {
    na[a[i]] += 1;
    nb[b[i]] += 1;
    nab[{a[i], b[i]}] += 1;
  }
  const double N = double(a.size());
  const auto entropy = [N](const std::map<Index, double>& counts) {
    double h = 0;
    for (const auto& [label, c] : counts) h -= c / N * std::log(c / N);
    return h;
  };
  const double ha = entropy(na), hb = entropy(nb);
  if (ha + hb == 0) return 1.0;  // one part each: identical partitions
  double mi = 0;
  for (const auto& [ab, c] : nab) mi += c / N * std::log(N * c / (na[ab.first] * nb[ab.second]));
  return std::max(0.0, 2.0 * mi / (ha + hb));
}

double modularity(const SparseMatrix<double>& A, const std::vector<Index>& labels) {
  constexpr const char* fn = "modularity";
  if (A.rows() != A.cols()) detail::throw_invalid_arg(fn, "A", "is not square");
  detail::require_size(fn, "labels", Index(labels.size()), A.rows(), "the number of nodes of A");
  std::map<Index, double> inside, total;
  double two_m = 0;
  for (Index i = 0; i < A.outerSize(); ++i)
    for (SparseMatrix<double>::InnerIterator it(A, i); it; ++it) {
      if (it.row() == it.col()) continue;
      // 0.5 (A + A^T): each stored entry contributes half to (i, j) and half to (j, i).
      const double w = 0.5 * it.value();
      const Index ci = labels[std::size_t(it.row())], cj = labels[std::size_t(it.col())];
      two_m += 2 * w;
      total[ci] += w;
      total[cj] += w;
      if (ci == cj) inside[ci] += 2 * w;
    }
  if (!(two_m > 0)) detail::throw_invalid_arg(fn, "A", "has no edges");
  double q = 0;
  for (const auto& [c, t] : total) q += inside[c] / two_m - (t / two_m) * (t / two_m);
  return q;
}

}  // namespace gwot
