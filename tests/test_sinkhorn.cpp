// Sinkhorn-Knopp: POT's own test cases (PythonOT/POT test/test_bregman.py; the SK-n names are
// ours, docs/sinkhorn.md, "Tests and benchmarks") and property tests.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "gwot/assignment.hpp"
#include "gwot/error.hpp"
#include "gwot/sinkhorn.hpp"
#include "test_util.hpp"

using gwot::Matrix;
using gwot::SinkhornMethod;
using gwot::SinkhornOptions;
using gwot::Status;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp

namespace {

// POT's sinkhorn_knopp written out plainly: u = 1/n, then K^T u, v = b / K^T u, u = a / K v.
Matrix<double> reference_sinkhorn(const Vector<double>& a, const Vector<double>& b,
                                  const Matrix<double>& M, double reg, int iters) {
  const Matrix<double> K = (-M.array() / reg).exp().matrix();
  Vector<double> u = Vector<double>::Constant(a.size(), 1.0 / double(a.size()));
  Vector<double> v(b.size());
  for (int it = 0; it < iters; ++it) {
    v = b.array() / (K.transpose() * u).array();
    u = a.array() / (K * v).array();
  }
  return u.asDiagonal() * K * v.asDiagonal();
}

SinkhornOptions with_method(SinkhornMethod m, int max_iter = 1000, double tol = 1e-9) {
  SinkhornOptions o;
  o.method = m;
  o.max_iter = max_iter;
  o.tol = tol;
  return o;
}

template <class S>
double marginal_gap(const Matrix<S>& T, const Vector<S>& a, const Vector<S>& b) {
  const double r = (T.rowwise().sum().template cast<double>() - a.template cast<double>()).cwiseAbs().maxCoeff();
  const double c = (T.colwise().sum().transpose().template cast<double>() - b.template cast<double>()).cwiseAbs().maxCoeff();
  return std::max(r, c);
}


}  // namespace

TEST_CASE("SK-1: marginals of a converged plan (POT test_sinkhorn)") {
  const auto x = gaussian_points(100, 2, 0);
  const Matrix<double> M = sq_distances(x, x);
  const auto a = uniform(100), b = uniform(100);
  for (auto method : {SinkhornMethod::Auto, SinkhornMethod::Kernel, SinkhornMethod::Log}) {
    CAPTURE(gwot::to_string(method));
    const auto r = gwot::sinkhorn(a, b, M, 1.0, with_method(method, 1000, 1e-10));
    CHECK(r.status == Status::Converged);
    CHECK(marginal_gap(r.plan, a, b) < 1e-5);
    CHECK(r.marginal_error < 1e-10);
  }
}

TEST_CASE("SK-2: kernel, log and epsilon-scaling agree") {
  const auto x = gaussian_points(100, 2, 0);
  const Matrix<double> M = sq_distances(x, x);
  const auto a = uniform(100), b = uniform(100);
  const auto k = gwot::sinkhorn(a, b, M, 1.0, with_method(SinkhornMethod::Kernel, 5000, 1e-12));
  const auto l = gwot::sinkhorn(a, b, M, 1.0, with_method(SinkhornMethod::Log, 5000, 1e-12));
  const auto e = gwot::sinkhorn(a, b, M, 1.0, with_method(SinkhornMethod::EpsilonScaling, 5000, 1e-12));
  REQUIRE(k.converged());
  REQUIRE(l.converged());
  REQUIRE(e.converged());
  CHECK(max_abs_diff(k.plan, l.plan) < 1e-5 / 100);
  CHECK(max_abs_diff(k.plan, e.plan) < 1e-5 / 100);
  CHECK(k.transport_cost == doctest::Approx(l.transport_cost).epsilon(1e-9));
  CHECK(k.objective == doctest::Approx(e.objective).epsilon(1e-8));
}

