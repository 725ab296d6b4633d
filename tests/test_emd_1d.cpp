// Tests of exact OT on the line (gwot/emd_1d.hpp): the monotone coupling (and emd2_1d, its
// cost alone) against the network simplex on the same cost matrix, wasserstein_1d against emd_1d and against the integral of
// |F_u - F_v| (W_1), float inputs, and input checks.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "gwot/emd.hpp"
#include "gwot/emd_1d.hpp"
#include "gwot/error.hpp"
#include "test_util.hpp"

using gwot::Emd1dOptions;
using gwot::Index;
using gwot::Matrix;
using gwot::Metric;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp's helpers

namespace {

const Vector<double> kUniform1d;  // empty: uniform weights

Vector<double> random_values(Index n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, scale);
  Vector<double> x(n);
  for (Index i = 0; i < n; ++i) x[i] = N(rng);
  return x;
}

Matrix<double> line_cost(const Vector<double>& x, const Vector<double>& y, Metric metric, double p) {
  Matrix<double> M(x.size(), y.size());
  for (Index i = 0; i < x.size(); ++i)
    for (Index j = 0; j < y.size(); ++j) {
      const double d = std::abs(x[i] - y[j]);
      M(i, j) = metric == Metric::SqEuclidean ? d * d : metric == Metric::Minkowski ? std::pow(d, p) : d;
    }
  return M;
}

// W_1 as the integral of |F_u(t) - F_v(t)| over the line: an independent formula.
double w1_by_cdfs(const Vector<double>& u, const Vector<double>& uw, const Vector<double>& v, const Vector<double>& vw) {
  std::vector<double> t(u.data(), u.data() + u.size());
  t.insert(t.end(), v.data(), v.data() + v.size());
  std::sort(t.begin(), t.end());
  double total = 0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    double Fu = 0, Fv = 0;
    for (Index i = 0; i < u.size(); ++i) Fu += u[i] <= t[k] ? uw[i] : 0;
    for (Index j = 0; j < v.size(); ++j) Fv += v[j] <= t[k] ? vw[j] : 0;
    total += std::abs(Fu - Fv) * (t[k + 1] - t[k]);
  }
  return total;
}

}  // namespace

TEST_CASE("emd_1d: the monotone coupling is optimal, as the network simplex finds") {
  for (unsigned seed = 0; seed < 12; ++seed) {
    const Index n = 3 + seed % 5, m = 2 + (seed * 7) % 9;
    const Vector<double> x = random_values(n, seed), y = random_values(m, seed + 100, 1.5);
    const Vector<double> a = random_histogram(n, seed + 200), b = random_histogram(m, seed + 300);
    for (const auto& cfg : {std::pair{Metric::SqEuclidean, 1.0}, std::pair{Metric::Euclidean, 1.0},
                            std::pair{Metric::Minkowski, 1.5}, std::pair{Metric::Minkowski, 3.0}}) {
      const Metric metric = cfg.first;  // not structured bindings: CAPTURE is a lambda (clang 14)
      const double p = cfg.second;
      CAPTURE(seed);
      CAPTURE(gwot::to_string(metric));
      Emd1dOptions o;
      o.metric = metric;
      o.p = p;
      const auto r = gwot::emd_1d(x, y, a, b, o);
      const Matrix<double> M = line_cost(x, y, metric, p);
      const auto ref = gwot::emd(a, b, M);
      CHECK(r.status == gwot::Status::Optimal);
      CHECK(r.cost == doctest::Approx(ref.cost).epsilon(1e-12));
      CHECK(gwot::emd2_1d(x, y, a, b, o) == r.cost);  // the same sweep without the plan
      CHECK((r.plan.cwiseProduct(M)).sum() == doctest::Approx(r.cost).epsilon(1e-12));
      CHECK(max_abs_diff(r.plan.rowwise().sum(), a) < 1e-15);
      CHECK(max_abs_diff(r.plan.colwise().sum().transpose(), b) < 1e-14);
      CHECK(r.plan.minCoeff() >= 0.0);
      CHECK(Index(r.flow.size()) <= n + m - 1);
    }
  }
}

