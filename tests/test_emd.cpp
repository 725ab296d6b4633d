// Tests of exact OT (gwot/emd.hpp): POT's emd cases, optimality certificates on random and
// degenerate problems, an independent min-cost-flow reference, input checks, the pivot
// budget, float inputs and warm starts.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "gwot/assignment.hpp"
#include "gwot/emd.hpp"
#include "gwot/error.hpp"
#include "test_util.hpp"

using gwot::EmdOptions;
using gwot::Index;
using gwot::Matrix;
using gwot::Status;
using gwot::Vector;
using namespace gwot::testing;  // test_util.hpp's helpers

namespace {

const Vector<double> kUniform;  // empty: uniform weights
const Vector<float> kUniformF;

// Full optimality certificate of an EMD result: a feasible plan (non-negative, marginals a and
// b), feasible duals (u_i + v_j <= M_ij), complementary slackness on the support and equal
// primal and dual objectives. Together these prove the plan optimal.
template <class S>
void check_certificate(const Vector<double>& a, const Vector<double>& b, const Matrix<double>& M,
                       const gwot::EmdResult<S>& r, double tol) {
  const Index n = M.rows(), m = M.cols();
  REQUIRE(r.plan.rows() == n);
  REQUIRE(r.plan.cols() == m);
  REQUIRE(r.u.size() == n);
  REQUIRE(r.v.size() == m);
  const Matrix<double> T = r.plan.template cast<double>();
  CHECK(T.minCoeff() >= 0.0);
  const double mass = a.sum();
  CHECK(max_abs_diff(T.rowwise().sum(), a) <= tol * mass);
  CHECK(max_abs_diff(T.colwise().sum().transpose(), b) <= tol * mass);
  const Vector<double> u = r.u.template cast<double>(), v = r.v.template cast<double>();
  const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
  double worst_slack = 0.0, worst_cs = 0.0;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      const double red = M(i, j) - u[i] - v[j];
      worst_slack = std::min(worst_slack, red);
      if (T(i, j) > 0) worst_cs = std::max(worst_cs, std::abs(red));
    }
  CHECK(worst_slack >= -tol * scale);
  CHECK(worst_cs <= tol * scale);
  const double primal = (T.array() * M.array()).sum();
  CHECK(std::abs(primal - r.cost) <= tol * scale * mass);
  CHECK(std::abs(a.dot(u) + b.dot(v) - r.cost) <= tol * scale * mass);
  // The sparse flow lists exactly the non-zero entries of the dense plan.
  Index nnz = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) nnz += T(i, j) > 0;
  CHECK(Index(r.flow.size()) == nnz);
  CHECK(Index(r.flow.size()) <= n + m - 1);
  for (const auto& e : r.flow) CHECK(double(e.mass) == T(e.i, e.j));
}

// Exact cost of the monotone (north-west corner) coupling of two 1-D histograms on sorted
// supports; optimal for any convex function of the displacement.
double monotone_cost(const Vector<double>& a, const Vector<double>& b, const Matrix<double>& M) {
  Index i = 0, j = 0;
  double ra = a[0], rb = b[0], cost = 0.0;
  while (i < a.size() && j < b.size()) {
    const double f = std::min(ra, rb);
    cost += f * M(i, j);
    ra -= f;
    rb -= f;
    if (ra <= rb) {
      if (++i < a.size()) ra = a[i];
    } else {
      if (++j < b.size()) rb = b[j];
    }
  }
  return cost;
}

// emd of a 1-D problem with a convex cost: optimal, at the monotone coupling's cost (to rel).
void check_monotone(const Vector<double>& a, const Vector<double>& b, const Matrix<double>& M, double rel) {
  const auto r = gwot::emd(a, b, M);
  REQUIRE(r.optimal());
  CHECK(r.cost == doctest::Approx(monotone_cost(a, b, M)).epsilon(rel));
  check_certificate(a, b, M, r, 1e-9);
}