TEST_CASE("kernel and log modes reproduce POT's iterates exactly for a fixed iteration count") {
  std::mt19937 rng(3);
  for (auto [n, m] : {std::pair{7, 7}, std::pair{13, 5}, std::pair{4, 19}}) {
    const auto x = gaussian_points(n, 2, 11 + n), y = gaussian_points(m, 2, 17 + m);
    Matrix<double> M = sq_distances(x, y);
    M /= M.maxCoeff();
    Vector<double> a = Vector<double>::Random(n).array().abs() + 0.1;
    Vector<double> b = Vector<double>::Random(m).array().abs() + 0.1;
    a /= a.sum();
    b /= b.sum();
    for (int iters : {1, 2, 17}) {
      const Matrix<double> ref = reference_sinkhorn(a, b, M, 0.1, iters);
      const auto k = gwot::sinkhorn(a, b, M, 0.1, with_method(SinkhornMethod::Kernel, iters, 0.0));
      const auto l = gwot::sinkhorn(a, b, M, 0.1, with_method(SinkhornMethod::Log, iters, 0.0));
      CHECK(k.iterations == iters);
      CHECK(l.iterations == iters);
      CHECK(max_abs_diff(k.plan, ref) < 1e-13);
      CHECK(max_abs_diff(l.plan, ref) < 1e-13);
    }
  }
}

TEST_CASE("SK-5: an exhausted budget is a status, not a print") {
  const auto x = gaussian_points(50, 2, 1);
  const Matrix<double> M = sq_distances(x, x);
  for (auto method : {SinkhornMethod::Kernel, SinkhornMethod::Log, SinkhornMethod::EpsilonScaling}) {
    const auto r = gwot::sinkhorn(uniform(50), uniform(50), M, 1.0, with_method(method, 1, 0.0));
    CHECK(r.status == Status::MaxIterations);
    CHECK(r.message.find("max_iterations") != std::string::npos);
    CHECK(r.plan.allFinite());
  }
}

TEST_CASE("SK-3: very small epsilon stays finite and approaches the exact 1-D cost") {
  // 1-D Gaussian histograms on a grid, M = (i - j)^2 unnormalised, reg = 1e-5 (the kernel
  // underflows everywhere but on the diagonal).
  const int n = 100;
  Vector<double> a(n), b(n);
  for (int i = 0; i < n; ++i) {
    a[i] = std::exp(-0.5 * std::pow((i - 30) / 10.0, 2));
    b[i] = std::exp(-0.5 * std::pow((i - 40) / 10.0, 2));
  }
  a /= a.sum();
  b /= b.sum();
  Matrix<double> M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = double(i - j) * double(i - j);
  // Exact 1-D optimal transport for a convex cost: the monotone (north-west corner) coupling.
  double exact = 0;
  {
    Vector<double> ra = a, rb = b;
    int i = 0, j = 0;
    while (i < n && j < n) {
      const double t = std::min(ra[i], rb[j]);
      exact += t * M(i, j);
      ra[i] -= t;
      rb[j] -= t;
      if (ra[i] <= 1e-18) ++i;
      else ++j;
    }
  }
  // Plain Sinkhorn converges very slowly here (the contraction rate degrades like
  // exp(-range / reg)); epsilon scaling gets close to the exact cost in a few thousand
  // iterations, a cold log-domain start does not get anywhere near it.
  SinkhornOptions o;
  o.tol = 1e-9;
  o.max_iter = 3000;
  const auto r = gwot::sinkhorn(a, b, M, 1e-5, o);
  CHECK(r.method == SinkhornMethod::EpsilonScaling);
  CHECK(r.plan.allFinite());
  CHECK(r.log_u.allFinite());
  CHECK(r.marginal_error < 1e-3);
  CHECK(r.transport_cost == doctest::Approx(exact).epsilon(1e-2));
  const auto l = gwot::sinkhorn(a, b, M, 1e-5, with_method(SinkhornMethod::Log, 3000, 1e-9));
  CHECK(l.plan.allFinite());
  CHECK(l.marginal_error > 10 * r.marginal_error);
  // Kernel mode forced on this problem: K is the identity to machine precision, so the
  // iteration cannot reach the marginals; it says so and stays finite.
  const auto k = gwot::sinkhorn(a, b, M, 1e-5, with_method(SinkhornMethod::Kernel));
  CHECK(k.status != Status::Converged);
  CHECK(k.plan.allFinite());
}

