// Tests of unbalanced Sinkhorn (gwot/unbalanced.hpp): the optimality condition of the KL-relaxed
// problem at the returned plan, the reported costs, the limit of large reg_m, the numerical
// failure rule, float inputs and input checks.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>
#include <tuple>

#include "gwot/error.hpp"
#include "gwot/sinkhorn.hpp"
#include "gwot/unbalanced.hpp"
#include "test_util.hpp"

using gwot::Index;
using gwot::Matrix;
using gwot::UnbalancedOptions;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp's helpers

namespace {

// max_ij |d/dT_ij| of the objective: M + reg log T + reg_m log(T1 / a) + reg_m log(T^T 1 / b).
double gradient_norm(const Matrix<double>& T, const Matrix<double>& M, const Vector<double>& a,
                     const Vector<double>& b, double reg, double reg_m) {
  const Vector<double> r = T.rowwise().sum(), c = T.colwise().sum().transpose();
  double worst = 0;
  for (Index i = 0; i < T.rows(); ++i)
    for (Index j = 0; j < T.cols(); ++j)
      worst = std::max(worst, std::abs(M(i, j) + reg * std::log(T(i, j)) + reg_m * std::log(r[i] / a[i]) +
                                       reg_m * std::log(c[j] / b[j])));
  return worst;
}

}  // namespace

TEST_CASE("unbalanced: the returned plan satisfies the optimality condition of the relaxed problem") {
  UnbalancedOptions o;
  o.tol = 1e-13;
  o.max_iter = 100000;
  for (const auto& cfg : {std::tuple{6, 9, 0.5, 1.0, 1.0}, std::tuple{10, 4, 0.1, 0.3, 2.5},
                          std::tuple{3, 3, 1.0, 10.0, 0.4}}) {
    // not structured bindings: CAPTURE and the lambda below use them (clang 14)
    const int n = std::get<0>(cfg), m = std::get<1>(cfg);
    const double reg = std::get<2>(cfg), reg_m = std::get<3>(cfg), mass_b = std::get<4>(cfg);
    CAPTURE(n);
    CAPTURE(reg_m);
    const Matrix<double> M = sq_distances(gaussian_points(n, 2, unsigned(n)), gaussian_points(m, 2, unsigned(m + 50)));
    const Vector<double> a = random_histogram(n, 1, 1.0), b = random_histogram(m, 2, mass_b);
    const auto r = gwot::sinkhorn_unbalanced(a, b, M, reg, reg_m, o);
    REQUIRE(r.converged());
    CHECK(gradient_norm(r.plan, M, a, b, reg, reg_m) < 1e-9);
    CHECK(r.transport_cost == doctest::Approx((r.plan.array() * M.array()).sum()).epsilon(1e-12));
    CHECK(r.mass == doctest::Approx(r.plan.sum()).epsilon(1e-12));
    // The plan is diag(u) K diag(v) with the returned log-scalings.
    const Matrix<double> T = (r.log_u.array().exp().matrix().asDiagonal() * (-M.array() / reg).exp().matrix() *
                              r.log_v.array().exp().matrix().asDiagonal());
    CHECK(max_abs_diff(T, r.plan) < 1e-14);
    // A perturbed plan has a larger objective.
    auto objective = [&](const Matrix<double>& P) {
      const Vector<double> rr = P.rowwise().sum(), cc = P.colwise().sum().transpose();
      double f = (P.array() * M.array()).sum() + reg * (P.array() * (P.array().log() - 1.0)).sum();
      for (Index i = 0; i < n; ++i) f += reg_m * (rr[i] * std::log(rr[i] / a[i]) - rr[i] + a[i]);
      for (Index j = 0; j < m; ++j) f += reg_m * (cc[j] * std::log(cc[j] / b[j]) - cc[j] + b[j]);
      return f;
    };
    CHECK(r.objective == doctest::Approx(objective(r.plan)).epsilon(1e-12));
    CHECK(objective(r.plan * 1.01) > r.objective);
    Matrix<double> P = r.plan;
    P(0, 0) *= 1.1;
    CHECK(objective(P) > r.objective);
  }
}

