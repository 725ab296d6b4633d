// Tests of gwot::linear_sum_assignment and gwot::hungarian: scipy's hand cases, validation,
// infeasibility, and property tests comparing the three solvers with brute force and with
// each other, plus dual certificates.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "gwot/assignment.hpp"
#include "gwot/error.hpp"

using gwot::AssignmentAlgorithm;
using gwot::AssignmentOptions;
using gwot::AssignmentResult;
using gwot::Index;
using gwot::Status;
using Mat = gwot::Matrix<double>;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

const AssignmentAlgorithm kAll[] = {AssignmentAlgorithm::Auto, AssignmentAlgorithm::JonkerVolgenant,
                                    AssignmentAlgorithm::ShortestAugmentingPath,
                                    AssignmentAlgorithm::Hungarian};

bool applicable(AssignmentAlgorithm a, const Mat& c) {
  if (a != AssignmentAlgorithm::JonkerVolgenant) return true;
  return c.rows() == c.cols() && c.allFinite();
}

Mat make(std::initializer_list<std::initializer_list<double>> rows) {
  Mat m(Index(rows.size()), Index(rows.begin()->size()));
  Index i = 0;
  for (const auto& r : rows) {
    Index j = 0;
    for (double x : r) m(i, j++) = x;
    ++i;
  }
  return m;
}

AssignmentResult solve(const Mat& c, AssignmentAlgorithm a, bool maximize = false) {
  AssignmentOptions o;
  o.algorithm = a;
  o.maximize = maximize;
  return gwot::linear_sum_assignment(c, o);
}

/// Checks that r is a valid optimal-looking answer for c: a matching of min(nr, nc) pairs
/// through allowed entries, consistent maps, cost equal to the sum of matched entries, and
/// dual potentials feasible, tight on matched pairs, zero on unmatched elements and summing
/// to the cost.
void check_certificate(const Mat& c, const AssignmentResult& r, bool maximize, double tol) {
  REQUIRE(r.status == Status::Optimal);
  const Index nr = c.rows(), nc = c.cols();
  REQUIRE(r.row_to_col.size() == nr);
  REQUIRE(r.col_to_row.size() == nc);
  REQUIRE(r.u.size() == nr);
  REQUIRE(r.v.size() == nc);
  Index matched = 0;
  double total = 0.0;
  for (Index i = 0; i < nr; ++i) {
    const Index j = r.row_to_col[i];
    if (j < 0) continue;
    REQUIRE(j < nc);
    REQUIRE(r.col_to_row[j] == i);
    REQUIRE(std::isfinite(c(i, j)));
    total += c(i, j);
    ++matched;
  }
  for (Index j = 0; j < nc; ++j)
    if (r.col_to_row[j] >= 0) REQUIRE(r.row_to_col[r.col_to_row[j]] == j);
  CHECK(matched == std::min(nr, nc));
  CHECK(r.cost == doctest::Approx(total).epsilon(1e-12));
  const double sign = maximize ? -1.0 : 1.0;
  for (Index i = 0; i < nr; ++i)
    for (Index j = 0; j < nc; ++j) {
      if (!std::isfinite(c(i, j))) continue;
      const double slack = sign * (c(i, j) - r.u[i] - r.v[j]);
      CHECK(slack >= -tol);
      if (r.row_to_col[i] == j) CHECK(std::abs(slack) <= tol);
    }
  for (Index i = 0; i < nr; ++i)
    if (r.row_to_col[i] < 0) CHECK(r.u[i] == 0.0);
  for (Index j = 0; j < nc; ++j)
    if (r.col_to_row[j] < 0) CHECK(r.v[j] == 0.0);
  CHECK(r.u.sum() + r.v.sum() == doctest::Approx(r.cost).epsilon(1e-9).scale(1.0));
}

std::vector<double> row_costs(const Mat& c, const AssignmentResult& r) {
  std::vector<double> out;
  for (const auto& [i, j] : r.pairs()) out.push_back(c(i, j));
  return out;
}