TEST_CASE("kernel underflow of a whole row is a numerical failure with the last finite iterate") {
  Matrix<double> M(2, 2);
  M << 0, 1, 1000, 1001;
  const auto k = gwot::sinkhorn(uniform(2), uniform(2), M, 1.0, with_method(SinkhornMethod::Kernel));
  CHECK(k.status == Status::NumericalFailure);
  CHECK(k.message.find("under/overflowed") != std::string::npos);
  CHECK_FALSE(k.plan.array().isNaN().any());
  // Row offsets do not change the optimal plan; the log domain absorbs them.
  const auto l = gwot::sinkhorn(uniform(2), uniform(2), M, 1.0);
  CHECK(l.method == SinkhornMethod::Log);
  CHECK(l.converged());
}

TEST_CASE("Auto falls back to the log domain when the kernel fails") {
  // Row offsets up to 10 with reg = 0.01: whole rows of exp(-M / reg) underflow.
  const auto x = gaussian_points(60, 2, 5);
  Matrix<double> M = sq_distances(x, x);
  M /= M.maxCoeff();
  for (int i = 0; i < 60; ++i) M.row(i).array() += 10.0 * i / 59.0;
  SinkhornOptions o;
  o.kernel_range_limit = 1e6;  // pretend the kernel is safe (it is not)
  o.max_iter = 20000;
  const auto r = gwot::sinkhorn(uniform(60), uniform(60), M, 1e-2, o);
  CHECK(r.method == SinkhornMethod::Log);
  CHECK(r.converged());
  CHECK(r.message.find("resumed in the log domain") != std::string::npos);
  const auto l = gwot::sinkhorn(uniform(60), uniform(60), M, 1e-2, with_method(SinkhornMethod::Log, 20000));
  CHECK(max_abs_diff(r.plan, l.plan) < 1e-7);
}

TEST_CASE("SK-6: empty histograms mean uniform weights") {
  const auto x = gaussian_points(30, 2, 2), y = gaussian_points(20, 2, 3);
  const Matrix<double> M = sq_distances(x, y);
  const auto r = gwot::sinkhorn(Vector<double>(), Vector<double>(), M, 1.0);
  REQUIRE(r.converged());
  CHECK(marginal_gap(r.plan, uniform(30), uniform(20)) < 1e-8);
}

TEST_CASE("SK-8: warm start from optimal duals and from a previous result") {
  const int n = 20;
  Matrix<double> M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = std::pow((i - j) / double(n), 2);
  const double reg = 0.01;
  const auto cold = gwot::sinkhorn(uniform(n), uniform(n), M, reg, with_method(SinkhornMethod::Log, 10000, 1e-12));
  REQUIRE(cold.converged());
  // Warm start from the exact problem's duals (assignment duals / n are the EMD duals here).
  const auto lsa = gwot::linear_sum_assignment(M);
  REQUIRE(lsa.optimal());
  gwot::SinkhornWarmStart<double> ws;
  ws.log_u = lsa.u / (double(n) * reg);
  ws.log_v = lsa.v / (double(n) * reg);
  const auto warm = gwot::sinkhorn(uniform(n), uniform(n), M, reg, with_method(SinkhornMethod::Log, 10000, 1e-12), ws);
  REQUIRE(warm.converged());
  CHECK(max_abs_diff(warm.plan, cold.plan) < 1e-5);
  // Restarting from a converged result stops at the first check.
  ws.log_u = cold.log_u;
  ws.log_v = cold.log_v;
  for (auto method : {SinkhornMethod::Kernel, SinkhornMethod::Log}) {
    const auto again = gwot::sinkhorn(uniform(n), uniform(n), M, 1.0, with_method(method, 10000, 1e-12));
    ws.log_u = again.log_u;
    const auto re = gwot::sinkhorn(uniform(n), uniform(n), M, 1.0, with_method(method, 10000, 1e-12), ws);
    CHECK(re.iterations == 1);
    CHECK(max_abs_diff(re.plan, again.plan) < 1e-12);
  }
}

