// Batched small-graph GW and the graph-set discrepancy: against a plain scalar implementation
// of the SPD reference algorithm, against problems solved alone, and against brute force.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif
#include <omp.h>

#include "gwot/batched.hpp"
#include "gwot/error.hpp"
#include "test_util.hpp"
#include "gwot/graph_set.hpp"
#include "reference_gw.hpp"

using gwot::BatchedGWOptions;
using gwot::GraphBatch;
using gwot::Index;
using gwot_test::RefProblem;
using gwot_test::reference_batch;

// Test hooks of libgwot/src/batched.cpp (not part of the public API): the lane-wise exp of the
// batched kernel and the per-problem loop's division-free relative-change tests.
#include "batched_test_hooks.hpp"

namespace {

// Distance graphs of random point configurations (SPD's synergy graphs), [count, n, n].
std::vector<double> random_graphs(Index count, Index n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> g(std::size_t(count * n * n));
  std::vector<double> x(static_cast<std::size_t>(n)), y(static_cast<std::size_t>(n));
  for (Index c = 0; c < count; ++c) {
    for (Index i = 0; i < n; ++i) {
      x[std::size_t(i)] = scale * U(rng);
      y[std::size_t(i)] = scale * U(rng);
    }
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j)
        g[std::size_t(c * n * n + i * n + j)] =
            std::hypot(x[std::size_t(i)] - x[std::size_t(j)], y[std::size_t(i)] - y[std::size_t(j)]);
  }
  return g;
}

BatchedGWOptions reference_options() {
  BatchedGWOptions o;
  o.stopping = gwot::BatchedStopping::BatchWide;
  o.numerics = gwot::BatchedNumerics::Reference;
  return o;
}

}  // namespace

TEST_CASE("reference-identical mode matches the scalar reference algorithm (double and float)") {
  for (const auto& size : {std::pair<Index, Index>{4, 4}, {3, 5}, {5, 3}, {2, 6}}) {
    const Index n = size.first, m = size.second;  // not a structured binding: CAPTURE is a lambda (clang 14)
    CAPTURE(n);
    CAPTURE(m);
    const Index ns = 7, nt = 11;  // 77 problems: several SIMD blocks and a partial one
    const auto gs = random_graphs(ns, n, 1), gt = random_graphs(nt, m, 2);
    std::vector<RefProblem> P;
    for (Index s = 0; s < ns; ++s)
      for (Index t = 0; t < nt; ++t) P.push_back({gs.data() + s * n * n, gt.data() + t * m * m});
    for (auto solver : {gwot::BatchedSolver::Proximal, gwot::BatchedSolver::Entropic}) {
      auto o = reference_options();
      o.solver = solver;
      const auto ref = reference_batch(P, n, m, o);
      const auto r = gwot::batched_gw_all_pairs(GraphBatch<double>{gs.data(), ns, n}, GraphBatch<double>{gt.data(), nt, m}, o);
      REQUIRE(r.values.size() == Index(ref.size()));
      for (std::size_t k = 0; k < ref.size(); ++k) CHECK(r.values[Index(k)] == doctest::Approx(ref[k]).epsilon(1e-6).scale(1e-6));
      const std::vector<float> fs(gs.begin(), gs.end()), ft(gt.begin(), gt.end());
      const auto rf = gwot::batched_gw_all_pairs(GraphBatch<float>{fs.data(), ns, n}, GraphBatch<float>{ft.data(), nt, m}, o);
      for (std::size_t k = 0; k < ref.size(); ++k) CHECK(double(rf.values[Index(k)]) == doctest::Approx(ref[k]).epsilon(1e-4).scale(1e-4));
    }
  }
}