TEST_CASE("emd_1d: uniform weights, the sparse flow alone, ties kept in input order, float") {
  const Vector<double> x{{2.0, 0.0, 1.0}}, y{{1.5, 0.5}};
  Emd1dOptions o;
  o.dense_plan = false;
  const auto r = gwot::emd_1d(x, y, kUniform1d, kUniform1d, o);
  CHECK(r.plan.size() == 0);
  // Sorted: 0 (index 1), 1 (index 2), 2 (index 0) against 0.5 (index 1), 1.5 (index 0).
  REQUIRE(r.flow.size() == 4);
  CHECK(r.flow[0].i == 1);
  CHECK(r.flow[0].j == 1);
  CHECK(r.flow[3].i == 0);
  CHECK(r.flow[3].j == 0);
  CHECK(r.cost == doctest::Approx(0.25));
  // Equal coordinates: the first in input order is served first.
  const Vector<double> tied{{1.0, 1.0}}, one{{0.0}};
  const auto t = gwot::emd_1d(tied, one, Vector<double>{{0.3, 0.7}}, Vector<double>{{1.0}});
  CHECK(t.flow[0].i == 0);
  CHECK(t.cost == doctest::Approx(1.0));
  const auto f = gwot::emd_1d(Vector<float>(x.cast<float>()), Vector<float>(y.cast<float>()), Vector<float>(),
                              Vector<float>());
  CHECK(f.cost == doctest::Approx(0.25).epsilon(1e-6));
  CHECK(f.plan.sum() == doctest::Approx(1.0f));
}

TEST_CASE("wasserstein_1d: W_p^p as emd_1d's Minkowski cost, and W_1 as the integral of |F_u - F_v|") {
  for (unsigned seed = 0; seed < 10; ++seed) {
    const Index n = 1 + seed % 6, m = 2 + (seed * 5) % 7;
    const Vector<double> u = random_values(n, seed + 10), v = random_values(m, seed + 20, 2.0);
    const Vector<double> uw = random_histogram(n, seed + 30), vw = random_histogram(m, seed + 40);
    CAPTURE(seed);
    for (double p : {1.0, 2.0, 2.5}) {
      Emd1dOptions o;
      o.metric = Metric::Minkowski;
      o.p = p;
      CHECK(gwot::wasserstein_1d(u, v, uw, vw, p) == doctest::Approx(gwot::emd_1d(u, v, uw, vw, o).cost).epsilon(1e-12));
    }
    CHECK(gwot::wasserstein_1d(u, v, uw, vw, 1.0) == doctest::Approx(w1_by_cdfs(u, uw, v, vw)).epsilon(1e-12));
  }
  // Sorted input with require_sort = false gives the same; unsorted input is refused.
  Vector<double> u{{0.0, 1.0, 3.0}}, v{{0.5, 2.0}};
  CHECK(gwot::wasserstein_1d(u, v, kUniform1d, kUniform1d, 2.0, false) ==
        doctest::Approx(gwot::wasserstein_1d(u, v, kUniform1d, kUniform1d, 2.0, true)));
  u[0] = 5.0;
  CHECK(contains(message_of([&] { gwot::wasserstein_1d(u, v, kUniform1d, kUniform1d, 1.0, false); }),
                 "argument 'u_values' is not sorted (entry 1 is smaller than entry 0)"));
}

TEST_CASE("emd_1d, wasserstein_1d: invalid input and options are named") {
  const Vector<double> x{{0.0, 1.0}}, y{{0.5, 2.0, 3.0}};
  CHECK(contains(message_of([&] { gwot::emd_1d(x, y, Vector<double>{{0.5, 0.5}}, Vector<double>{{1.0, 1.0, 1.0}}); }),
                 "emd_1d: arguments 'a' and 'b' have different total mass"));
  CHECK(contains(message_of([&] { gwot::emd_1d(x, y, Vector<double>{{1.0}}, kUniform1d); }),
                 "argument 'a' has size 1 but the length of x_a is 2"));
  CHECK(contains(message_of([&] { gwot::emd_1d(Vector<double>(), y, kUniform1d, kUniform1d); }),
                 "argument 'x_a' has no points"));
  Vector<double> bad = y;
  bad[1] = INFINITY;
  CHECK(contains(message_of([&] { gwot::emd_1d(x, bad, kUniform1d, kUniform1d); }), "argument 'x_b' has an infinite entry at index 1"));
  Emd1dOptions o;
  o.metric = Metric::Cosine;
  CHECK(contains(message_of([&] { gwot::emd_1d(x, y, kUniform1d, kUniform1d, o); }), "metric 'cosine' has no meaning on the line"));
  o.metric = Metric::Minkowski;
  o.p = 0.5;
  CHECK(contains(message_of([&] { gwot::emd_1d(x, y, kUniform1d, kUniform1d, o); }), "p must be finite and >= 1"));
  CHECK(contains(message_of([&] { gwot::wasserstein_1d(x, y, kUniform1d, kUniform1d, 0.0); }), "argument 'p' must be finite and >= 1"));
  CHECK(contains(message_of([&] { gwot::wasserstein_1d(x, y, Vector<double>{{-1.0, 2.0}}, kUniform1d); }),
                 "argument 'u_weights' has a negative entry"));
}
