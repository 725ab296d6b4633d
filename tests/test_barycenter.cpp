// Tests of the entropic Wasserstein barycenter (gwot/barycenter.hpp): the first-order
// optimality condition sum_l w_l f_l = constant, with f_l the Sinkhorn potentials of
// W_reg(b, a_l) computed independently; the weights' effect; float; input checks.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "gwot/barycenter.hpp"
#include "gwot/error.hpp"
#include "gwot/sinkhorn.hpp"
#include "test_util.hpp"

using gwot::BarycenterOptions;
using gwot::Index;
using gwot::Matrix;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp's helpers

namespace {

// k histograms on n points of the line: bumps at different places, each of mass 1.
Matrix<double> bump_histograms(Index n, Index k, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Matrix<double> A(n, k);
  for (Index l = 0; l < k; ++l) {
    const double centre = U(rng), width = 0.05 + 0.1 * U(rng);
    for (Index i = 0; i < n; ++i) {
      const double x = double(i) / double(n - 1);
      A(i, l) = std::exp(-(x - centre) * (x - centre) / (2 * width * width)) + 1e-3;
    }
    A.col(l) /= A.col(l).sum();
  }
  return A;
}

Matrix<double> line_cost(Index n) {
  Matrix<double> M(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) M(i, j) = std::pow(double(i - j) / double(n - 1), 2);
  return M;
}

// max_i - min_i of sum_l w_l f_l, f_l the potentials of sinkhorn(b, a_l).
double potential_spread(const Vector<double>& b, const Matrix<double>& A, const Matrix<double>& M, double reg,
                        const Vector<double>& w) {
  gwot::SinkhornOptions so;
  so.method = gwot::SinkhornMethod::Log;
  so.tol = 1e-14;
  so.max_iter = 100000;
  Vector<double> phi = Vector<double>::Zero(b.size());
  for (Index l = 0; l < A.cols(); ++l) {
    const auto s = gwot::sinkhorn(b, Vector<double>(A.col(l)), M, reg, so);
    REQUIRE(s.converged());
    phi += w[l] * s.f;
  }
  return phi.maxCoeff() - phi.minCoeff();
}

}  // namespace

TEST_CASE("barycenter: the weighted sum of the potentials is constant (first-order optimality)") {
  const Index n = 40;
  const Matrix<double> A = bump_histograms(n, 3, 1), M = line_cost(n);
  BarycenterOptions o;
  o.tol = 1e-12;
  o.max_iter = 200000;
  for (const Vector<double>& w : {Vector<double>(), Vector<double>{{0.2, 0.5, 0.3}}}) {
    const Vector<double> ww = w.size() ? w : Vector<double>::Constant(3, 1.0 / 3);
    const auto r = gwot::barycenter(A, M, 0.01, w, o);
    REQUIRE(r.converged());
    CHECK(r.barycenter.minCoeff() > 0);
    CHECK(r.barycenter.sum() == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(potential_spread(r.barycenter / r.barycenter.sum(), A, M, 0.01, ww) < 1e-6);
    // POT 0.8.2's start: the same for uniform weights, not optimal for the others.
    BarycenterOptions pot = o;
    pot.pot_start = true;
    const auto rp = gwot::barycenter(A, M, 0.01, w, pot);
    REQUIRE(rp.converged());
    const double spread_pot = potential_spread(rp.barycenter / rp.barycenter.sum(), A, M, 0.01, ww);
    if (w.size() == 0) {
      CHECK(max_abs_diff(rp.barycenter, r.barycenter) < 1e-12);
    } else {
      CHECK(spread_pot > 1e-3);
    }
    // A barycenter from the first iterates is not optimal: the certificate can fail.
    BarycenterOptions early;
    early.max_iter = 2;
    const auto e = gwot::barycenter(A, M, 0.01, w, early);
    CHECK(potential_spread(e.barycenter / e.barycenter.sum(), A, M, 0.01, ww) > 1e-3);
  }
}

TEST_CASE("barycenter: weights move it toward the heavier histogram; float") {
  const Index n = 30;
  const Matrix<double> A = bump_histograms(n, 2, 4), M = line_cost(n);
  Vector<double> grid(n);
  for (Index i = 0; i < n; ++i) grid[i] = double(i);
  const auto mean_of = [&](const Vector<double>& h) { return grid.dot(h) / h.sum(); };
  const double m0 = mean_of(A.col(0)), m1 = mean_of(A.col(1));
  const double near0 = mean_of(gwot::barycenter(A, M, 0.01, Vector<double>{{0.9, 0.1}}).barycenter);
  const double near1 = mean_of(gwot::barycenter(A, M, 0.01, Vector<double>{{0.1, 0.9}}).barycenter);
  CHECK(std::abs(near0 - m0) < std::abs(near0 - m1));
  CHECK(std::abs(near1 - m1) < std::abs(near1 - m0));
  const auto d = gwot::barycenter(A, M, 0.05, Vector<double>());
  const auto f = gwot::barycenter(Matrix<float>(A.cast<float>()), Matrix<float>(M.cast<float>()), 0.05, Vector<float>());
  CHECK(max_abs_diff(f.barycenter, d.barycenter) < 1e-4);
}

TEST_CASE("barycenter: invalid input named") {
  const Matrix<double> A = bump_histograms(5, 2, 7), M = line_cost(5);
  CHECK(contains(message_of([&] { gwot::barycenter(A, line_cost(4), 0.1, Vector<double>()); }),
                 "barycenter: argument 'M' is 4 x 4 but A has 5 rows"));
  Matrix<double> B = A;
  B(0, 1) += 0.5;
  CHECK(contains(message_of([&] { gwot::barycenter(B, M, 0.1, Vector<double>()); }), "argument 'A' column 1 sums to 1.5"));
  CHECK(contains(message_of([&] { gwot::barycenter(A, M, 0.0, Vector<double>()); }), "argument 'reg' must be finite and > 0"));
  CHECK(contains(message_of([&] { gwot::barycenter(A, M, 0.1, Vector<double>{{0.5, 0.6}}); }), "argument 'weights' sums to 1.1"));
  CHECK(contains(message_of([&] { gwot::barycenter(A, M, 0.1, Vector<double>{{1.0}}); }),
                 "argument 'weights' has size 1 but the number of columns of A is 2"));
  BarycenterOptions o;
  o.max_iter = 0;
  CHECK(contains(message_of([&] { gwot::barycenter(A, M, 0.1, Vector<double>(), o); }), "max_iter must be >= 1"));
}