TEST_CASE("per-problem mode equals each problem solved alone") {
  const Index n = 4, ns = 5, nt = 13;
  const auto gs = random_graphs(ns, n, 3), gt = random_graphs(nt, n, 4);
  for (auto numerics : {gwot::BatchedNumerics::Reference, gwot::BatchedNumerics::Safe}) {
    BatchedGWOptions o;
    o.numerics = numerics;
    const auto all = gwot::batched_gw_all_pairs(GraphBatch<double>{gs.data(), ns, n}, GraphBatch<double>{gt.data(), nt, n}, o);
    for (Index s = 0; s < ns; ++s)
      for (Index t = 0; t < nt; ++t) {
        const auto one = gwot::batched_gw_all_pairs(GraphBatch<double>{gs.data() + s * n * n, 1, n},
                                                    GraphBatch<double>{gt.data() + t * n * n, 1, n}, o);
        CHECK(all.values[s * nt + t] == doctest::Approx(one.values[0]).epsilon(1e-12).scale(1e-12));
        CHECK(all.outer_iterations[s * nt + t] == one.outer_iterations[0]);
        if (numerics == gwot::BatchedNumerics::Reference) {
          // alone, batch-wide and per-problem stopping are the same thing: the scalar reference
          auto ro = reference_options();
          const auto ref = reference_batch({{gs.data() + s * n * n, gt.data() + t * n * n}}, n, n, ro);
          CHECK(one.values[0] == doctest::Approx(ref[0]).epsilon(1e-9).scale(1e-9));
        }
      }
    CHECK(all.converged == ns * nt);
  }
  // Explicit pair lists give the same values as all pairs.
  std::vector<std::pair<Index, Index>> pairs{{0, 3}, {4, 12}, {2, 2}};
  const auto all = gwot::batched_gw_all_pairs(GraphBatch<double>{gs.data(), ns, n}, GraphBatch<double>{gt.data(), nt, n});
  const auto some = gwot::batched_gw(GraphBatch<double>{gs.data(), ns, n}, GraphBatch<double>{gt.data(), nt, n}, pairs);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    CHECK(some.values[Index(k)] == doctest::Approx(all.values[pairs[k].first * nt + pairs[k].second]).epsilon(1e-12));
}

TEST_CASE("identical graphs have GW close to 0, safe values are non-negative") {
  const Index n = 4, count = 20;
  const auto g = random_graphs(count, n, 5);
  const GraphBatch<double> G{g.data(), count, n};
  const auto r = gwot::batched_gw_all_pairs(G, G);
  for (Index i = 0; i < count; ++i) {
    for (Index j = 0; j < count; ++j) CHECK(r.values[i * count + j] >= -1e-12);
    // The proximal plan at beta = 0.1 is not exactly the identity coupling; it is close.
    CHECK(r.values[i * count + i] <= 0.25 * r.values.segment(i * count, count).maxCoeff() + 1e-12);
  }
}

TEST_CASE("kernel underflow: the reference returns 0 silently, Safe mode stays finite and correct") {
  // Points spread over [-30, 30]: L / beta reaches thousands and exp(-L / beta) underflows.
  const Index n = 4, count = 6;
  const auto g = random_graphs(count, n, 6, 30.0);
  const auto h = random_graphs(count, n, 7, 30.0);
  const GraphBatch<double> A{g.data(), count, n}, B{h.data(), count, n};
  const auto ref = gwot::batched_gw_all_pairs(A, B, reference_options());
  const auto safe = gwot::batched_gw_all_pairs(A, B);
  int zeros = 0;
  for (Index k = 0; k < ref.values.size(); ++k) {
    CHECK(std::isfinite(ref.values[k]));
    if (ref.values[k] == 0.0) ++zeros;
    CHECK(std::isfinite(safe.values[k]));
    CHECK(safe.values[k] > 0.0);
  }
  MESSAGE("reference numerics returned exactly 0 for " << zeros << " of " << ref.values.size() << " distinct far-apart pairs");
  CHECK(zeros > 0);
  // Safe values are the same algorithm in exact arithmetic: scaling all distances by s scales
  // the problem like beta -> beta / s^2; compare with the unscaled problem at that beta.
  std::vector<double> g1(g), h1(h);
  for (auto& x : g1) x /= 30.0;
  for (auto& x : h1) x /= 30.0;
  BatchedGWOptions o;
  o.beta = 0.1 / (30.0 * 30.0);
  const auto scaled = gwot::batched_gw_all_pairs(GraphBatch<double>{g1.data(), count, n}, GraphBatch<double>{h1.data(), count, n}, o);
  for (Index k = 0; k < safe.values.size(); ++k)
    CHECK(safe.values[k] == doctest::Approx(scaled.values[k] * 900.0).epsilon(1e-6));
}

