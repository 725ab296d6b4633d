// Tests of pairwise_distances (gwot/distance.hpp): every metric against its formula evaluated
// in long double, the matrix-product path against the direct one, names, and input checks.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "gwot/distance.hpp"
#include "gwot/error.hpp"
#include "test_util.hpp"

using gwot::DistanceOptions;
using gwot::Index;
using gwot::Matrix;
using gwot::Metric;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp's helpers

namespace {

// The metric's textbook formula for one pair of rows, in long double.
long double formula(Metric metric, const Matrix<double>& X, Index i, const Matrix<double>& Y, Index j,
                    double p, const Vector<double>& w) {
  const Index d = X.cols();
  long double s = 0, t = 0, xy = 0, xx = 0, yy = 0, mx = 0, my = 0;
  for (Index k = 0; k < d; ++k) mx += X(i, k), my += Y(j, k);
  mx /= d, my /= d;
  for (Index k = 0; k < d; ++k) {
    const long double x = X(i, k), y = Y(j, k), diff = std::fabs(x - y);
    switch (metric) {
      case Metric::SqEuclidean:
      case Metric::Euclidean: s += diff * diff; break;
      case Metric::Cityblock: s += diff; break;
      case Metric::Chebyshev: s = std::max(s, diff); break;
      case Metric::Minkowski: s += (w.size() ? w[k] : 1.0) * std::pow(diff, (long double)p); break;
      case Metric::Canberra: s += (std::fabs(x) + std::fabs(y)) > 0 ? diff / (std::fabs(x) + std::fabs(y)) : 0; break;
      case Metric::BrayCurtis: s += diff, t += std::fabs(x + y); break;
      case Metric::Hamming: s += x != y; break;
      case Metric::Cosine: xy += x * y, xx += x * x, yy += y * y; break;
      case Metric::Correlation: xy += (x - mx) * (y - my), xx += (x - mx) * (x - mx), yy += (y - my) * (y - my); break;
    }
  }
  switch (metric) {
    case Metric::Euclidean: return std::sqrt(s);
    case Metric::Minkowski: return std::pow(s, 1.0L / p);
    case Metric::BrayCurtis: return s / t;
    case Metric::Hamming: return s / d;
    case Metric::Cosine:
    case Metric::Correlation: return std::clamp(1 - xy / std::sqrt(xx * yy), 0.0L, 2.0L);
    default: return s;
  }
}

double max_rel_error(const Matrix<double>& D, Metric metric, const Matrix<double>& X, const Matrix<double>& Y,
                     double p = 2, const Vector<double>& w = {}) {
  double worst = 0;
  for (Index i = 0; i < X.rows(); ++i)
    for (Index j = 0; j < Y.rows(); ++j) {
      const long double ref = formula(metric, X, i, Y, j, p, w);
      worst = std::max(worst, double(std::fabs(D(i, j) - ref) / std::max(1.0L, std::fabs(ref))));
    }
  return worst;
}

DistanceOptions with_metric(Metric m) {
  DistanceOptions o;
  o.metric = m;
  return o;
}

}  // namespace

TEST_CASE("distance: every metric equals its formula on random points") {
  const Matrix<double> X = gaussian_points(7, 5, 1), Y = gaussian_points(6, 5, 2);
  for (Metric m : {Metric::SqEuclidean, Metric::Euclidean, Metric::Cityblock, Metric::Chebyshev, Metric::Minkowski,
                   Metric::Cosine, Metric::Correlation, Metric::Canberra, Metric::BrayCurtis, Metric::Hamming}) {
    CAPTURE(gwot::to_string(m));
    const Matrix<double> D = gwot::pairwise_distances(X, Y, with_metric(m));
    REQUIRE(D.rows() == 7);
    REQUIRE(D.cols() == 6);
    CHECK(max_rel_error(D, m, X, Y) < 1e-13);
    CHECK(gwot::metric_from_string(gwot::to_string(m)) == m);
  }
}

TEST_CASE("distance: Minkowski's exponent and coordinate weights") {
  const Matrix<double> X = gaussian_points(5, 4, 3), Y = gaussian_points(4, 4, 4);
  DistanceOptions o = with_metric(Metric::Minkowski);
  for (double p : {0.5, 1.0, 3.0}) {
    o.p = p;
    o.w = Vector<double>();
    CHECK(max_rel_error(gwot::pairwise_distances(X, Y, o), Metric::Minkowski, X, Y, p) < 1e-13);
    o.w = Vector<double>{{0.5, 0.0, 2.0, 1.0}};
    CHECK(max_rel_error(gwot::pairwise_distances(X, Y, o), Metric::Minkowski, X, Y, p, o.w) < 1e-13);
  }
  // p = 1 is the city block distance, p = 2 the Euclidean one.
  o.w = Vector<double>();
  o.p = 1;
  CHECK(max_abs_diff(gwot::pairwise_distances(X, Y, o), gwot::pairwise_distances(X, Y, with_metric(Metric::Cityblock))) < 1e-14);
  o.p = 2;
  CHECK(max_abs_diff(gwot::pairwise_distances(X, Y, o), gwot::pairwise_distances(X, Y, with_metric(Metric::Euclidean))) < 1e-14);
}