/// Optimal value by enumerating every injective map of the smaller side into the larger one;
/// +inf (or -inf when maximising) when no map avoids the forbidden entries.
double brute_force(const Mat& c, bool maximize = false) {
  const bool tall = c.rows() > c.cols();
  const Mat a = tall ? Mat(c.transpose()) : c;
  const Index nr = a.rows(), nc = a.cols();
  std::vector<Index> perm(static_cast<std::size_t>(nc));
  std::iota(perm.begin(), perm.end(), Index(0));
  double best = maximize ? -inf : inf;
  do {
    double s = 0.0;
    for (Index i = 0; i < nr; ++i) s += a(i, perm[std::size_t(i)]);
    if (maximize ? s > best : s < best) best = s;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

Mat random_matrix(std::mt19937_64& rng, Index nr, Index nc, bool integer, int hi) {
  Mat m(nr, nc);
  std::uniform_int_distribution<int> di(0, hi);
  std::uniform_real_distribution<double> dr(0.0, 1.0);
  for (Index i = 0; i < nr; ++i)
    for (Index j = 0; j < nc; ++j) m(i, j) = integer ? double(di(rng)) : dr(rng);
  return m;
}

}  // namespace

TEST_CASE("linear_sum_assignment: scipy hand cases") {
  struct Case {
    Mat c;
    std::vector<double> expected;
  };
  const std::vector<Case> cases = {
      {make({{400, 150, 400}, {400, 450, 600}, {300, 225, 300}}), {150, 400, 300}},
      {make({{400, 150, 400, 1}, {400, 450, 600, 2}, {300, 225, 300, 3}}), {150, 2, 300}},
      {make({{10, 10, 8}, {9, 8, 1}, {9, 7, 4}}), {10, 1, 7}},
      {make({{10, 10, 8, 11}, {9, 8, 1, 1}, {9, 7, 4, 10}}), {10, 1, 4}},
      {make({{10, inf, inf}, {inf, inf, 1}, {inf, 7, inf}}), {10, 1, 7}},
  };
  for (const auto& cs : cases) {
    for (const auto a : kAll) {
      if (!applicable(a, cs.c)) continue;
      CAPTURE(int(a));
      // As given.
      const AssignmentResult r = solve(cs.c, a);
      check_certificate(cs.c, r, false, 1e-9);
      CHECK(row_costs(cs.c, r) == cs.expected);
      CHECK(r.message.find("optimal") == 0);
      if (a != AssignmentAlgorithm::Auto) CHECK(r.algorithm == a);
      // Transposed: same matched entries, listed in the transposed row order.
      const Mat ct = cs.c.transpose();
      const AssignmentResult rt = solve(ct, a);
      check_certificate(ct, rt, false, 1e-9);
      CHECK(rt.cost == doctest::Approx(r.cost));
      std::vector<double> got = row_costs(ct, rt), want = cs.expected;
      std::sort(got.begin(), got.end());
      std::sort(want.begin(), want.end());
      CHECK(got == want);
      // Maximising the negation (forbidden +inf becomes -inf).
      const Mat cn = -cs.c;
      const AssignmentResult rm = solve(cn, a, true);
      check_certificate(cn, rm, true, 1e-9);
      CHECK(rm.cost == doctest::Approx(-r.cost));
      const AssignmentResult rmt = solve(Mat(cn.transpose()), a, true);
      CHECK(rmt.cost == doctest::Approx(-r.cost));
    }
  }
}

TEST_CASE("linear_sum_assignment: maximize on a hand case") {
  const Mat c = make({{10, 10, 8}, {9, 8, 1}, {9, 7, 4}});
  for (const auto a : kAll) {
    const AssignmentResult r = solve(c, a, true);
    check_certificate(c, r, true, 1e-9);
    CHECK(r.cost == brute_force(c, true));
    CHECK(r.cost == 25.0);  // 8 + 8 + 9
  }
  const Mat rect = make({{10, 10, 8, 11}, {9, 8, 1, 1}, {9, 7, 4, 10}});
  for (const auto a : kAll) {
    if (!applicable(a, rect)) continue;
    const AssignmentResult r = solve(rect, a, true);
    check_certificate(rect, r, true, 1e-9);
    CHECK(r.cost == brute_force(rect, true));
  }
}

TEST_CASE("linear_sum_assignment: invalid entries and options") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Mat c = make({{1, 2, 3}, {4, 5, 6}});
  c(1, 2) = nan;
  for (const auto a : kAll) {
    AssignmentOptions o;
    o.algorithm = a;
    CHECK_THROWS_AS(gwot::linear_sum_assignment(c, o), gwot::invalid_argument);
    try {
      gwot::linear_sum_assignment(c, o);
    } catch (const gwot::invalid_argument& e) {
      const std::string msg = e.what();
      CHECK(msg.find("linear_sum_assignment") != std::string::npos);
      CHECK(msg.find("'cost'") != std::string::npos);
      CHECK(msg.find("NaN") != std::string::npos);
      CHECK(msg.find("(1, 2)") != std::string::npos);
    }
  }
  c(1, 2) = -inf;  // wrong-signed infinity when minimising
  CHECK_THROWS_WITH_AS(gwot::linear_sum_assignment(c), doctest::Contains("'cost'"),
                       gwot::invalid_argument);
  c(1, 2) = inf;  // wrong-signed infinity when maximising
  CHECK_THROWS_WITH_AS(gwot::linear_sum_assignment(c, {true, AssignmentAlgorithm::Auto}),
                       doctest::Contains("+inf"), gwot::invalid_argument);
  CHECK_THROWS_WITH_AS(gwot::hungarian(c, true), doctest::Contains("hungarian: argument 'cost'"),
                       gwot::invalid_argument);
  const gwot::Matrix<float> cf = c.cast<float>();
  CHECK_THROWS_AS(gwot::linear_sum_assignment(cf, {true, AssignmentAlgorithm::Auto}),
                  gwot::invalid_argument);

  // JV needs a square, finite matrix.
  const Mat rect = make({{1, 2, 3}, {4, 5, 6}});
  CHECK_THROWS_WITH_AS(
      gwot::linear_sum_assignment(rect, {false, AssignmentAlgorithm::JonkerVolgenant}),
      doctest::Contains("square"), gwot::invalid_argument);
  const Mat withinf = make({{1, inf}, {4, 5}});
  CHECK_THROWS_WITH_AS(
      gwot::linear_sum_assignment(withinf, {false, AssignmentAlgorithm::JonkerVolgenant}),
      doctest::Contains("finite"), gwot::invalid_argument);
  CHECK(gwot::linear_sum_assignment(withinf).algorithm ==
        AssignmentAlgorithm::ShortestAugmentingPath);

  AssignmentOptions bad;
  bad.algorithm = static_cast<AssignmentAlgorithm>(42);
  std::string why;
  CHECK_FALSE(bad.is_valid(&why));
  CHECK(why.find("algorithm") != std::string::npos);
  CHECK_THROWS_AS(bad.validate(), gwot::invalid_argument);
  CHECK_THROWS_WITH_AS(gwot::linear_sum_assignment(rect, bad), doctest::Contains("'algorithm'"),
                       gwot::invalid_argument);
  CHECK(AssignmentOptions{}.is_valid());
}