TEST_CASE("graph-set discrepancy equals brute-force matching") {
  const Index n = 4, T = 3, B = 4, K = 3;
  const auto cur = random_graphs(T, n, 10);
  std::vector<std::vector<double>> sets;
  std::vector<GraphBatch<double>> others;
  for (Index k = 0; k < K; ++k) sets.push_back(random_graphs(B + k, n, unsigned(20 + k)));
  for (Index k = 0; k < K; ++k) others.push_back({sets[std::size_t(k)].data(), B + k, n});
  const GraphBatch<double> C{cur.data(), T, n};
  const auto r = gwot::graph_set_discrepancy(C, others);
  REQUIRE(r.costs.size() == std::size_t(K));
  double best_all = INFINITY;
  Index best_k = -1;
  for (Index k = 0; k < K; ++k) {
    const auto single = gwot::batched_gw_all_pairs(C, others[std::size_t(k)]);
    const auto& D = r.costs[std::size_t(k)];
    for (Index t = 0; t < T; ++t)
      for (Index b = 0; b < B + k; ++b) CHECK(D(t, b) == doctest::Approx(single.values[t * (B + k) + b]).epsilon(1e-12));
    // all injective maps {0..T-1} -> {0..B_k-1}
    double best = INFINITY;
    std::vector<Index> cols(static_cast<std::size_t>(B + k));
    std::iota(cols.begin(), cols.end(), Index(0));
    do {
      double s = 0;
      for (Index t = 0; t < T; ++t) s += D(t, cols[std::size_t(t)]);
      best = std::min(best, s);
    } while (std::next_permutation(cols.begin(), cols.end()));
    CHECK(r.matched_sum[k] == doctest::Approx(best).epsilon(1e-12));
    if (best < best_all) {
      best_all = best;
      best_k = k;
    }
  }
  CHECK(r.nearest == best_k);
  CHECK(r.discrepancy == doctest::Approx(best_all).epsilon(1e-12));
  CHECK(r.optimal_discrepancy == doctest::Approx(best_all).epsilon(1e-12));
  CHECK(r.per_graph.sum() == doctest::Approx(best_all).epsilon(1e-12));
  // ablations
  gwot::GraphSetOptions o;
  o.sparse_return = true;
  const auto sp = gwot::graph_set_discrepancy(C, others, o);
  CHECK(sp.per_graph.head(T - 1).cwiseAbs().sum() == 0.0);
  CHECK(sp.per_graph[T - 1] == doctest::Approx(best_all).epsilon(1e-12));
  o = {};
  o.optimal_matching = false;
  const auto id = gwot::graph_set_discrepancy(C, others, o);
  for (Index k = 0; k < K; ++k) {
    double diag = 0;
    for (Index t = 0; t < T; ++t) diag += r.costs[std::size_t(k)](t, t);
    CHECK(id.matched_sum[k] == doctest::Approx(diag).epsilon(1e-12));
    CHECK(id.matched_sum[k] >= r.matched_sum[k] - 1e-12);
  }
  CHECK(id.optimal_discrepancy == doctest::Approx(best_all).epsilon(1e-12));
  o = {};
  o.value = gwot::GraphSetValue::Root;
  const auto root = gwot::graph_set_discrepancy(C, others, o);
  CHECK(root.costs[0](1, 2) == doctest::Approx(std::sqrt(r.costs[0](1, 2))).epsilon(1e-12));
  o = {};
  o.matching_gw = BatchedGWOptions{};
  o.matching_gw->outer_iter = 2;
  const auto sub = gwot::graph_set_discrepancy(C, others, o);
  CHECK(sub.costs[0](0, 0) == doctest::Approx(r.costs[0](0, 0)).epsilon(1e-12));  // costs from the main solver
  CHECK(sub.discrepancy >= r.discrepancy - 1e-12);                                 // never better than optimal
}

