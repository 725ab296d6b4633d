// Tests of gwot/semirelaxed_gromov.hpp: srGW against a brute-force grid on tiny problems and a
// four-index sum of its objective, the sparse and dense forms alike, asymmetric structures,
// graph partitioning of stochastic block models, NMI and modularity against hand values.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "gwot/error.hpp"
#include "gwot/graph.hpp"
#include "gwot/semirelaxed_gromov.hpp"
#include "test_util.hpp"

using gwot::Index;
using gwot::Matrix;
using gwot::Vector;
using namespace gwot::testing;
using Sp = gwot::SparseMatrix<double>;

namespace {

// sum_ijkl (C1_ik - C2_jl)^2 T_ij T_kl, term by term.
double four_index_value(const Matrix<double>& C1, const Matrix<double>& C2, const Matrix<double>& T) {
  double s = 0;
  for (Index i = 0; i < T.rows(); ++i)
    for (Index j = 0; j < T.cols(); ++j)
      for (Index k = 0; k < T.rows(); ++k)
        for (Index l = 0; l < T.cols(); ++l) {
          const double d = C1(i, k) - C2(j, l);
          s += d * d * T(i, j) * T(k, l);
        }
  return s;
}

Matrix<double> random_matrix(Index n, Index m, std::uint64_t seed, bool symmetric) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Matrix<double> C(n, m);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) C(i, j) = u(rng);
  if (symmetric) C = Matrix<double>(0.5 * (C + C.transpose()));
  return C;
}

}  // namespace

TEST_CASE("srGW on 2 x 2 problems reaches the minimum of a fine grid over the feasible plans") {
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    CAPTURE(seed);
    const Matrix<double> C1 = random_matrix(2, 2, seed, true), C2 = random_matrix(2, 2, seed + 10, true);
    Vector<double> p(2);
    p << 0.4, 0.6;
    // T = [p0 a, p0 (1 - a); p1 b, p1 (1 - b)], a, b in [0, 1].
    double grid_min = 1e300;
    const int steps = 400;
    for (int ia = 0; ia <= steps; ++ia)
      for (int ib = 0; ib <= steps; ++ib) {
        const double a = double(ia) / steps, b = double(ib) / steps;
        Matrix<double> T(2, 2);
        T << p(0) * a, p(0) * (1 - a), p(1) * b, p(1) * (1 - b);
        grid_min = std::min(grid_min, four_index_value(C1, C2, T));
      }
    // The problem is not convex: the best of a few starts.
    double best = 1e300;
    for (const double a : {0.1, 0.5, 0.9})
      for (const double b : {0.1, 0.5, 0.9}) {
        Matrix<double> G0(2, 2);
        G0 << p(0) * a, p(0) * (1 - a), p(1) * b, p(1) * (1 - b);
        const auto r = gwot::semirelaxed_gromov_wasserstein(C1, C2, p, {}, G0);
        CHECK(r.converged());
        CHECK(r.value == doctest::Approx(four_index_value(C1, C2, r.plan)).epsilon(1e-12));
        best = std::min(best, r.value);
      }
    CHECK(best <= grid_min + 1e-12);
    CHECK(best >= grid_min - 1e-4);  // the grid's resolution
  }
}