TEST_CASE("linear_sum_assignment: infeasible problems") {
  const Mat col_inf = make({{1, inf, 3}, {4, inf, 6}, {7, inf, 9}});
  const Mat row_inf = make({{1, 2, 3}, {inf, inf, inf}, {7, 8, 9}});
  const Mat rect_inf = make({{1, inf, inf, inf}, {2, inf, inf, inf}});  // both rows need col 0
  for (const Mat* c : {&col_inf, &row_inf, &rect_inf}) {
    for (const auto a : {AssignmentAlgorithm::Auto, AssignmentAlgorithm::ShortestAugmentingPath,
                         AssignmentAlgorithm::Hungarian}) {
      for (bool tr : {false, true}) {
        const Mat m = tr ? Mat(c->transpose()) : *c;
        const AssignmentResult r = solve(m, a);
        CHECK(r.status == Status::Infeasible);
        CHECK_FALSE(r.optimal());
        CHECK(r.pairs().empty());
        CHECK(r.message.find("infeasible") == 0);
        const AssignmentResult rm = solve(Mat(-m), a, true);
        CHECK(rm.status == Status::Infeasible);
      }
    }
  }
  // A feasible problem with forbidden entries everywhere but one permutation.
  const Mat one = make({{inf, 3, inf}, {inf, inf, 2}, {5, inf, inf}});
  for (const auto a : {AssignmentAlgorithm::ShortestAugmentingPath, AssignmentAlgorithm::Hungarian}) {
    const AssignmentResult r = solve(one, a);
    check_certificate(one, r, false, 1e-12);
    CHECK(r.cost == 10.0);
  }
}