TEST_CASE("d_sp metric: distinct distributions score higher than identical ones; deterministic") {
  const Index n = 4;
  // two sets drawn from the same distribution and one from a stretched one
  auto a = random_graphs(60, n, 30), b = random_graphs(60, n, 31), c = random_graphs(60, n, 32, 3.0);
  gwot::DspMetricOptions o;
  o.subset = 10;
  o.repeats = 5;
  o.seed = 7;
  const std::vector<GraphBatch<double>> same{{a.data(), 60, n}, {b.data(), 60, n}};
  const std::vector<GraphBatch<double>> diff{{a.data(), 60, n}, {c.data(), 60, n}};
  const auto rs = gwot::dsp_metric(same, o), rd = gwot::dsp_metric(diff, o);
  CHECK(rd.mean > 3 * rs.mean);
  const auto again = gwot::dsp_metric(same, o);
  CHECK(again.mean == rs.mean);
  CHECK(rs.subset == 10);
  o.subset = 0;
  CHECK(gwot::dsp_metric(same, o).subset == 1);  // 60 / 100 rounds down, at least 1
}

TEST_CASE("batched and graph-set input validation") {
  const auto g = random_graphs(3, 4, 1);
  const GraphBatch<double> G{g.data(), 3, 4};
  using gwot::testing::message_of;
  CHECK(message_of([&] { gwot::batched_gw_all_pairs(GraphBatch<double>{g.data(), 1, 17}, G); }).find("between 1 and 16 nodes") != std::string::npos);
  std::vector<double> bad(g);
  bad[5] = NAN;
  CHECK(message_of([&] { gwot::batched_gw_all_pairs(G, GraphBatch<double>{bad.data(), 3, 4}); }).find("'targets' has a NaN") != std::string::npos);
  BatchedGWOptions o;
  o.beta = 0;
  CHECK(message_of([&] { gwot::batched_gw_all_pairs(G, G, o); }).find("beta") != std::string::npos);
  CHECK(message_of([&] { gwot::batched_gw(G, G, {{0, 3}}); }).find("out of range") != std::string::npos);
  const std::vector<GraphBatch<double>> small{{g.data(), 2, 4}};
  CHECK(message_of([&] { gwot::graph_set_discrepancy(G, small); }).find("fewer than the 3") != std::string::npos);
  CHECK(message_of([&] { gwot::graph_set_discrepancy(G, {}); }).find("'others' is empty") != std::string::npos);
}

TEST_CASE("batched kernel exp: within 2 ulp of std::exp, IEEE special values") {
  auto check = [](auto zero, double lo, double hi, double step, double ulps) {
    using S = decltype(zero);
    std::vector<S> x;
    for (double v = lo; v <= hi; v += step) x.push_back(S(v));
    x.push_back(S(0));
    std::vector<S> y(x.size());
    gwot::detail::batched_lane_exp(x.data(), y.data(), Index(x.size()));
    double worst = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      const S e = std::exp(x[k]);
      if (e >= std::numeric_limits<S>::min() && e <= std::numeric_limits<S>::max())
        worst = std::max(worst, std::abs(double(y[k]) - double(e)) / double(e));
      else  // subnormal, 0 or inf: as std::exp up to one subnormal step
        CHECK((y[k] == e || std::abs(double(y[k]) - double(e)) <= double(std::numeric_limits<S>::denorm_min())));
    }
    MESSAGE("worst relative error " << worst << " (" << worst / double(std::numeric_limits<S>::epsilon()) << " ulp)");
    CHECK(worst <= ulps * double(std::numeric_limits<S>::epsilon()));
    const S inf = std::numeric_limits<S>::infinity();
    std::vector<S> sp{S(0), -S(0), inf, -inf, std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::max(),
                      std::numeric_limits<S>::lowest(), S(1), S(-1)};
    std::vector<S> ys(sp.size());
    gwot::detail::batched_lane_exp(sp.data(), ys.data(), Index(sp.size()));
    CHECK(ys[0] == S(1));
    CHECK(ys[1] == S(1));
    CHECK(ys[2] == inf);
    CHECK(ys[3] == S(0));
    CHECK(std::isnan(ys[4]));
    CHECK(ys[5] == inf);
    CHECK(ys[6] == S(0));
    CHECK(ys[7] == doctest::Approx(std::exp(S(1))).epsilon(2 * double(std::numeric_limits<S>::epsilon())));
    CHECK(ys[8] == doctest::Approx(std::exp(S(-1))).epsilon(2 * double(std::numeric_limits<S>::epsilon())));
  };
  check(double(0), -760.0, 720.0, 0.0137, 2.0);  // through the subnormal and overflow ranges
  check(float(0), -110.0, 95.0, 0.00137, 2.0);
}