TEST_CASE("unbalanced: with a large reg_m the plan approaches balanced Sinkhorn's") {
  const Matrix<double> M = sq_distances(gaussian_points(8, 2, 3), gaussian_points(7, 2, 4));
  const Vector<double> a = random_histogram(8, 5, 1.0), b = random_histogram(7, 6, 1.0);
  gwot::SinkhornOptions so;
  so.tol = 1e-12;
  so.max_iter = 100000;
  const auto bal = gwot::sinkhorn(a, b, M, 0.5, so);
  UnbalancedOptions o;
  o.tol = 1e-12;
  o.max_iter = 1000000;
  const double d1 = max_abs_diff(gwot::sinkhorn_unbalanced(a, b, M, 0.5, 1e2, o).plan, bal.plan);
  const double d2 = max_abs_diff(gwot::sinkhorn_unbalanced(a, b, M, 0.5, 1e4, o).plan, bal.plan);
  CHECK(d2 < d1 / 10);
  CHECK(d2 < 1e-4);
}

TEST_CASE("unbalanced: a kernel that underflows ends with NumericalFailure and a finite plan") {
  Matrix<double> M(2, 2);
  M << 0, 1000, 1000, 0;
  Vector<double> a{{0.5, 0.5}}, b{{0.9, 0.1}};
  M(1, 1) = 1000;  // row 1 has no finite kernel entry at reg = 1
  const auto r = gwot::sinkhorn_unbalanced(a, b, M, 1.0, 1.0);
  CHECK(r.status == gwot::Status::NumericalFailure);
  CHECK(contains(r.message, "numerical failure at iteration 0"));
  CHECK(r.plan.allFinite());
}

TEST_CASE("unbalanced: uniform defaults, float, and invalid input named") {
  const Matrix<double> M = sq_distances(gaussian_points(5, 2, 7), gaussian_points(4, 2, 8));
  const auto r = gwot::sinkhorn_unbalanced(Vector<double>(), Vector<double>(), M, 0.3, 0.7);
  const auto ru = gwot::sinkhorn_unbalanced(Vector<double>::Constant(5, 0.2), Vector<double>::Constant(4, 0.25), M, 0.3, 0.7);
  CHECK(max_abs_diff(r.plan, ru.plan) < 1e-15);
  const auto f = gwot::sinkhorn_unbalanced(Vector<float>(), Vector<float>(), Matrix<float>(M.cast<float>()), 0.3, 0.7);
  CHECK(f.iterations > 0);
  CHECK(max_abs_diff(f.plan, r.plan) < 1e-5);
  CHECK(contains(message_of([&] { gwot::sinkhorn_unbalanced(Vector<double>(), Vector<double>(), M, 0.0, 1.0); }),
                 "sinkhorn_unbalanced: argument 'reg' must be finite and > 0"));
  CHECK(contains(message_of([&] { gwot::sinkhorn_unbalanced(Vector<double>(), Vector<double>(), M, 1.0, INFINITY); }),
                 "argument 'reg_m' must be finite and > 0 (for exact marginals use sinkhorn)"));
  CHECK(contains(message_of([&] { gwot::sinkhorn_unbalanced(Vector<double>::Ones(3), Vector<double>(), M, 1.0, 1.0); }),
                 "argument 'a' has size 3 but the number of rows of M is 5"));
  CHECK(contains(message_of([&] { gwot::sinkhorn_unbalanced(Vector<double>(), -Vector<double>::Ones(4), M, 1.0, 1.0); }),
                 "argument 'b' has a negative entry"));
  Matrix<double> bad = M;
  bad(1, 2) = NAN;
  CHECK(contains(message_of([&] { gwot::sinkhorn_unbalanced(Vector<double>(), Vector<double>(), bad, 1.0, 1.0); }),
                 "argument 'M' has a NaN entry at (1, 2)"));
  UnbalancedOptions o;
  o.max_iter = 0;
  CHECK(contains(message_of([&] { gwot::sinkhorn_unbalanced(Vector<double>(), Vector<double>(), M, 1.0, 1.0, o); }),
                 "max_iter must be >= 1"));
}