TEST_CASE("linear_sum_assignment: constant matrix gives the identity") {
  const Mat c = Mat::Constant(8, 8, 3.0);
  for (const auto a : {AssignmentAlgorithm::Auto, AssignmentAlgorithm::JonkerVolgenant,
                       AssignmentAlgorithm::ShortestAugmentingPath}) {
    const AssignmentResult r = solve(c, a);
    check_certificate(c, r, false, 1e-12);
    for (Index i = 0; i < 8; ++i) CHECK(r.row_to_col[i] == i);
    CHECK(r.cost == 24.0);
  }
  const AssignmentResult h = gwot::hungarian(c);
  check_certificate(c, h, false, 1e-12);
  CHECK(h.cost == 24.0);
}

TEST_CASE("linear_sum_assignment: empty shapes") {
  for (const auto& [nr, nc] : std::vector<std::pair<Index, Index>>{{0, 0}, {2, 0}, {0, 3}}) {
    const Mat c(nr, nc);
    for (const auto a : kAll) {
      if (a == AssignmentAlgorithm::JonkerVolgenant && nr != nc) continue;
      const AssignmentResult r = solve(c, a);
      CHECK(r.status == Status::Optimal);
      CHECK(r.cost == 0.0);
      CHECK(r.pairs().empty());
      CHECK(r.row_to_col.size() == nr);
      CHECK(r.col_to_row.size() == nc);
      CHECK((r.row_to_col.array() == -1).all());
      CHECK((r.col_to_row.array() == -1).all());
      CHECK(r.u.size() == nr);
      CHECK(r.v.size() == nc);
    }
  }
}

TEST_CASE("linear_sum_assignment: large diagonal, known optimum") {
  // In the style of gatagat/lap's test: 1000 on the diagonal, small off-diagonal entries, so
  // every greedy choice of the diagonal is wrong and the optimum is a derangement.
  Mat c(8, 8);
  for (Index i = 0; i < 8; ++i)
    for (Index j = 0; j < 8; ++j) c(i, j) = i == j ? 1000.0 : double((3 * i + 5 * j) % 7 + 1);
  const double best = brute_force(c);
  CHECK(best < 1000.0);
  for (const auto a : kAll) {
    const AssignmentResult r = solve(c, a);
    check_certificate(c, r, false, 1e-9);
    CHECK(r.cost == best);
    for (Index i = 0; i < 8; ++i) CHECK(r.row_to_col[i] != i);
  }
  // A 1x1 and a 1xN problem.
  const Mat single = make({{7.5}});
  for (const auto a : kAll) CHECK(solve(single, a).cost == 7.5);
  const Mat line = make({{4, 2, 9, 2}});
  for (const auto a : {AssignmentAlgorithm::Auto, AssignmentAlgorithm::ShortestAugmentingPath,
                       AssignmentAlgorithm::Hungarian}) {
    const AssignmentResult r = solve(line, a);
    check_certificate(line, r, false, 0.0);
    CHECK(r.cost == 2.0);
  }
}