TEST_CASE("per-problem relative-change tests: num <= tol (den + 1e-10) decides like the ratio") {
  auto check = [](auto zero) {
    using S = decltype(zero);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> E(-12.0, 2.0);
    int disagree = 0;
    for (int k = 0; k < 20000; ++k) {
      const S num = S(std::pow(10.0, E(rng))), den = S(std::pow(10.0, E(rng) + 4.0));
      for (S tol : {S(0), S(1e-3), S(1e-8)}) {
        const bool above = num / (den + S(1e-10)) > tol;
        const int r = gwot::detail::batched_tolerance_test(num, den, tol);
        if (bool(r & 1) != above || bool(r & 2) == above) ++disagree;
      }
    }
    CHECK(disagree == 0);  // only a ratio within an ulp of tol could differ
    const S inf = std::numeric_limits<S>::infinity(), nan = std::numeric_limits<S>::quiet_NaN();
    const S tol = S(1e-3);
    // NaN: neither above (the inner loop stops) nor within (the outer loop has not converged)
    CHECK(gwot::detail::batched_tolerance_test(nan, S(1), tol) == 0);
    CHECK(gwot::detail::batched_tolerance_test(S(1), nan, tol) == 0);
    CHECK(gwot::detail::batched_tolerance_test(inf, S(1), tol) == 1);
    CHECK(gwot::detail::batched_tolerance_test(S(1), inf, tol) == 2);  // 1 / inf = 0
    CHECK(gwot::detail::batched_tolerance_test(inf, inf, tol) == 0);   // the ratio is NaN
    CHECK(gwot::detail::batched_tolerance_test(S(1), inf, S(0)) == 2); // 1 / inf = 0 <= 0
    CHECK(gwot::detail::batched_tolerance_test(S(0), S(0), S(0)) == 2);
    CHECK(gwot::detail::batched_tolerance_test(S(1e-20), S(0), S(0)) == 1);
    // at the guard: num / 1e-10 against tol
    CHECK(gwot::detail::batched_tolerance_test(S(2e-13), S(0), tol) == 1);
    CHECK(gwot::detail::batched_tolerance_test(S(5e-14), S(0), tol) == 2);
  };
  check(double(0));
  check(float(0));
}

