// Gromov-Wasserstein: POT's own test cases (PythonOT/POT test/gromov/test_gw.py and
// test_bregman.py; the GW-n, EGW-n, PPA-1, FGW-1 names are ours, docs/gromov-wasserstein.md,
// "Tests and benchmarks"), brute force, plain transcriptions of POT's and GWL's iterations,
// invariances, gradients.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "gwot/error.hpp"
#include "gwot/gromov.hpp"
#include "test_util.hpp"

using gwot::EntropicGromovOptions;
using gwot::EntropicSolver;
using gwot::GromovOptions;
using gwot::GWLoss;
using gwot::Index;
using gwot::Matrix;
using gwot::Status;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp

namespace {


Matrix<double> normalised_sq_dist(const Matrix<double>& x) {
  Matrix<double> C = sq_distances(x, x);
  return C / C.maxCoeff();
}

Matrix<double> reversed_rows(const Matrix<double>& x) { return x.colwise().reverse(); }

Matrix<double> anti_identity(Index n) { return Matrix<double>::Identity(n, n).colwise().reverse() / double(n); }

double loss_value(GWLoss loss, double a, double b) {
  if (loss == GWLoss::Square) return (a - b) * (a - b);
  const double e = 1e-15;
  return a * std::log(a + e) - a + b - a * std::log(b + e);
}

// sum_{i,j,k,l} L(C1_ik, C2_jl) T_ij T_kl by brute force, and the tensor L (x) T.
Matrix<double> brute_tensor(const Matrix<double>& C1, const Matrix<double>& C2, const Matrix<double>& T, GWLoss loss) {
  const Index n = C1.rows(), m = C2.rows();
  Matrix<double> L = Matrix<double>::Zero(n, m);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j)
      for (Index k = 0; k < n; ++k)
        for (Index l = 0; l < m; ++l) L(i, j) += loss_value(loss, C1(i, k), C2(j, l)) * T(k, l);
  return L;
}

double brute_gw(const Matrix<double>& C1, const Matrix<double>& C2, const Matrix<double>& T, GWLoss loss) {
  return (brute_tensor(C1, C2, T, loss).array() * T.array()).sum();
}

Matrix<double> permute(const Matrix<double>& C, const std::vector<int>& perm) {
  const Index n = C.rows();
  Matrix<double> P(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) P(i, j) = C(perm[std::size_t(i)], perm[std::size_t(j)]);
  return P;
}

double marginal_gap(const Matrix<double>& T, const Vector<double>& p, const Vector<double>& q) {
  return std::max((T.rowwise().sum() - p).cwiseAbs().maxCoeff(), (T.colwise().sum().transpose() - q).cwiseAbs().maxCoeff());
}

GromovOptions cg_options(GWLoss loss = GWLoss::Square) {
  GromovOptions o;
  o.loss = loss;
  return o;
}

EntropicGromovOptions entropic_options(EntropicSolver solver, int max_iter, GWLoss loss = GWLoss::Square) {
  EntropicGromovOptions o;
  o.solver = solver;
  o.max_iter = max_iter;
  o.loss = loss;
  return o;
}

gwot::SparseMatrix<double> to_sparse(const Matrix<double>& A) { return A.sparseView(); }

// Projected gradient descent as POT's entropic_gromov_wasserstein writes it, on the brute-force
// tensor: T <- sinkhorn(p, q, grad, eps) from T = p q^T, where grad is the gradient of the
// (fused) objective (1 - alpha) <M, T> + alpha sum L(C1_ik, C2_jl) T_ij T_kl, i.e.
// (1 - alpha) M + alpha (L (x) T + L^T (x) T); for symmetric C the two tensors are equal.
Matrix<double> pgd_reference(const Matrix<double>& C1, const Matrix<double>& C2, const Vector<double>& p,
                             const Vector<double>& q, double eps, int iterations, GWLoss loss,
                             const gwot::SinkhornOptions& so, const Matrix<double>* M = nullptr, double alpha = 1.0) {
  const Matrix<double> C1t = C1.transpose(), C2t = C2.transpose();
  Matrix<double> T = p * q.transpose();
  for (int it = 0; it < iterations; ++it) {
    Matrix<double> grad = alpha * (brute_tensor(C1, C2, T, loss) + brute_tensor(C1t, C2t, T, loss));
    if (M) grad += (1.0 - alpha) * *M;
    T = gwot::sinkhorn(p, q, grad, eps, so).plan;
  }
  return T;
}