Vector<double> gauss_hist(Index n, double mean, double sd) {
  Vector<double> h(n);
  for (Index i = 0; i < n; ++i) h[i] = std::exp(-0.5 * std::pow((double(i) - mean) / sd, 2));
  return h / h.sum();
}

// Independent reference: min-cost flow by successive shortest paths (Bellman-Ford on the
// residual graph, one unit at a time) for integer masses; returns the optimal total cost.
double ssp_reference(const std::vector<int>& a, const std::vector<int>& b, const Matrix<double>& M) {
  const int n = int(a.size()), m = int(b.size());
  std::vector<std::vector<int>> flow(size_t(n), std::vector<int>(size_t(m), 0));
  std::vector<int> ra = a, rb = b;
  int units = std::accumulate(a.begin(), a.end(), 0);
  const double unreached = std::numeric_limits<double>::infinity();
  double cost = 0.0;
  while (units-- > 0) {
    // nodes: sources 0..n-1, sinks n..n+m-1; distances from the super source (sources with
    // remaining supply start at 0).
    std::vector<double> d(size_t(n + m), unreached);
    std::vector<int> pred(size_t(n + m), -1);
    for (int i = 0; i < n; ++i)
      if (ra[size_t(i)] > 0) d[size_t(i)] = 0.0;
    for (int it = 0; it < n + m; ++it) {
      bool changed = false;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j) {
          if (d[size_t(i)] + M(i, j) < d[size_t(n + j)] - 1e-12) {
            d[size_t(n + j)] = d[size_t(i)] + M(i, j);
            pred[size_t(n + j)] = i;
            changed = true;
          }
          if (flow[size_t(i)][size_t(j)] > 0 && d[size_t(n + j)] - M(i, j) < d[size_t(i)] - 1e-12) {
            d[size_t(i)] = d[size_t(n + j)] - M(i, j);
            pred[size_t(i)] = n + j;
            changed = true;
          }
        }
      if (!changed) break;
    }
    int best = -1;
    for (int j = 0; j < m; ++j)
      if (rb[size_t(j)] > 0 && (best < 0 || d[size_t(n + j)] < d[size_t(n + best)])) best = j;
    REQUIRE(best >= 0);
    cost += d[size_t(n + best)];
    --rb[size_t(best)];
    int x = n + best;
    while (true) {
      const int p = pred[size_t(x)];
      if (x >= n) {
        if (p < 0) break;
        ++flow[size_t(p)][size_t(x - n)];
      } else {
        if (p < 0) break;
        --flow[size_t(x)][size_t(p - n)];
      }
      x = p;
    }
    --ra[size_t(x)];
  }
  return cost;
}

}  // namespace

TEST_CASE("emd: self transport gives the scaled identity at zero cost") {
  const Matrix<double> x = gaussian_points(100, 2, 11);
  const Matrix<double> M = sq_distances(x, x);
  const auto r = gwot::emd(kUniform, kUniform, M);
  REQUIRE(r.optimal());
  CHECK(std::abs(r.cost) < 1e-14);
  CHECK(max_abs_diff(r.plan, Matrix<double>(Matrix<double>::Identity(100, 100) / 100.0)) < 1e-15);
  CHECK(r.flow.size() == 100);
  check_certificate(Vector<double>::Constant(100, 0.01), Vector<double>::Constant(100, 0.01), M, r, 1e-10);
}

TEST_CASE("emd: 1-D Gaussian histograms match the monotone coupling") {
  SUBCASE("POT test_emd_emd2 histograms (n = 100)") {
    const Index n = 100;
    Matrix<double> M(n, n);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) M(i, j) = double((i - j) * (i - j));
    M /= M.maxCoeff();
    check_monotone(gauss_hist(n, 20, 5), gauss_hist(n, 60, 10), M, 1e-10);
  }
  SUBCASE("rectangular, 500 x 600 bins") {
    const Index n = 500, m = 600;
    Matrix<double> M(n, m);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < m; ++j) M(i, j) = std::pow(double(i) / n - double(j) / m, 2);
    check_monotone(gauss_hist(n, 300, 40), gauss_hist(m, 400, 60), M, 1e-9);
  }
}