TEST_CASE("batch-wide relative-change test: decides exactly as the ratio compared in double") {
  auto check = [](auto zero) {
    using S = decltype(zero);
    // What the sweep-by-sweep loop computed: the ratio in S, compared with tol in double; NaN
    // never counts as above.
    auto by_division = [](S num, S den, double tol) { return double(S(num / (den + S(1e-10)))) > tol; };
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> E(-14.0, 3.0);
    std::uniform_int_distribution<int> ulps(-3, 3);
    int disagree = 0, near = 0;
    for (double tol : {0.0, 1e-3, 1e-8, 0.1, 1.0 / 3.0, 1e-300}) {
      for (int k = 0; k < 20000; ++k) {
        const S den = S(std::pow(10.0, E(rng)));
        // half the cases within a few ulps of the threshold, where only the division can tell
        S num = S(std::pow(10.0, E(rng)));
        if (k % 2) {
          num = S(S(tol) * (den + S(1e-10)));
          for (int u = ulps(rng); u != 0; u += u > 0 ? -1 : 1)
            num = std::nextafter(num, u > 0 ? std::numeric_limits<S>::infinity() : S(0));
          ++near;
        }
        if (gwot::detail::batched_ratio_above(num, den, tol) != by_division(num, den, tol)) ++disagree;
      }
    }
    CHECK(near > 0);
    CHECK(disagree == 0);
    const S inf = std::numeric_limits<S>::infinity(), nan = std::numeric_limits<S>::quiet_NaN();
    const S big = std::numeric_limits<S>::max(), tiny = std::numeric_limits<S>::denorm_min();
    for (S num : {S(0), S(1), nan, inf, big, tiny, S(1e-13), S(2e-13)})
      for (S den : {S(0), S(1), nan, inf, big, tiny, -S(1)})
        for (double tol : {0.0, 1e-3, 1e300})
          CHECK(gwot::detail::batched_ratio_above(num, den, tol) == by_division(num, den, tol));
  };
  check(double(0));
  check(float(0));
}

TEST_CASE("batch-wide mode when the batch's sweep count changes between outer steps (redone and continued steps)") {
  // The batch-wide loop guesses each outer step's sweep count from the previous one; here
  // tolerances between 1e-1 and 1e-4 and caps of 3 to 60 sweeps make the count vary, so steps
  // are redone (fewer sweeps than guessed) and continued (more). The scalar reference is the
  // sweep-by-sweep loop itself.
  const Index n = 4, m = 3, ns = 6, nt = 7;
  const auto gs = random_graphs(ns, n, 21), gt = random_graphs(nt, m, 22);
  std::vector<RefProblem> P;
  for (Index s = 0; s < ns; ++s)
    for (Index t = 0; t < nt; ++t) P.push_back({gs.data() + s * n * n, gt.data() + t * m * m});
  for (double inner_tol : {1e-1, 1e-2, 1e-4})
    for (int inner_iter : {3, 17, 60}) {
      CAPTURE(inner_tol);
      CAPTURE(inner_iter);
      auto o = reference_options();
      o.inner_tol = inner_tol;
      o.inner_iter = inner_iter;
      o.outer_tol = 1e-6;
      o.outer_iter = 40;
      const auto ref = reference_batch(P, n, m, o);
      const auto r = gwot::batched_gw_all_pairs(GraphBatch<double>{gs.data(), ns, n}, GraphBatch<double>{gt.data(), nt, m}, o);
      for (std::size_t k = 0; k < ref.size(); ++k) CHECK(r.values[Index(k)] == doctest::Approx(ref[k]).epsilon(1e-9).scale(1e-9));
      // and with 1 and 2 threads alike, bit for bit
      o.parallel_min_problems = 0;
      o.num_threads = 1;
      const auto r1 = gwot::batched_gw_all_pairs(GraphBatch<double>{gs.data(), ns, n}, GraphBatch<double>{gt.data(), nt, m}, o);
      o.num_threads = 2;
      const auto r2 = gwot::batched_gw_all_pairs(GraphBatch<double>{gs.data(), ns, n}, GraphBatch<double>{gt.data(), nt, m}, o);
      CHECK((r1.values.array() == r2.values.array()).all());
      CHECK((r1.outer_iterations.array() == r2.outer_iterations.array()).all());
    }
}