// Options under which gwot's PGD is the reference loop above: a fixed number of iterations and
// every projection started cold.
EntropicGromovOptions reference_pgd_options(int max_iter, GWLoss loss = GWLoss::Square) {
  EntropicGromovOptions o = entropic_options(EntropicSolver::PGD, max_iter, loss);
  o.tol = 0;
  o.warm_start_duals = false;
  return o;
}

}  // namespace

TEST_CASE("tensor-product decomposition equals the 4-index sum (square and KL, asymmetric)") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(0.1, 2.0);
  const int n = 5, m = 4;
  Matrix<double> C1(n, n), C2(m, m), T(n, m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) C1(i, j) = U(rng);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) C2(i, j) = U(rng);
  Vector<double> p = Vector<double>::Random(n).cwiseAbs().array() + 0.1, q = Vector<double>::Random(m).cwiseAbs().array() + 0.1;
  p /= p.sum();
  q /= q.sum();
  // any plan with marginals p, q: the decomposition uses them
  T = p * q.transpose();
  for (auto loss : {GWLoss::Square, GWLoss::KL}) {
    const Matrix<double> L = gwot::gw_tensor_product(C1, C2, p, q, T, loss);
    CHECK(max_abs_diff(L, brute_tensor(C1, C2, T, loss)) < 1e-12);
    CHECK(gwot::gw_loss(C1, C2, p, q, T, loss) == doctest::Approx(brute_gw(C1, C2, T, loss)).epsilon(1e-12));
  }
}

TEST_CASE("GW-1: reversed point clouds give the anti-identity plan (POT test_gromov)") {
  const int n = 20;
  const auto xs = gaussian_points(n, 2, 1);
  const Matrix<double> C1 = normalised_sq_dist(xs), C2 = normalised_sq_dist(reversed_rows(xs));
  const auto p = uniform(n), q = uniform(n);
  const Matrix<double> G0 = p * q.transpose();
  const auto r = gwot::gromov_wasserstein(C1, C2, p, q, cg_options(), G0);
  CHECK(r.converged());
  CHECK(max_abs_diff(r.plan, anti_identity(n)) < 1e-4);
  CHECK(marginal_gap(r.plan, p, q) < 1e-4);
  CHECK(r.value == doctest::Approx(0.0).scale(1.0).epsilon(1e-8));
  CHECK(r.value == doctest::Approx(brute_gw(C1, C2, r.plan, GWLoss::Square)).scale(1.0).epsilon(1e-10));
  CHECK(r.history.size() == std::size_t(r.iterations + 1));
  // KL loss: value ~ 0 (POT: atol 0.1, rtol 0.1)
  const auto k = gwot::gromov_wasserstein(C1, C2, p, q, cg_options(GWLoss::KL), G0);
  CHECK(std::abs(k.value) < 0.1);
  CHECK(marginal_gap(k.plan, p, q) < 1e-4);
}

TEST_CASE("GW-2: an asymmetric matrix against its permutation has GW = 0 (POT test_asymmetric_gromov)") {
  const int n = 20;
  std::mt19937 rng(0);
  std::uniform_real_distribution<double> U(0.0, 10.0);
  Matrix<double> C1(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) C1(i, j) = U(rng);
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  const Matrix<double> C2 = permute(C1, perm);
  const auto p = uniform(n), q = uniform(n);
  const auto r = gwot::gromov_wasserstein(C1, C2, p, q, cg_options(), p * q.transpose());
  CHECK(marginal_gap(r.plan, p, q) < 1e-4);
  CHECK(std::abs(r.value) < 1e-4);
  // The same with the symmetric formulas forced would use a wrong gradient: Auto must detect it.
  auto o = cg_options();
  o.symmetry = gwot::Symmetry::Asymmetric;
  const auto r2 = gwot::gromov_wasserstein(C1, C2, p, q, o, p * q.transpose());
  CHECK(max_abs_diff(r.plan, r2.plan) < 1e-12);
  // Entropic on the asymmetric pair (POT test_asymmetric_entropic_gromov: eps 0.1, 5 its).
  const auto e = gwot::entropic_gromov_wasserstein(C1, C2, p, q, 0.1, entropic_options(EntropicSolver::PGD, 5));
  CHECK(marginal_gap(e.plan, p, q) < 1e-4);
  // Beyond POT's marginal check: the iterates are PGD's on the asymmetric gradient
  // L (x) T + L^T (x) T (brute force) and the value is the plan's. At epsilon 0.1 the plans are
  // permutations whatever the gradient; at epsilon 20 they are soft, and there the symmetric
  // formulas (forced) give another plan, so Auto's detection is what the check sees.
  const auto ro = reference_pgd_options(5);
  for (double eps : {0.1, 20.0}) {
    CAPTURE(eps);
    const auto ea = gwot::entropic_gromov_wasserstein(C1, C2, p, q, eps, ro);
    CHECK(max_abs_diff(ea.plan, pgd_reference(C1, C2, p, q, eps, 5, GWLoss::Square, ro.sinkhorn)) < 1e-9);
    CHECK(ea.value == doctest::Approx(brute_gw(C1, C2, ea.plan, GWLoss::Square)).epsilon(1e-10));
    auto rs = ro;
    rs.symmetry = gwot::Symmetry::Symmetric;
    const double moved = max_abs_diff(gwot::entropic_gromov_wasserstein(C1, C2, p, q, eps, rs).plan, ea.plan);
    if (eps > 1) CHECK(moved > 1e-4);  // 3.7e-4 (at epsilon 0.1: 1e-55)
  }
}