TEST_CASE("emd: optimality certificate on random and degenerate problems") {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Index n = 1 + Index(rng() % (trial < 300 ? 14 : 60)), m = 1 + Index(rng() % (trial < 300 ? 14 : 60));
    const int kind = trial % 4;
    Matrix<double> M(n, m);
    Vector<double> a(n), b(m);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < m; ++j)
        M(i, j) = kind == 0 ? U(rng) : double(rng() % 4);  // kinds 1..3: integer costs with ties
    if (kind == 2) {
      // equal partial sums everywhere: uniform weights on both sides with n == m multiples
      a.setConstant(1.0);
      b.setConstant(double(n) / double(m));
    } else {
      for (Index i = 0; i < n; ++i) a[i] = kind == 3 ? double(rng() % 3) : 0.1 + U(rng);
      for (Index j = 0; j < m; ++j) b[j] = kind == 3 ? double(rng() % 3) : 0.1 + U(rng);
      if (a.sum() == 0) a[0] = 1;
      if (b.sum() == 0) b[0] = 1;
      if (kind == 3) {
        // integer masses with equal totals (and zero entries)
        double da = a.sum(), db = b.sum();
        if (da > db) b[Index(rng() % m)] += da - db;
        else a[Index(rng() % n)] += db - da;
      } else {
        b *= a.sum() / b.sum();
      }
    }
    CAPTURE(trial);
    CAPTURE(n);
    CAPTURE(m);
    const auto r = gwot::emd(a, b, M);
    REQUIRE(r.optimal());
    check_certificate(a, b, M, r, 1e-10);
    ++checked;
  }
  CHECK(checked == 400);
}

TEST_CASE("emd: agrees with an independent successive-shortest-path min-cost flow") {
  std::mt19937 rng(77);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + int(rng() % 6), m = 1 + int(rng() % 6);
    std::vector<int> ai(static_cast<size_t>(n)), bi(static_cast<size_t>(m));
    for (auto& x : ai) x = int(rng() % 5);
    for (auto& x : bi) x = int(rng() % 5);
    int sa = std::accumulate(ai.begin(), ai.end(), 0), sb = std::accumulate(bi.begin(), bi.end(), 0);
    if (sa == 0) ai[0] = 1, sa = 1;
    if (sb == 0) bi[0] = 1, sb = 1;
    if (sa > sb) bi[size_t(rng() % size_t(m))] += sa - sb;
    else ai[size_t(rng() % size_t(n))] += sb - sa;
    Matrix<double> M(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) M(i, j) = trial % 2 ? double(rng() % 5) : double(rng() % 1000) / 100.0;
    Vector<double> a(n), b(m);
    for (int i = 0; i < n; ++i) a[i] = ai[size_t(i)];
    for (int j = 0; j < m; ++j) b[j] = bi[size_t(j)];
    CAPTURE(trial);
    const auto r = gwot::emd(a, b, M);
    REQUIRE(r.optimal());
    CHECK(r.cost == doctest::Approx(ssp_reference(ai, bi, M)).epsilon(1e-12).scale(1.0));
  }
}

TEST_CASE("emd: uniform square problems agree with linear_sum_assignment") {
  std::mt19937 rng(5);
  for (Index n : {1, 2, 7, 30, 64}) {
    SUBCASE(("n = " + std::to_string(n)).c_str()) {
      const Matrix<double> x = gaussian_points(n, 3, unsigned(100 + n)), y = gaussian_points(n, 3, unsigned(200 + n));
      const Matrix<double> M = sq_distances(x, y);
      const auto r = gwot::emd(kUniform, kUniform, M);
      const auto lsa = gwot::linear_sum_assignment(M);
      REQUIRE(r.optimal());
      REQUIRE(lsa.optimal());
      CHECK(r.cost == doctest::Approx(lsa.cost / double(n)).epsilon(1e-10));
    }
  }
}