#if defined(__SSE2__)
TEST_CASE("per-problem mode flushes subnormals on its own threads only and restores their mode") {
  const Index n = 4, count = 24;
  const auto g = random_graphs(count, n, 12);
  const std::vector<float> gf(g.begin(), g.end());
  BatchedGWOptions o;
  o.num_threads = 2;
  o.parallel_min_problems = 0;
  const unsigned before = _mm_getcsr();
  std::vector<unsigned> worker_before(2, 0), worker_after(2, 0);
#pragma omp parallel num_threads(2)
  worker_before[std::size_t(omp_get_thread_num())] = _mm_getcsr();
  const auto r = gwot::batched_gw_all_pairs(GraphBatch<float>{gf.data(), count, n}, GraphBatch<float>{gf.data(), count, n}, o);
  const auto rd = gwot::batched_gw_all_pairs(GraphBatch<double>{g.data(), count, n}, GraphBatch<double>{g.data(), count, n}, o);
#pragma omp parallel num_threads(2)
  worker_after[std::size_t(omp_get_thread_num())] = _mm_getcsr();
  CHECK(_mm_getcsr() == before);
  CHECK(worker_after == worker_before);
  volatile double tiny = 1e-310;  // the caller still computes with subnormals
  CHECK(tiny * 0.5 > 0.0);
  // The float plans pass through the subnormal range (entries off the support decay by
  // exp(-dL / beta) per outer step); flushing them leaves the values those of double to float
  // accuracy (values of order 1, computed as differences of terms of order 1).
  CHECK(r.converged == rd.converged);
  for (Index k = 0; k < r.values.size(); ++k) CHECK(std::abs(double(r.values[k]) - rd.values[k]) <= 1e-5);
}
#endif

namespace {

// Distance matrix of 4 points (x0, y0, ..., x3, y3).
std::vector<double> distances4(const std::vector<double>& xy) {
  std::vector<double> g(16);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      g[std::size_t(i * 4 + j)] = std::hypot(xy[std::size_t(2 * i)] - xy[std::size_t(2 * j)],
                                             xy[std::size_t(2 * i + 1)] - xy[std::size_t(2 * j + 1)]);
  return g;
}
std::vector<double> square(double s) { return distances4({0, 0, s, 0, s, s, 0, s}); }
std::vector<double> line(double d) { return distances4({0, 0, d, 0, 2 * d, 0, 3 * d, 0}); }

double gw_one(const std::vector<double>& a, const std::vector<double>& b, gwot::BatchedNumerics numerics) {
  BatchedGWOptions o;
  o.numerics = numerics;
  return gwot::batched_gw_all_pairs(GraphBatch<double>{a.data(), 1, 4}, GraphBatch<double>{b.data(), 1, 4}, o).values[0];
}

}  // namespace

TEST_CASE("reference numerics collapse pairs of large graphs to 0 where Safe numerics do not") {
  // docs/batched-gw.md, "Where the reference numerics collapse": beta 0.1, squares and a line.
  struct Case {
    std::vector<double> a, b;
    double safe;
    bool collapses;
  };
  const std::vector<Case> cases{{square(0.6), square(2.0), 2.61, false},
                                {square(0.6), square(2.4), 4.02, true},
                                {square(0.6), square(3.0), 6.74, true},
                                {square(2.0), line(1.6), 3.57, true}};
  for (std::size_t c = 0; c < cases.size(); ++c) {
    CAPTURE(c);
    const double safe = gw_one(cases[c].a, cases[c].b, gwot::BatchedNumerics::Safe);
    const double ref = gw_one(cases[c].a, cases[c].b, gwot::BatchedNumerics::Reference);
    CHECK(safe == doctest::Approx(cases[c].safe).epsilon(0.005));
    // The plain transcription of the reference agrees, collapsed or not.
    const auto direct = reference_batch({{cases[c].a.data(), cases[c].b.data()}}, 4, 4, reference_options());
    CHECK(ref == doctest::Approx(direct[0]).epsilon(1e-9).scale(1e-12));
    if (cases[c].collapses) CHECK(ref < 1e-9);
    else CHECK(ref == doctest::Approx(safe).epsilon(0.005));
  }
}