TEST_CASE("distance: with many coordinates the Euclidean distances go through a product, as POT") {
  const Matrix<double> X = gaussian_points(30, 60, 5), Y = gaussian_points(20, 60, 6);
  const Matrix<double> D = gwot::pairwise_distances(X, Y);
  CHECK(max_abs_diff(D, sq_distances(X, Y)) < 1e-11);
  CHECK(max_rel_error(gwot::pairwise_distances(X, Y, with_metric(Metric::Euclidean)), Metric::Euclidean, X, Y) < 1e-12);
  // A point against itself: clipped at 0, never negative.
  const Matrix<double> S = gwot::pairwise_distances(X, X);
  CHECK(S.minCoeff() >= 0.0);
  CHECK(S.diagonal().maxCoeff() < 1e-11);
  // float inputs: the same distances rounded to float.
  const Matrix<float> Df = gwot::pairwise_distances(Matrix<float>(X.cast<float>()), Matrix<float>(Y.cast<float>()));
  CHECK(max_abs_diff(Df, D) < 1e-4 * D.maxCoeff());
}

TEST_CASE("distance: zero and constant rows, and sums of zero, are named, not NaN") {
  Matrix<double> X = gaussian_points(3, 4, 7), Y = gaussian_points(2, 4, 8);
  X.row(1).setZero();
  CHECK(contains(message_of([&] { gwot::pairwise_distances(X, Y, with_metric(Metric::Cosine)); }),
                 "argument 'X1' row 1 is zero: its cosine distance is undefined"));
  Y.row(1).setConstant(2.5);
  CHECK(contains(message_of([&] { gwot::pairwise_distances(Y, X, with_metric(Metric::Correlation)); }),
                 "argument 'X1' row 1 is constant"));
  Matrix<double> A(1, 2), B(1, 2);
  A << 1, -2;
  B << -1, 2;
  CHECK(contains(message_of([&] { gwot::pairwise_distances(A, B, with_metric(Metric::BrayCurtis)); }),
                 "row 0 and X2 row 0 sum to zero in every coordinate"));
  // Canberra counts a 0/0 term as 0.
  A << 0, 1;
  B << 0, 3;
  CHECK(gwot::pairwise_distances(A, B, with_metric(Metric::Canberra))(0, 0) == doctest::Approx(0.5));
}

TEST_CASE("distance: invalid input and options are named") {
  const Matrix<double> X = gaussian_points(3, 2, 9), Y3 = gaussian_points(2, 3, 10);
  CHECK(contains(message_of([&] { gwot::pairwise_distances(X, Y3); }), "argument 'X2' has 3 columns, X1 has 2"));
  Matrix<double> bad = X;
  bad(2, 1) = std::nan("");
  CHECK(contains(message_of([&] { gwot::pairwise_distances(X, bad); }), "argument 'X2' has a NaN entry at (2, 1)"));
  CHECK(contains(message_of([&] { gwot::pairwise_distances(Matrix<double>(2, 0), Matrix<double>(2, 0)); }), "has no columns"));
  DistanceOptions o = with_metric(Metric::Cityblock);
  o.w = Vector<double>::Ones(2);
  CHECK(contains(message_of([&] { gwot::pairwise_distances(X, X, o); }), "used by metric 'minkowski' only"));
  o.metric = Metric::Minkowski;
  o.w = Vector<double>::Ones(3);
  CHECK(contains(message_of([&] { gwot::pairwise_distances(X, X, o); }), "argument 'w' has 3 entries for 2 coordinates"));
  o.w = Vector<double>{{1.0, -1.0}};
  CHECK(contains(message_of([&] { gwot::pairwise_distances(X, X, o); }), "w[1] must be finite and >= 0"));
  o.w = Vector<double>();
  o.p = 0;
  CHECK(contains(message_of([&] { gwot::pairwise_distances(X, X, o); }), "p must be finite and > 0"));
  CHECK(contains(message_of([] { gwot::metric_from_string("seuclid"); }),
                 "unknown metric 'seuclid' (known: sqeuclidean, euclidean, cityblock"));
  // No points is not an error: an empty matrix of the right shape.
  CHECK(gwot::pairwise_distances(Matrix<double>(0, 2), X).rows() == 0);
}