TEST_CASE("linear_sum_assignment: all solvers equal brute force for n <= 8") {
  std::mt19937_64 rng(20240611);
  for (int trial = 0; trial < 60; ++trial) {
    const Index nr = 1 + Index(rng() % 7), nc = 1 + Index(rng() % 7);
    const bool integer = trial % 2 == 0;
    const Mat c = random_matrix(rng, nr, nc, integer, 3);  // integers 0..3: many ties
    CAPTURE(trial);
    const double best = brute_force(c);
    for (const auto a : kAll) {
      if (!applicable(a, c)) continue;
      CAPTURE(int(a));
      const AssignmentResult r = solve(c, a);
      check_certificate(c, r, false, 1e-9);
      CHECK(r.cost == doctest::Approx(best).epsilon(1e-12));
      const AssignmentResult rm = solve(c, a, true);
      check_certificate(c, rm, true, 1e-9);
      CHECK(rm.cost == doctest::Approx(brute_force(c, true)).epsilon(1e-12));
    }
  }
  // Square 8x8.
  for (int trial = 0; trial < 6; ++trial) {
    const Mat c = random_matrix(rng, 8, 8, trial % 2 == 0, 4);
    const double best = brute_force(c);
    for (const auto a : kAll) {
      const AssignmentResult r = solve(c, a);
      check_certificate(c, r, false, 1e-9);
      CHECK(r.cost == doctest::Approx(best).epsilon(1e-12));
    }
  }
}

TEST_CASE("linear_sum_assignment: solvers agree up to 300x300") {
  std::mt19937_64 rng(7);
  const std::vector<std::pair<Index, Index>> shapes = {
      {20, 20}, {50, 50}, {120, 120}, {300, 300}, {40, 90}, {90, 40}, {200, 300}, {300, 200}};
  for (const auto& shape : shapes) {
    const Index nr = shape.first, nc = shape.second;  // not structured bindings: CAPTURE is a lambda (clang 14)
    for (int kind = 0; kind < 3; ++kind) {
      // kind 0: real U[0,1); kind 1: integers 0..n/10 (ties); kind 2: integers 0..2.
      const int hi = kind == 1 ? int(std::max<Index>(1, std::min(nr, nc) / 10)) : 2;
      const Mat c = random_matrix(rng, nr, nc, kind != 0, hi);
      CAPTURE(nr);
      CAPTURE(nc);
      CAPTURE(kind);
      const AssignmentResult sap = solve(c, AssignmentAlgorithm::ShortestAugmentingPath);
      const AssignmentResult hun = solve(c, AssignmentAlgorithm::Hungarian);
      check_certificate(c, sap, false, 1e-9);
      check_certificate(c, hun, false, 1e-9);
      CHECK(sap.cost == doctest::Approx(hun.cost).epsilon(1e-12));
      if (nr == nc) {
        const AssignmentResult jv = solve(c, AssignmentAlgorithm::JonkerVolgenant);
        check_certificate(c, jv, false, 1e-9);
        CHECK(jv.cost == doctest::Approx(sap.cost).epsilon(1e-12));
        const AssignmentResult au = gwot::linear_sum_assignment(c);
        CHECK(au.algorithm == AssignmentAlgorithm::JonkerVolgenant);
        CHECK(au.cost == jv.cost);
      }
    }
  }
}