TEST_CASE("invalid input names the argument") {
  const auto x = gaussian_points(5, 2, 7);
  Matrix<double> M = sq_distances(x, x);
  const auto a = uniform(5);
  using gwot::testing::message_of;
  Matrix<double> bad = M;
  bad(1, 2) = std::nan("");
  CHECK(message_of([&] { gwot::sinkhorn(a, a, bad, 1.0); }).find("'M' has a NaN entry at (1, 2)") != std::string::npos);
  bad(1, 2) = INFINITY;
  CHECK(message_of([&] { gwot::sinkhorn(a, a, bad, 1.0); }).find("'M' has an infinite entry") != std::string::npos);
  Vector<double> neg = a;
  neg[0] = -0.1;
  neg[1] += 0.1;
  CHECK(message_of([&] { gwot::sinkhorn(neg, a, M, 1.0); }).find("'a' has a negative entry") != std::string::npos);
  CHECK(message_of([&] { gwot::sinkhorn(a, Vector<double>(2 * a), M, 1.0); }).find("different total mass") != std::string::npos);
  CHECK(message_of([&] { gwot::sinkhorn(uniform(4), a, M, 1.0); }).find("'a' has size 4") != std::string::npos);
  CHECK(message_of([&] { gwot::sinkhorn(a, a, M, 0.0); }).find("'reg'") != std::string::npos);
  CHECK(message_of([&] { gwot::sinkhorn(a, a, M, std::nan("")); }).find("'reg'") != std::string::npos);
  CHECK(message_of([&] { gwot::sinkhorn(Vector<double>(), Vector<double>(), Matrix<double>(0, 3), 1.0); }).find("'M' is empty") != std::string::npos);
  CHECK(message_of([&] { gwot::sinkhorn(Vector<double>::Zero(5), Vector<double>::Zero(5), M, 1.0); }).find("zero total mass") != std::string::npos);
  SinkhornOptions o;
  o.max_iter = 0;
  CHECK(message_of([&] { gwot::sinkhorn(a, a, M, 1.0, o); }).find("max_iter") != std::string::npos);
  o = {};
  o.epsilon_scaling_factor = 1.0;
  CHECK(message_of([&] { gwot::sinkhorn(a, a, M, 1.0, o); }).find("epsilon_scaling_factor") != std::string::npos);
  o = {};
  o.check_every = 0;
  std::string why;
  CHECK_FALSE(o.is_valid(&why));
  CHECK(why.find("check_every") != std::string::npos);
  gwot::SinkhornWarmStart<double> ws;
  ws.log_u = Vector<double>::Zero(3);
  CHECK(message_of([&] { gwot::sinkhorn(a, a, M, 1.0, {}, ws); }).find("warm_start.log_u") != std::string::npos);
}

TEST_CASE("property: random problems satisfy marginals and the reported quantities are consistent") {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> size(2, 40);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = size(rng), m = size(rng);
    Matrix<double> M(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) M(i, j) = U(rng);
    Vector<double> a(n), b(m);
    for (int i = 0; i < n; ++i) a[i] = trial % 5 == 0 && i == 0 ? 0.0 : U(rng) + 0.01;
    for (int j = 0; j < m; ++j) b[j] = U(rng) + 0.01;
    a /= a.sum();
    b /= b.sum();
    const double reg = std::pow(10.0, -2.0 + 2.0 * U(rng));
    for (auto method : {SinkhornMethod::Kernel, SinkhornMethod::Log}) {
      CAPTURE(trial);
      CAPTURE(gwot::to_string(method));
      const auto r = gwot::sinkhorn(a, b, M, reg, with_method(method, 20000, 1e-11));
      REQUIRE(r.converged());
      CHECK(marginal_gap(r.plan, a, b) < 1e-9);
      // plan == exp((f_i + g_j - M_ij) / reg)
      Matrix<double> from_duals(n, m);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) from_duals(i, j) = std::exp((r.f[i] + r.g[j] - M(i, j)) / reg);
      CHECK(max_abs_diff(from_duals, r.plan) < 1e-12);
      double cost = 0, ent = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) {
          cost += r.plan(i, j) * M(i, j);
          if (r.plan(i, j) > 0) ent += r.plan(i, j) * std::log(r.plan(i, j));
        }
      CHECK(r.transport_cost == doctest::Approx(cost).epsilon(1e-10));
      CHECK(r.objective == doctest::Approx(cost + reg * ent).epsilon(1e-8));
      if (a[0] == 0.0) CHECK(r.plan.row(0).cwiseAbs().maxCoeff() == 0.0);
    }
  }
}