TEST_CASE("emd: zero-mass entries of a and b") {
  const Matrix<double> x = gaussian_points(12, 2, 3), y = gaussian_points(9, 2, 4);
  const Matrix<double> M = sq_distances(x, y);
  Vector<double> a = Vector<double>::Constant(12, 1.0), b = Vector<double>::Constant(9, 12.0 / 7.0);
  a[0] = a[5] = a[11] = 0;
  a *= 12.0 / 9.0;
  b[2] = b[8] = 0;
  const auto r = gwot::emd(a, b, M);
  REQUIRE(r.optimal());
  check_certificate(a, b, M, r, 1e-10);
  CHECK(r.plan.row(0).sum() == 0.0);
  CHECK(r.plan.row(11).sum() == 0.0);
  CHECK(r.plan.col(2).sum() == 0.0);
  // Same cost as the problem with those entries removed.
  const std::vector<Index> rows = {1, 2, 3, 4, 6, 7, 8, 9, 10}, cols = {0, 1, 3, 4, 5, 6, 7};
  Matrix<double> Ms(Index(rows.size()), Index(cols.size()));
  Vector<double> as(Index(rows.size())), bs(Index(cols.size()));
  for (size_t r2 = 0; r2 < rows.size(); ++r2) as[Index(r2)] = a[rows[r2]];
  for (size_t c = 0; c < cols.size(); ++c) bs[Index(c)] = b[cols[c]];
  for (size_t r2 = 0; r2 < rows.size(); ++r2)
    for (size_t c = 0; c < cols.size(); ++c) Ms(Index(r2), Index(c)) = M(rows[r2], cols[c]);
  CHECK(gwot::emd(as, bs, Ms).cost == doctest::Approx(r.cost).epsilon(1e-12));
}