TEST_CASE("linear_sum_assignment: geometric costs, JV matches SAP") {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> d(0.0, 1.0);
  const Index n = 250;
  Mat a(n, 2), b(n, 2), c(n, n);
  for (Index i = 0; i < n; ++i) a.row(i) << d(rng), d(rng);
  for (Index i = 0; i < n; ++i) b.row(i) << d(rng), d(rng);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) c(i, j) = (a.row(i) - b.row(j)).norm();
  const AssignmentResult jv = solve(c, AssignmentAlgorithm::JonkerVolgenant);
  const AssignmentResult sap = solve(c, AssignmentAlgorithm::ShortestAugmentingPath);
  check_certificate(c, jv, false, 1e-9);
  check_certificate(c, sap, false, 1e-9);
  CHECK(jv.cost == doctest::Approx(sap.cost).epsilon(1e-12));
}

TEST_CASE("linear_sum_assignment: sparse instances with forbidden entries") {
  std::mt19937_64 rng(31337);
  std::uniform_real_distribution<double> d(0.0, 1.0);
  int feasible = 0, infeasible = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Index nr = 20 + Index(rng() % 40), nc = nr + Index(rng() % 3) * Index(rng() % 10);
    Mat c(nr, nc);
    for (Index i = 0; i < nr; ++i)
      for (Index j = 0; j < nc; ++j) c(i, j) = d(rng) < 0.06 ? std::floor(10 * d(rng)) : inf;
    // Half of the instances get a hidden feasible matching so both outcomes are exercised.
    if (trial % 2 == 0)
      for (Index i = 0; i < nr; ++i) c(i, (i + trial) % nc) = 10.0 + std::floor(10 * d(rng));
    CAPTURE(trial);
    for (bool tr : {false, true}) {
      const Mat m = tr ? Mat(c.transpose()) : c;
      const AssignmentResult sap = solve(m, AssignmentAlgorithm::ShortestAugmentingPath);
      const AssignmentResult hun = solve(m, AssignmentAlgorithm::Hungarian);
      const AssignmentResult au = gwot::linear_sum_assignment(m);
      REQUIRE(sap.status == hun.status);
      CHECK(au.status == sap.status);
      if (sap.optimal()) {
        check_certificate(m, sap, false, 1e-9);
        check_certificate(m, hun, false, 1e-9);
        CHECK(sap.cost == doctest::Approx(hun.cost).epsilon(1e-12));
        ++feasible;
      } else {
        ++infeasible;
      }
      if (trial % 2 == 0) CHECK(sap.optimal());
    }
  }
  CHECK(feasible > 0);
  CHECK(infeasible > 0);
}

TEST_CASE("linear_sum_assignment: float input and maximize by negation") {
  std::mt19937_64 rng(5);
  for (const auto& [nr, nc] : std::vector<std::pair<Index, Index>>{{60, 60}, {30, 70}, {70, 30}}) {
    // Float-representable integers: the float and double problems are the same problem.
    const Mat c = random_matrix(rng, nr, nc, true, 1000);
    const gwot::Matrix<float> cf = c.cast<float>();
    for (const auto a : kAll) {
      if (!applicable(a, c)) continue;
      AssignmentOptions o;
      o.algorithm = a;
      const AssignmentResult rd = gwot::linear_sum_assignment(c, o);
      const AssignmentResult rf = gwot::linear_sum_assignment(cf, o);
      CHECK(rd.row_to_col == rf.row_to_col);
      CHECK(rd.cost == rf.cost);
      o.maximize = true;
      const Mat neg = -c;
      const AssignmentResult rmax = gwot::linear_sum_assignment(neg, o);
      check_certificate(neg, rmax, true, 1e-9);
      CHECK(rmax.cost == -rd.cost);
    }
    const AssignmentResult h = gwot::hungarian(cf);
    CHECK(h.algorithm == AssignmentAlgorithm::Hungarian);
    CHECK(h.cost == gwot::linear_sum_assignment(c).cost);
  }
  // A block view with an outer stride binds without a copy and gives the same answer.
  const Mat big = random_matrix(rng, 40, 50, false, 0);
  const Mat sub = big.block(3, 5, 30, 30);
  CHECK(gwot::linear_sum_assignment(big.block(3, 5, 30, 30)).cost ==
        gwot::linear_sum_assignment(sub).cost);
}