TEST_CASE("selectable stopping norms") {
  const auto x = gaussian_points(40, 2, 9);
  const Matrix<double> M = sq_distances(x, x);
  for (auto norm : {gwot::MarginalNorm::L1, gwot::MarginalNorm::L2, gwot::MarginalNorm::Linf}) {
    auto o = with_method(SinkhornMethod::Kernel, 10000, 1e-8);
    o.norm = norm;
    const auto r = gwot::sinkhorn(uniform(40), uniform(40), M, 0.5, o);
    REQUIRE(r.converged());
    const Vector<double> col = r.plan.colwise().sum().transpose() - uniform(40);
    const double e = norm == gwot::MarginalNorm::L1 ? col.lpNorm<1>()
                     : norm == gwot::MarginalNorm::L2 ? col.norm() : col.lpNorm<Eigen::Infinity>();
    CHECK(e < 1e-8);
    CHECK(r.marginal_error == doctest::Approx(e).epsilon(1e-3).scale(1e-12));
  }
}

TEST_CASE("as epsilon -> 0 the Sinkhorn cost approaches the assignment cost") {
  // A permutation problem: the targets are the sources, shuffled and slightly moved.
  const int n = 20;
  const auto x = gaussian_points(n, 2, 21);
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[std::size_t(i)] = (7 * i + 3) % n;
  Matrix<double> y(n, 2);
  const auto noise = gaussian_points(n, 2, 22);
  for (int i = 0; i < n; ++i) y.row(i) = x.row(perm[std::size_t(i)]) + 0.05 * noise.row(i);
  Matrix<double> C = sq_distances(x, y);
  C /= C.maxCoeff();
  const auto lsa = gwot::linear_sum_assignment(C);
  REQUIRE(lsa.optimal());
  const double exact = lsa.cost / n;
  double prev_gap = INFINITY;
  for (double reg : {1e-1, 1e-2, 1e-3, 1e-4}) {
    CAPTURE(reg);
    SinkhornOptions o;
    o.max_iter = 20000;
    o.tol = 1e-10;
    const auto r = gwot::sinkhorn(uniform(n), uniform(n), C, reg, o);
    CHECK(r.marginal_error < 1e-6);
    const double gap = r.transport_cost - exact;
    CHECK(gap >= -1e-6);  // no plan beats the optimum (up to the marginal error)
    CHECK(gap <= reg * 2.0 * std::log(double(n)));  // entropic bias <= reg (H(a) + H(b))
    CHECK(gap <= prev_gap + 1e-12);
    prev_gap = gap;
  }
  CHECK(prev_gap < 1e-5);  // costs are normalised to max 1
}

TEST_CASE("constant cost gives the independent coupling") {
  Matrix<double> M = Matrix<double>::Constant(6, 4, 3.0);
  Vector<double> a(6), b(4);
  a << 1, 2, 3, 4, 5, 6;
  b << 4, 4, 6, 7;
  for (auto method : {SinkhornMethod::Auto, SinkhornMethod::Log, SinkhornMethod::EpsilonScaling}) {
    const auto r = gwot::sinkhorn(a, b, M, 0.1, with_method(method));
    CHECK(r.converged());
    CHECK(max_abs_diff(r.plan, Matrix<double>(a * b.transpose() / 21.0)) < 1e-12);
  }
}

TEST_CASE("float and double agree; threads do not change the answer") {
  const auto x = gaussian_points(300, 2, 4), y = gaussian_points(280, 2, 5);
  Matrix<double> M = sq_distances(x, y);
  M /= M.maxCoeff();
  const Vector<double> a = uniform(300), b = uniform(280);
  for (auto method : {SinkhornMethod::Kernel, SinkhornMethod::Log}) {
    auto o = with_method(method, 2000, 1e-6);
    o.parallel_min_entries = 0;
    o.num_threads = 1;
    const auto d1 = gwot::sinkhorn(a, b, M, 0.05, o);
    o.num_threads = 2;
    const auto d2 = gwot::sinkhorn(a, b, M, 0.05, o);
    const Matrix<float> Mf = M.cast<float>();
    const Vector<float> af = a.cast<float>(), bf = b.cast<float>();
    const auto f2 = gwot::sinkhorn(af, bf, Mf, 0.05f, o);
    REQUIRE(d1.converged());
    REQUIRE(d2.converged());
    CHECK(f2.converged());
    CHECK(max_abs_diff(d1.plan, d2.plan) < 1e-15);
    CHECK(max_abs_diff(d1.plan, Matrix<double>(f2.plan.cast<double>())) < 1e-4 / 300);
    CHECK(f2.transport_cost == doctest::Approx(d1.transport_cost).epsilon(1e-4));
  }
}