TEST_CASE("emd: invalid input is rejected with the argument named") {
  const Matrix<double> M = sq_distances(gaussian_points(6, 2, 1), gaussian_points(5, 2, 2));
  const Vector<double> a = Vector<double>::Constant(6, 1.0 / 6), b = Vector<double>::Constant(5, 0.2);
  CHECK(message_of([&] { gwot::emd(a, b, M); }) == "no exception");
  const std::string mass = message_of([&] { gwot::emd(a, Vector<double>(b * 1.5), M); });
  CHECK(contains(mass, "emd: "));
  CHECK(contains(mass, "'a' and 'b' have different total mass"));
  Matrix<double> bad = M;
  bad(3, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(message_of([&] { gwot::emd(a, b, bad); }) == "emd: argument 'M' has a NaN entry at (3, 2)");
  bad(3, 2) = std::numeric_limits<double>::infinity();
  CHECK(message_of([&] { gwot::emd(a, b, bad); }) == "emd: argument 'M' has an infinite entry at (3, 2)");
  Vector<double> neg = a;
  neg[1] = -0.1;
  neg[0] += 0.2;
  CHECK(contains(message_of([&] { gwot::emd(neg, b, M); }), "emd: argument 'a' has a negative entry"));
  CHECK(contains(message_of([&] { gwot::emd(a, Vector<double>::Constant(4, 0.25), M); }),
                 "emd: argument 'b' has size 4 but the number of columns of M is 5"));
  CHECK(contains(message_of([&] { gwot::emd(Vector<double>::Constant(5, 0.2), b, M); }),
                 "emd: argument 'a' has size 5 but the number of rows of M is 6"));
  CHECK(contains(message_of([&] { gwot::emd(kUniform, kUniform, Matrix<double>(0, 3)); }),
                 "emd: argument 'M' is empty (0 x 3)"));
  CHECK(contains(message_of([&] { gwot::emd(Vector<double>::Zero(6), b, M); }), "'a' has zero total mass"));
  EmdOptions opt;
  opt.max_iter = -1;
  CHECK(!opt.is_valid());
  CHECK(contains(message_of([&] { gwot::emd(a, b, M, opt); }), "EmdOptions: max_iter must be >= 0"));
  opt = {};
  opt.mass_tol = std::numeric_limits<double>::quiet_NaN();
  CHECK(contains(message_of([&] { opt.validate(); }), "mass_tol"));
  // The solver checks its histograms up front and the shape of each M.
  CHECK(contains(message_of([&] { gwot::EmdSolver<double> s(a, Vector<double>(b * 2)); }),
                 "EmdSolver: arguments 'a' and 'b' have different total mass"));
  gwot::EmdSolver<double> solver(a, b);
  CHECK(contains(message_of([&] { solver.solve(Matrix<double>(M.transpose())); }),
                 "EmdSolver::solve: argument 'a' has size 6 but the number of rows of M is 5"));
}

TEST_CASE("emd: the pivot budget gives a feasible plan and MaxIterations") {
  const Matrix<double> M = sq_distances(gaussian_points(40, 2, 8), gaussian_points(30, 2, 9));
  Vector<double> a(40), b(30);
  std::mt19937 rng(3);
  for (Index i = 0; i < 40; ++i) a[i] = 1.0 + double(rng() % 10);
  for (Index j = 0; j < 30; ++j) b[j] = 1.0 + double(rng() % 10);
  b *= a.sum() / b.sum();
  EmdOptions opt;
  opt.max_iter = 1;
  const auto r = gwot::emd(a, b, M, opt);
  CHECK(r.status == Status::MaxIterations);
  CHECK(!r.optimal());
  CHECK(r.iterations == 1);
  CHECK(contains(r.message, "max_iter reached before optimality; increase max_iter"));
  CHECK(r.plan.minCoeff() >= 0.0);
  CHECK(max_abs_diff(r.plan.rowwise().sum(), a) < 1e-12 * a.sum());
  CHECK(max_abs_diff(r.plan.colwise().sum().transpose(), b) < 1e-12 * a.sum());
  const auto full = gwot::emd(a, b, M);
  REQUIRE(full.optimal());
  CHECK(r.cost >= full.cost);
  CHECK(r.cost > full.cost * (1 + 1e-9));  // one pivot cannot solve this problem

  // Continuing with the same budget from the kept basis reaches the optimum.
  gwot::EmdSolver<double> solver(a, b, opt);
  gwot::EmdResult<double> step;
  Index total = 0;
  for (int k = 0; k < 10000; ++k) {
    step = solver.solve(M);
    total += step.iterations;
    if (step.optimal()) break;
  }
  REQUIRE(step.optimal());
  CHECK(step.cost == doctest::Approx(full.cost).epsilon(1e-12));
  CHECK(total > 1);
}

TEST_CASE("emd: float inputs agree with double") {
  const Matrix<double> M = sq_distances(gaussian_points(80, 2, 21), gaussian_points(70, 2, 22));
  Vector<double> a(80), b(70);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(0.5, 1.5);
  for (Index i = 0; i < 80; ++i) a[i] = U(rng);
  for (Index j = 0; j < 70; ++j) b[j] = U(rng);
  a /= a.sum();
  b /= b.sum();
  const Vector<float> af = a.cast<float>(), bf = b.cast<float>();
  const Matrix<float> Mf = M.cast<float>();
  const auto rd = gwot::emd(a, b, M);
  const auto rf = gwot::emd(af, bf, Mf);
  REQUIRE(rd.optimal());
  REQUIRE(rf.optimal());
  CHECK(rf.cost == doctest::Approx(rd.cost).epsilon(1e-5));
  // The float problem is solved exactly (in double internally): certificate at float precision.
  check_certificate(af.cast<double>(), Vector<double>(bf.cast<double>() * (af.cast<double>().sum() / bf.cast<double>().sum())),
                    Mf.cast<double>(), rf, 1e-5);
  const auto ru = gwot::emd(kUniformF, kUniformF, Mf);
  CHECK(ru.optimal());
  CHECK(ru.plan.rows() == 80);
}

TEST_CASE("emd: strided views and the sparse-only result") {
  const Matrix<double> big = sq_distances(gaussian_points(50, 2, 31), gaussian_points(60, 2, 32));
  const Matrix<double> sub = big.block(5, 7, 30, 40);
  EmdOptions opt;
  opt.dense_plan = false;
  const auto r1 = gwot::emd(kUniform, kUniform, big.block(5, 7, 30, 40), opt);
  const auto r2 = gwot::emd(kUniform, kUniform, sub);
  REQUIRE(r1.optimal());
  CHECK(r1.plan.size() == 0);
  CHECK(r1.cost == doctest::Approx(r2.cost).epsilon(1e-13));
  double mass = 0;
  for (const auto& e : r1.flow) mass += e.mass;
  CHECK(mass == doctest::Approx(1.0).epsilon(1e-13));
}

TEST_CASE("emd: warm starts match cold solves with fewer pivots") {
  // A conditional-gradient-like sequence: slowly changing costs.
  const Index n = 120, m = 100;
  const Matrix<double> M0 = sq_distances(gaussian_points(n, 2, 41), gaussian_points(m, 2, 42));
  Vector<double> a(n), b(m);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(0.5, 1.5);
  for (Index i = 0; i < n; ++i) a[i] = U(rng);
  for (Index j = 0; j < m; ++j) b[j] = U(rng);
  a /= a.sum();
  b /= b.sum();
  std::normal_distribution<double> N(0.0, 1.0);
  gwot::EmdSolver<double> solver(a, b);
  Index warm_pivots = 0, cold_pivots = 0;
  Matrix<double> M = M0;
  for (int k = 0; k < 8; ++k) {
    const auto w = solver.solve(M);
    const auto c = gwot::emd(a, b, M);
    REQUIRE(w.optimal());
    REQUIRE(c.optimal());
    CHECK(w.cost == doctest::Approx(c.cost).epsilon(1e-12));
    if (k > 0) {
      warm_pivots += w.iterations;
      cold_pivots += c.iterations;
    }
    check_certificate(a, b, M, w, 1e-10);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < m; ++j) M(i, j) += 0.02 * N(rng);
  }
  CHECK(warm_pivots < cold_pivots);
  // The same M again: the kept basis is optimal, no pivot needed.
  const auto again = solver.solve(M);
  const auto again2 = solver.solve(M);
  CHECK(again2.iterations == 0);
  CHECK(again2.cost == doctest::Approx(again.cost).epsilon(1e-14));
  // reset() forgets the basis: the next solve is cold.
  solver.reset();
  const auto cold_again = solver.solve(M);
  CHECK(cold_again.iterations == gwot::emd(a, b, M).iterations);

  // float solver
  gwot::EmdSolver<float> sf(a.cast<float>(), b.cast<float>());
  const auto f1 = sf.solve(M0.cast<float>());
  const auto f2 = sf.solve(M.cast<float>());
  REQUIRE(f1.optimal());
  REQUIRE(f2.optimal());
  CHECK(f2.cost == doctest::Approx(gwot::emd(a, b, M).cost).epsilon(1e-4));
}

TEST_CASE("emd: uniform solver adapts to the shape of M") {
  gwot::EmdSolver<double> solver(kUniform, kUniform);
  const Matrix<double> M1 = sq_distances(gaussian_points(10, 2, 1), gaussian_points(12, 2, 2));
  const Matrix<double> M2 = sq_distances(gaussian_points(7, 2, 3), gaussian_points(5, 2, 4));
  const auto r1 = solver.solve(M1);
  const auto r2 = solver.solve(M2);
  CHECK(r1.cost == doctest::Approx(gwot::emd(kUniform, kUniform, M1).cost).epsilon(1e-13));
  CHECK(r2.cost == doctest::Approx(gwot::emd(kUniform, kUniform, M2).cost).epsilon(1e-13));
  CHECK(r2.plan.rows() == 7);
  gwot::EmdSolver<double> moved = std::move(solver);
  CHECK(moved.solve(M1).cost == doctest::Approx(r1.cost).epsilon(1e-13));
}