TEST_CASE("EGW-1/2 and PPA-1: entropic and proximal GW marginals and values (POT test_entropic_gromov)") {
  const int n = 10;
  const auto xs = gaussian_points(n, 2, 42);
  const Matrix<double> C1 = normalised_sq_dist(xs), C2 = normalised_sq_dist(reversed_rows(xs));
  const auto p = uniform(n), q = uniform(n);
  for (auto loss : {GWLoss::Square, GWLoss::KL}) {
    CAPTURE(gwot::to_string(loss));
    const auto r = gwot::entropic_gromov_wasserstein(C1, C2, p, q, 1e-2, entropic_options(EntropicSolver::PGD, 10, loss));
    CHECK(marginal_gap(r.plan, p, q) < 1e-4);
    CHECK(r.value == doctest::Approx(brute_gw(C1, C2, r.plan, loss)).scale(1.0).epsilon(1e-9));
    // POT's |value| < 0.1 holds for the unoptimised coupling p q^T too (0.087 with the square
    // loss here): 10 iterations must lower it tenfold (square: 0.0043, KL: 0.049 of 0.82).
    const double product = brute_gw(C1, C2, p * q.transpose(), loss);
    CHECK(r.value < 0.1 * product);
    // With cold projections and a fixed count, the iterates are POT's loop's.
    const auto ro = reference_pgd_options(10, loss);
    const auto rr = gwot::entropic_gromov_wasserstein(C1, C2, p, q, 1e-2, ro);
    CHECK(max_abs_diff(rr.plan, pgd_reference(C1, C2, p, q, 1e-2, 10, loss, ro.sinkhorn)) < 1e-9);
  }
  // PPA with one Sinkhorn sweep per outer iteration: rows exact, columns within 1e-2.
  auto o = entropic_options(EntropicSolver::PPA, 10);
  o.sinkhorn.max_iter = 1;
  const auto r = gwot::entropic_gromov_wasserstein(C1, C2, p, q, 1e-1, o);
  CHECK((r.plan.rowwise().sum() - p).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((r.plan.colwise().sum().transpose() - q).cwiseAbs().maxCoeff() < 1e-2);
  auto ok = entropic_options(EntropicSolver::PPA, 10, GWLoss::KL);
  const auto rk = gwot::entropic_gromov_wasserstein(C1, C2, p, q, 1e-1, ok);
  CHECK(std::abs(rk.value) < 0.1);
  // Unconverged PPA at 10 iterations reports it.
  CHECK(r.status == Status::MaxIterations);
}

TEST_CASE("PGD reproduces POT's iteration: Sinkhorn on 2 L(x)T from a cold start") {
  const int n = 8, m = 6;
  const auto xs = gaussian_points(n, 2, 3), xt = gaussian_points(m, 2, 4);
  const Matrix<double> C1 = normalised_sq_dist(xs), C2 = normalised_sq_dist(xt);
  const auto p = uniform(n), q = uniform(m);
  const double eps = 0.05;
  auto o = entropic_options(EntropicSolver::PGD, 7);
  o.tol = 0;
  o.warm_start_duals = false;
  o.sinkhorn.method = gwot::SinkhornMethod::Kernel;
  o.sinkhorn.check_every = 10;  // POT's inner stopping test (gwot's inner default checks every iteration)
  const auto r = gwot::entropic_gromov_wasserstein(C1, C2, p, q, eps, o);
  // Reference: the loop of POT's entropic_gromov_wasserstein with the brute-force tensor.
  gwot::SinkhornOptions so;
  so.method = gwot::SinkhornMethod::Kernel;
  const Matrix<double> T = pgd_reference(C1, C2, p, q, eps, 7, GWLoss::Square, so);
  CHECK(r.iterations == 7);
  CHECK(max_abs_diff(r.plan, T) < 1e-12);
}

TEST_CASE("PPA with epsilon = 2 beta reproduces the GWL proximal iteration (Xu et al.)") {
  const int n = 7, m = 9;
  const auto xs = gaussian_points(n, 2, 5), xt = gaussian_points(m, 2, 6);
  const Matrix<double> C1 = normalised_sq_dist(xs), C2 = normalised_sq_dist(xt);
  Vector<double> p = Vector<double>::LinSpaced(n, 1, 2), q = Vector<double>::LinSpaced(m, 2, 1);
  p /= p.sum();
  q /= q.sum();
  const double beta = 0.1;
  const int outer = 15, inner = 2;
  // GWL: cost = L(x)T (no factor 2), K = exp(-cost / beta) (.) T, dual a kept across iterations.
  Matrix<double> T = p * q.transpose();
  Vector<double> a = Vector<double>::Constant(n, 1.0 / n), b(m);
  for (int it = 0; it < outer; ++it) {
    const Matrix<double> cost = brute_tensor(C1, C2, T, GWLoss::Square);
    const Matrix<double> K = (-cost.array() / beta).exp().matrix().cwiseProduct(T);
    for (int k = 0; k < inner; ++k) {
      b = q.array() / (K.transpose() * a).array();
      a = p.array() / (K * b).array();
    }
    T = a.asDiagonal() * K * b.asDiagonal();
  }
  auto o = entropic_options(EntropicSolver::PPA, outer);
  o.tol = 0;
  o.sinkhorn.max_iter = inner;
  o.sinkhorn.method = gwot::SinkhornMethod::Kernel;
  const auto r = gwot::entropic_gromov_wasserstein(C1, C2, p, q, gwot::epsilon_from_gwl_beta(beta), o);
  CHECK(max_abs_diff(r.plan, T) < 1e-12);
  // Sparse structure matrices give the same iterates.
  const auto s = gwot::entropic_gromov_wasserstein(to_sparse(C1), to_sparse(C2), p, q, gwot::epsilon_from_gwl_beta(beta), o);
  CHECK(max_abs_diff(s.plan, T) < 1e-12);
  // The log domain gives the same iterates as the kernel form.
  o.sinkhorn.method = gwot::SinkhornMethod::Log;
  const auto l = gwot::entropic_gromov_wasserstein(C1, C2, p, q, gwot::epsilon_from_gwl_beta(beta), o);
  CHECK(max_abs_diff(l.plan, T) < 1e-10);
}

TEST_CASE("brute force over permutations: CG on permutation-equivalent inputs reaches GW = 0") {
  std::mt19937 rng(11);
  int solved = 0, total = 0;
  for (int n = 3; n <= 7; ++n)
    for (int trial = 0; trial < 6; ++trial) {
      const auto x = gaussian_points(n, 2, unsigned(100 * n + trial));
      const Matrix<double> C1 = normalised_sq_dist(x);
      std::vector<int> perm(static_cast<std::size_t>(n));
      std::iota(perm.begin(), perm.end(), 0);
      std::shuffle(perm.begin(), perm.end(), rng);
      const Matrix<double> C2 = permute(C1, perm);
      const auto p = uniform(n);
      // best permutation value by enumeration (0 here, but computed, not assumed)
      std::vector<int> s(static_cast<std::size_t>(n));
      std::iota(s.begin(), s.end(), 0);
      double best = INFINITY;
      do {
        Matrix<double> P = Matrix<double>::Zero(n, n);
        for (int i = 0; i < n; ++i) P(i, s[std::size_t(i)]) = 1.0 / n;
        best = std::min(best, brute_gw(C1, C2, P, GWLoss::Square));
      } while (std::next_permutation(s.begin(), s.end()));
      const auto r = gwot::gromov_wasserstein(C1, C2, p, p);
      ++total;
      CHECK(r.value >= -1e-12);
      CHECK(r.value == doctest::Approx(brute_gw(C1, C2, r.plan, GWLoss::Square)).scale(1.0).epsilon(1e-10));
      // Never below the best permutation (it is the optimum here) and never worse than it.
      CHECK(r.value >= best - 1e-10);
      CHECK(r.value <= best + 1e-8);
      if (r.value <= best + 1e-8) ++solved;
    }
  MESSAGE("CG reached the best permutation on " << solved << " of " << total << " problems");
}

TEST_CASE("invariances: permutation, symmetry GW(C1, C2) = GW(C2, C1), non-negativity, float") {
  const int n = 12, m = 9;
  const auto x = gaussian_points(n, 3, 8), y = gaussian_points(m, 2, 9);
  const Matrix<double> C1 = normalised_sq_dist(x), C2 = normalised_sq_dist(y);
  const auto p = uniform(n), q = uniform(m);
  const auto r = gwot::gromov_wasserstein(C1, C2, p, q);
  const auto rt = gwot::gromov_wasserstein(C2, C1, q, p);
  CHECK(r.value >= 0);
  CHECK(r.value == doctest::Approx(rt.value).epsilon(1e-6));
  auto eo = entropic_options(EntropicSolver::PGD, 1000);
  const auto e = gwot::entropic_gromov_wasserstein(C1, C2, p, q, 0.05, eo);
  const auto et = gwot::entropic_gromov_wasserstein(C2, C1, q, p, 0.05, eo);
  CHECK(e.converged());
  CHECK(max_abs_diff(e.plan, Matrix<double>(et.plan.transpose())) < 1e-6);
  CHECK(e.value >= 0);
  // relabelling the nodes of C1 permutes the plan's rows
  std::vector<int> perm(static_cast<std::size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::reverse(perm.begin(), perm.end());
  std::rotate(perm.begin(), perm.begin() + 3, perm.end());
  const auto ep = gwot::entropic_gromov_wasserstein(permute(C1, perm), C2, p, q, 0.05, eo);
  Matrix<double> rows(n, m);
  for (int i = 0; i < n; ++i) rows.row(i) = e.plan.row(perm[std::size_t(i)]);
  CHECK(max_abs_diff(ep.plan, rows) < 1e-6);
  CHECK(ep.value == doctest::Approx(e.value).epsilon(1e-6));
  // float agrees with double
  auto fo = eo;
  fo.tol = 1e-6;
  fo.sinkhorn.tol = 1e-7;
  const auto ef = gwot::entropic_gromov_wasserstein(Matrix<float>(C1.cast<float>()), Matrix<float>(C2.cast<float>()),
                                                    Vector<float>(p.cast<float>()), Vector<float>(q.cast<float>()), 0.05, fo);
  CHECK(max_abs_diff(ef.plan, e.plan) < 1e-4);
  const auto rf = gwot::gromov_wasserstein(Matrix<float>(C1.cast<float>()), Matrix<float>(C2.cast<float>()),
                                           Vector<float>(p.cast<float>()), Vector<float>(q.cast<float>()));
  CHECK(rf.value == doctest::Approx(r.value).epsilon(1e-3).scale(1e-6));
}

TEST_CASE("FGW-1: fused GW with reversed features gives the anti-identity (POT test_fgw)") {
  const int n = 20;
  const auto xs = gaussian_points(n, 2, 42);
  const Matrix<double> C1 = normalised_sq_dist(xs), C2 = normalised_sq_dist(reversed_rows(xs));
  Matrix<double> ys(n, 1);
  for (int i = 0; i < n; ++i) ys(i, 0) = xs(i, 0) + xs(i, 1);
  const Matrix<double> yt = reversed_rows(ys);
  Matrix<double> M = sq_distances(ys, yt);
  M /= M.maxCoeff();
  const auto p = uniform(n), q = uniform(n);
  const auto r = gwot::fused_gromov_wasserstein(M, C1, C2, p, q, 0.5, cg_options(), p * q.transpose());
  CHECK(max_abs_diff(r.plan, anti_identity(n)) < 1e-4);
  CHECK(marginal_gap(r.plan, p, q) < 1e-4);
  CHECK(std::abs(r.value) < 1e-6);
  CHECK(r.linear_part == doctest::Approx((M.array() * r.plan.array()).sum()).scale(1.0).epsilon(1e-12));
  CHECK(r.gw_part == doctest::Approx(brute_gw(C1, C2, r.plan, GWLoss::Square)).scale(1.0).epsilon(1e-12));
  CHECK(r.value == doctest::Approx(0.5 * r.linear_part + 0.5 * r.gw_part).scale(1.0).epsilon(1e-12));
  // entropic fused variant
  const auto e = gwot::entropic_fused_gromov_wasserstein(M, C1, C2, p, q, 1e-2, 0.5, entropic_options(EntropicSolver::PGD, 1000));
  CHECK(marginal_gap(e.plan, p, q) < 1e-4);
  // POT's |value| < 0.1 holds for the unoptimised coupling p q^T too (0.11 here): the plan must
  // lower it tenfold (0.0048) and be PGD on the fused gradient (below).
  const double product = 0.5 * (M.array() * (p * q.transpose()).array()).sum() +
                         0.5 * brute_gw(C1, C2, p * q.transpose(), GWLoss::Square);
  CHECK(e.value < 0.1 * product);
  CHECK(e.value == doctest::Approx(0.5 * (M.array() * e.plan.array()).sum() +
                                   0.5 * brute_gw(C1, C2, e.plan, GWLoss::Square))
                       .scale(1.0)
                       .epsilon(1e-10));
  const auto fo = reference_pgd_options(20);
  const auto ef = gwot::entropic_fused_gromov_wasserstein(M, C1, C2, p, q, 1e-2, 0.5, fo);
  CHECK(max_abs_diff(ef.plan, pgd_reference(C1, C2, p, q, 1e-2, 20, GWLoss::Square, fo.sinkhorn, &M, 0.5)) < 1e-9);
  // alpha = 0 is exact OT on M
  const auto lin = gwot::fused_gromov_wasserstein(M, C1, C2, p, q, 0.0);
  const auto ot = gwot::emd(p, q, M);
  CHECK(lin.value == doctest::Approx(ot.cost).scale(1.0).epsilon(1e-9));
}

TEST_CASE("sparse and dense structure matrices agree") {
  // Two random graphs (adjacency), 30 nodes.
  // Weighted edges: 0/1 adjacency makes the linearised costs full of ties, and CG's path then
  // depends on rounding (dense and sparse products round differently).
  std::mt19937 rng(3);
  std::bernoulli_distribution edge(0.15);
  std::uniform_real_distribution<double> weight(0.5, 1.5);
  const int n = 30;
  Matrix<double> A = Matrix<double>::Zero(n, n), B;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (edge(rng)) A(i, j) = A(j, i) = weight(rng);
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  B = permute(A, perm);
  const auto p = uniform(n);
  auto o = entropic_options(EntropicSolver::PPA, 100);
  const auto d = gwot::entropic_gromov_wasserstein(A, B, p, p, 0.05, o);
  const auto s = gwot::entropic_gromov_wasserstein(to_sparse(A), to_sparse(B), p, p, 0.05, o);
  CHECK(max_abs_diff(d.plan, s.plan) < 1e-10);
  CHECK(d.value == doctest::Approx(s.value).epsilon(1e-10));
  const auto dc = gwot::gromov_wasserstein(A, B, p, p);
  const auto sc = gwot::gromov_wasserstein(to_sparse(A), to_sparse(B), p, p);
  CHECK(max_abs_diff(dc.plan, sc.plan) < 1e-10);
  CHECK(dc.value == doctest::Approx(sc.value).epsilon(1e-10).scale(1e-12));
}

TEST_CASE("gradients of the GW value match finite differences") {
  const int n = 5, m = 4;
  const auto x = gaussian_points(n, 2, 31), y = gaussian_points(m, 2, 32);
  const Matrix<double> C1 = normalised_sq_dist(x), C2 = normalised_sq_dist(y);
  const auto p = uniform(n), q = uniform(m);
  for (auto loss : {GWLoss::Square, GWLoss::KL}) {
    CAPTURE(gwot::to_string(loss));
    Matrix<double> C1l = C1, C2l = C2;
    if (loss == GWLoss::KL) {  // positive entries for the KL loss
      C1l.array() += 0.5;
      C2l.array() += 0.5;
    }
    auto o = cg_options(loss);
    o.tol_rel = o.tol_abs = 1e-14;
    const auto r = gwot::gromov_wasserstein(C1l, C2l, p, q, o);
    REQUIRE(r.converged());
    const auto g = gwot::gromov_gradients(C1l, C2l, p, q, r, loss);
    const double h = 1e-6;
    // d/dC1 along a symmetric direction, re-solving from the optimum (envelope theorem)
    Matrix<double> D1 = Matrix<double>::Zero(n, n);
    D1(0, 1) = D1(1, 0) = 1.0;
    D1(2, 3) = D1(3, 2) = -0.5;
    const double fp = gwot::gromov_wasserstein(Matrix<double>(C1l + h * D1), C2l, p, q, o, r.plan).value;
    const double fm = gwot::gromov_wasserstein(Matrix<double>(C1l - h * D1), C2l, p, q, o, r.plan).value;
    CHECK((fp - fm) / (2 * h) == doctest::Approx((g.dC1.array() * D1.array()).sum()).epsilon(1e-4).scale(1e-6));
    Matrix<double> D2 = Matrix<double>::Zero(m, m);
    D2(0, 2) = D2(2, 0) = 1.0;
    D2(1, 1) = 0.3;
    const double gp = gwot::gromov_wasserstein(C1l, Matrix<double>(C2l + h * D2), p, q, o, r.plan).value;
    const double gm = gwot::gromov_wasserstein(C1l, Matrix<double>(C2l - h * D2), p, q, o, r.plan).value;
    CHECK((gp - gm) / (2 * h) == doctest::Approx((g.dC2.array() * D2.array()).sum()).epsilon(1e-4).scale(1e-6));
    // d/dp along a zero-sum direction: re-solve from a start plan with the perturbed marginals
    Vector<double> dp = Vector<double>::Zero(n);
    dp[0] = 1.0;
    dp[n - 1] = -1.0;
    const double hp = 1e-5;
    auto value_at = [&](double t) {  // from the default start p' q^T, as r was solved
      const Vector<double> pt = p + t * dp;
      return gwot::gromov_wasserstein(C1l, C2l, pt, q, o).value;
    };
    const double dfd = (value_at(hp) - value_at(-hp)) / (2 * hp);
    CHECK(dfd == doctest::Approx(g.dp.dot(dp)).epsilon(1e-3).scale(1e-5));
  }
}

TEST_CASE("invalid input names the argument") {
  const auto x = gaussian_points(4, 2, 1);
  const Matrix<double> C = normalised_sq_dist(x);
  const auto p = uniform(4);
  using gwot::testing::message_of;
  CHECK(message_of([&] { gwot::gromov_wasserstein(Matrix<double>(C.leftCols(3)), C, p, p); }).find("'C1' must be square") != std::string::npos);
  CHECK(message_of([&] { gwot::gromov_wasserstein(C, C, uniform(3), p); }).find("'p' has size 3") != std::string::npos);
  CHECK(message_of([&] { gwot::gromov_wasserstein(C, C, p, Vector<double>(2 * p)); }).find("different total mass") != std::string::npos);
  Matrix<double> bad = C;
  bad(0, 1) = NAN;
  CHECK(message_of([&] { gwot::entropic_gromov_wasserstein(C, bad, p, p, 0.1); }).find("'C2' has a NaN") != std::string::npos);
  CHECK(message_of([&] { gwot::entropic_gromov_wasserstein(C, C, p, p, 0.0); }).find("'epsilon'") != std::string::npos);
  CHECK(message_of([&] { gwot::fused_gromov_wasserstein(C, C, C, p, p, 1.5); }).find("'alpha'") != std::string::npos);
  CHECK(message_of([&] { gwot::fused_gromov_wasserstein(Matrix<double>(C.leftCols(2)), C, C, p, p); }).find("'M' has shape 4 x 2") != std::string::npos);
  CHECK(message_of([&] { gwot::gromov_wasserstein(C, C, p, p, {}, Matrix<double>::Identity(4, 4)); }).find("'G0' does not have marginals") != std::string::npos);
  CHECK(message_of([&] { gwot::gromov_wasserstein(Matrix<double>(C.array() - 0.5), C, p, p, cg_options(GWLoss::KL)); }).find("KL loss needs C1 >= 0") != std::string::npos);
  auto so = entropic_options(EntropicSolver::PGD, 10, GWLoss::KL);
  CHECK(message_of([&] { gwot::entropic_gromov_wasserstein(to_sparse(C), to_sparse(C), p, p, 0.1, so); }).find("square loss only") != std::string::npos);
  GromovOptions o;
  o.max_iter = 0;
  CHECK(message_of([&] { gwot::gromov_wasserstein(C, C, p, p, o); }).find("max_iter") != std::string::npos);
  EntropicGromovOptions eo;
  eo.sinkhorn.max_iter = 0;
  CHECK(message_of([&] { gwot::entropic_gromov_wasserstein(C, C, p, p, 0.1, eo); }).find("sinkhorn.max_iter") != std::string::npos);
  CHECK(gwot::gw_distance(4.0) == doctest::Approx(1.0));
}

TEST_CASE("entropic GW ignores sinkhorn.compute_plan = false (the plan is the iterate)") {
  const auto x = gaussian_points(6, 2, 2);
  const Matrix<double> C = normalised_sq_dist(x);
  auto o = entropic_options(EntropicSolver::PGD, 20);
  o.sinkhorn.compute_plan = false;
  const auto r = gwot::entropic_gromov_wasserstein(C, C, uniform(6), uniform(6), 0.05, o);
  o.sinkhorn.compute_plan = true;
  const auto with_plan = gwot::entropic_gromov_wasserstein(C, C, uniform(6), uniform(6), 0.05, o);
  REQUIRE(r.plan.rows() == 6);
  CHECK(max_abs_diff(r.plan, with_plan.plan) == 0.0);
  CHECK(r.value == with_plan.value);
  CHECK(marginal_gap(r.plan, uniform(6), uniform(6)) < 1e-6);
}

TEST_CASE("low-rank structure matrices (point clouds) give the dense products") {
  // Squared distances of 2-D points have rank <= 4: the solver factors them exactly.
  const int n = 120, m = 96;
  const Matrix<double> C1 = normalised_sq_dist(gaussian_points(n, 2, 51));
  const Matrix<double> C2 = normalised_sq_dist(gaussian_points(m, 3, 52));
  const auto p = uniform(n), q = uniform(m);
  Matrix<double> T = Matrix<double>::Random(n, m).cwiseAbs();
  T /= T.sum();
  // L (x) T with the given p, q, written out densely
  Matrix<double> dense = -2.0 * C1 * T * C2.transpose();
  dense.colwise() += C1.array().square().matrix() * p;
  dense.rowwise() += (C2.array().square().matrix() * q).transpose();
  const Matrix<double> L = gwot::gw_tensor_product(C1, C2, p, q, T);
  CHECK(max_abs_diff(L, dense) < 1e-12);
  // CG and entropic results are consistent with the dense formulas
  const auto g = gwot::gromov_wasserstein(C1, C2, p, q);
  Matrix<double> Lg = -2.0 * C1 * g.plan * C2.transpose();
  Lg.colwise() += C1.array().square().matrix() * p;
  Lg.rowwise() += (C2.array().square().matrix() * q).transpose();
  CHECK(g.value == doctest::Approx((Lg.array() * g.plan.array()).sum()).epsilon(1e-9));
  const auto e = gwot::entropic_gromov_wasserstein(C1, C2, p, q, 0.01, entropic_options(EntropicSolver::PGD, 50));
  CHECK(marginal_gap(e.plan, p, q) < 1e-8);
}

TEST_CASE("low-rank asymmetric structure matrices: factored products equal the 4-index sums (square, KL)") {
  // C = X Y^T with positive X, Y: asymmetric, rank 3, large enough (n >= 32) to be factored.
  // Both parts of the asymmetric objective use the factors of C and of C^T, and the KL loss
  // factors h1(C1) = C1 only; each PGD iteration must equal the brute-force one.
  const int n = 48, m = 40;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.1, 1.0);
  auto low_rank = [&](int k) {
    Matrix<double> X(k, 3), Y(k, 3);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < 3; ++j) {
        X(i, j) = U(rng);
        Y(i, j) = U(rng);
      }
    const Matrix<double> C = X * Y.transpose();
    return Matrix<double>(C / C.maxCoeff());
  };
  const Matrix<double> C1 = low_rank(n), C2 = low_rank(m);
  const auto p = uniform(n), q = uniform(m);
  const double eps = 0.05;
  for (auto loss : {GWLoss::Square, GWLoss::KL}) {
    CAPTURE(int(loss));
    auto o = entropic_options(EntropicSolver::PGD, 4, loss);
    o.tol = 0;
    o.warm_start_duals = false;
    o.sinkhorn.method = gwot::SinkhornMethod::Kernel;
    o.sinkhorn.check_every = 10;
    const auto r = gwot::entropic_gromov_wasserstein(C1, C2, p, q, eps, o);
    Matrix<double> T = p * q.transpose();
    gwot::SinkhornOptions so;
    so.method = gwot::SinkhornMethod::Kernel;
    for (int it = 0; it < 4; ++it) {
      const Matrix<double> grad = brute_tensor(C1, C2, T, loss) +
                                  brute_tensor(C1.transpose(), C2.transpose(), T, loss);
      T = gwot::sinkhorn(p, q, grad, eps, so).plan;
    }
    CHECK(max_abs_diff(r.plan, T) < 1e-12);
    CHECK(r.value == doctest::Approx(brute_gw(C1, C2, r.plan, loss)).epsilon(1e-10));
  }
}