TEST_CASE("dsp_metric with compare_gw: the second solver's metric on the same draws, and the collapsed pairs") {
  // Two kinds of sets: compact graphs (nothing collapses) and spread ones (the reference loses many).
  const Index n = 4, count = 30;
  for (const double scale : {0.3, 2.0}) {
    CAPTURE(scale);
    std::vector<std::vector<double>> g;
    for (unsigned k = 0; k < 3; ++k) g.push_back(random_graphs(count, n, 40 + k, scale));
    std::vector<GraphBatch<double>> sets;
    for (const auto& x : g) sets.push_back({x.data(), count, n});
    gwot::DspMetricOptions ref;
    ref.subset = 6;
    ref.repeats = 3;
    ref.seed = 9;
    ref.set.gw.numerics = gwot::BatchedNumerics::Reference;
    gwot::DspMetricOptions safe = ref;
    safe.set.gw.numerics = gwot::BatchedNumerics::Safe;
    auto both = ref;
    both.compare_gw = safe.set.gw;
    const auto rb = gwot::dsp_metric(sets, both), rr = gwot::dsp_metric(sets, ref), rs = gwot::dsp_metric(sets, safe);
    CHECK(rb.mean == rr.mean);
    CHECK(rb.compare_mean == rs.mean);
    for (Index z = 0; z < 3; ++z) CHECK(rb.compare_per_set_mean[z] == rs.per_set_mean[z]);
    CHECK(rb.problems == 3 * 3 * 6 * 12);  // sets x repeats x (subset x subset x other sets)
    CHECK(rr.problems == rb.problems);
    CHECK(rb.compare_collapsed == 0);      // Safe never reports 0 where the reference does not
    if (scale < 1) CHECK(rb.collapsed == 0);
    else CHECK(rb.collapsed > rb.problems / 10);
    CHECK(std::isnan(rr.compare_mean));
  }
}

TEST_CASE("d_sp metric value: with every graph drawn it is the mean over sets of the nearest matched sum") {
  // Draws of all graphs are permutations of the sets, which leave the optimal matching's sum
  // unchanged: d_sp_z = min_k S_k(z), S_k from graph_set_discrepancy and from brute force
  // (every pairwise value solved alone, every bijection enumerated).
  const Index n = 4, count = 4;
  std::vector<std::vector<double>> g;
  for (unsigned k = 0; k < 3; ++k) g.push_back(random_graphs(count, n, 60 + k, 0.6 + 0.4 * k));
  auto check = [&](auto scalar) {
    using S = decltype(scalar);
    std::vector<std::vector<S>> gs;
    for (const auto& x : g) gs.emplace_back(x.begin(), x.end());
    std::vector<GraphBatch<S>> sets;
    for (const auto& x : gs) sets.push_back({x.data(), count, n});
    gwot::DspMetricOptions o;
    o.subset = count;
    o.repeats = 3;
    o.seed = 5;
    const auto m = gwot::dsp_metric(sets, o);
    const double tol = sizeof(S) == 8 ? 1e-10 : 1e-4;
    double mean = 0;
    for (std::size_t z = 0; z < 3; ++z) {
      std::vector<GraphBatch<S>> others;
      for (std::size_t k = 0; k < 3; ++k)
        if (k != z) others.push_back(sets[k]);
      const auto r = gwot::graph_set_discrepancy(sets[z], others, o.set);
      double brute = INFINITY;
      for (const auto& other : others) {
        std::vector<int> perm(count);
        std::iota(perm.begin(), perm.end(), 0);
        do {
          double s = 0;
          for (Index t = 0; t < count; ++t)
            s += double(gwot::batched_gw_all_pairs(GraphBatch<S>{sets[z].graph(t), 1, n},
                                                   GraphBatch<S>{other.graph(perm[std::size_t(t)]), 1, n}, o.set.gw)
                            .values[0]);
          brute = std::min(brute, s);
        } while (std::next_permutation(perm.begin(), perm.end()));
      }
      CAPTURE(z);
      CHECK(r.optimal_discrepancy == doctest::Approx(brute).epsilon(tol));
      CHECK(m.per_set_mean[Index(z)] == doctest::Approx(brute).epsilon(tol));
      CHECK(m.per_set_std[Index(z)] <= tol * brute);
      mean += brute / 3;
    }
    CHECK(m.mean == doctest::Approx(mean).epsilon(tol));
    CHECK(m.mean > 0.01);
  };
  check(double{});
  check(float{});
}