TEST_CASE("srGW: value, marginals and stationarity on random problems; sparse C1 as dense") {
  for (const bool symmetric : {true, false}) {
    CAPTURE(symmetric);
    const Matrix<double> C1 = random_matrix(7, 7, 5, symmetric), C2 = random_matrix(4, 4, 6, symmetric);
    const Vector<double> p = Vector<double>::LinSpaced(7, 1.0, 2.0) / Vector<double>::LinSpaced(7, 1.0, 2.0).sum();
    gwot::SemiRelaxedGromovOptions o;
    o.record_history = true;
    const auto r = gwot::semirelaxed_gromov_wasserstein(C1, C2, p, o);
    CHECK(r.converged());
    CHECK(r.value == doctest::Approx(four_index_value(C1, C2, r.plan)).epsilon(1e-10));
    CHECK((r.plan.rowwise().sum() - p).cwiseAbs().maxCoeff() < 1e-14);
    CHECK((r.plan.colwise().sum().transpose() - r.q).cwiseAbs().maxCoeff() < 1e-14);
    CHECK(r.plan.minCoeff() >= 0.0);
    // The start (p 1^T / m) is worse, and the objective never rises.
    const Matrix<double> start = p * Vector<double>::Constant(4, 0.25).transpose();
    CHECK(r.value < four_index_value(C1, C2, start));
    for (std::size_t k = 1; k < r.history.size(); ++k) CHECK(r.history[k] <= r.history[k - 1] + 1e-15);
    CHECK(r.frank_wolfe_gap >= 0.0);
    CHECK(r.frank_wolfe_gap < 1e-6);
    // The same problem with C1 given sparse.
    const Sp S = C1.sparseView();
    const auto rs = gwot::semirelaxed_gromov_wasserstein(S, C2, p, o);
    CHECK(rs.iterations == r.iterations);
    CHECK(rs.value == doctest::Approx(r.value).epsilon(1e-12));
    CHECK((rs.plan - r.plan).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("srGW of a space against itself from the identity plan is 0; bad inputs are named") {
  const Matrix<double> C = random_matrix(5, 5, 9, true);
  const Vector<double> p = Vector<double>::Constant(5, 0.2);
  const Matrix<double> diag = Matrix<double>(p.asDiagonal());
  const auto r = gwot::semirelaxed_gromov_wasserstein(C, C, p, {}, diag);
  CHECK(r.value == doctest::Approx(0.0).epsilon(1e-15));
  CHECK(r.converged());
  CHECK(contains(message_of([&] { (void)gwot::semirelaxed_gromov_wasserstein(Matrix<double>(2, 3), C); }),
                 "C1"));
  CHECK(contains(message_of([&] { (void)gwot::semirelaxed_gromov_wasserstein(C, Matrix<double>(2, 3)); }),
                 "C2"));
  CHECK(contains(message_of([&] { (void)gwot::semirelaxed_gromov_wasserstein(C, C, Vector<double>::Ones(4)); }),
                 "'p'"));
  Matrix<double> bad = diag;
  bad(0, 0) = 0.5;
  CHECK(contains(message_of([&] { (void)gwot::semirelaxed_gromov_wasserstein(C, C, p, {}, bad); }),
                 "row 0 sums to"));
  gwot::SemiRelaxedGromovOptions o;
  o.max_iter = 0;
  CHECK(contains(message_of([&] { (void)gwot::semirelaxed_gromov_wasserstein(C, C, p, o); }), "max_iter"));
}

TEST_CASE("partition_graph recovers the planted blocks of a stochastic block model") {
  const Index n = 120, K = 3;
  const Sp A = gwot::stochastic_block_model(n, K, 0.3, 0.02, 11);
  std::vector<Index> planted(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) planted[std::size_t(i)] = i / (n / K);
  gwot::GraphPartitionOptions o;
  o.seed = 3;
  o.restarts = 3;
  o.srgw.tol_rel = 1e-7;
  const gwot::GraphPartition part = gwot::partition_graph(A, K, o);
  MESSAGE("srGW partition: " << part.parts << " parts, NMI " << gwot::normalized_mutual_information(part.labels, planted)
                             << ", modularity " << gwot::modularity(A, part.labels) << " (planted "
                             << gwot::modularity(A, planted) << "), " << part.iterations << " iterations");
  CHECK(part.parts == K);
  CHECK(gwot::normalized_mutual_information(part.labels, planted) >= 0.95);
  CHECK(gwot::modularity(A, part.labels) >= gwot::modularity(A, planted) - 0.01);
  CHECK(contains(message_of([&] { (void)gwot::partition_graph(A, 0); }), "K"));
}

TEST_CASE("normalized_mutual_information and modularity against hand-computed values") {
  using V = std::vector<Index>;
  CHECK(gwot::normalized_mutual_information(V{0, 0, 1, 1, 2}, V{5, 5, 3, 3, 9}) == doctest::Approx(1.0));
  CHECK(gwot::normalized_mutual_information(V{0, 0, 1, 1}, V{0, 1, 0, 1}) == doctest::Approx(0.0));
  CHECK(gwot::normalized_mutual_information(V{0, 0, 0}, V{1, 1, 1}) == 1.0);
  // 2 I / (H(a) + H(b)) computed in Python with math.log.
  CHECK(gwot::normalized_mutual_information(V{0, 0, 1, 1, 2, 2, 2}, V{0, 0, 0, 1, 1, 2, 2}) ==
        doctest::Approx(0.5636355530993448).epsilon(1e-12));
  CHECK(contains(message_of([] { (void)gwot::normalized_mutual_information(V{0}, V{0, 1}); }), "'b'"));

  // Two triangles {0,1,2}, {3,4,5} joined by the edge 2-3, stored once: m = 7, each part has 3
  // inner edges and degree sum 7, Q = 2 (3/7 - (7/14)^2).
  Sp A(6, 6);
  for (auto [a, b] : std::vector<std::pair<Index, Index>>{{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}, {2, 3}})
    A.insert(a, b) = 1.0;
  A.makeCompressed();
  CHECK(gwot::modularity(A, V{0, 0, 0, 1, 1, 1}) == doctest::Approx(2.0 * (3.0 / 7.0 - 0.25)).epsilon(1e-14));
  CHECK(gwot::modularity(A, V{0, 0, 0, 0, 0, 0}) == doctest::Approx(0.0).scale(1.0));
  CHECK(contains(message_of([&] { (void)gwot::modularity(A, V{0}); }), "labels"));
  CHECK(contains(message_of([] { (void)gwot::modularity(Sp(3, 3), V{0, 1, 2}); }), "no edges"));
}
