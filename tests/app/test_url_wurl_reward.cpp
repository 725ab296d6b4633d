// WURL: the sliced transport estimator against a direct implementation over the D T' slots of
// the reference, and the pseudo-rewards of the nearest other skill.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <vector>

#include "url/sliced_transport.hpp"
#include "url/wurl_reward.hpp"
#include "index_cast.hpp"

using namespace spd::url;

namespace {

using spd::test::sz;

std::vector<float> random_points(std::mt19937_64& rng, int count, int dim, double scale = 1.0, double shift = 0.0) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<float> p(sz(count * dim));
  for (auto& x : p) x = float(shift + scale * U(rng));
  return p;
}

double dist(const float* a, const float* b, int dim) {
  double s = 0;
  for (int d = 0; d < dim; ++d) s += (double(a[d]) - double(b[d])) * (double(a[d]) - double(b[d]));
  return std::sqrt(s);
}

// The reference's construction spelled out: both sides sorted by projection, each point
// replicated to D T' / count slots, slot s couples the source of rank s / T' with the target of
// rank s / D; a source point's cost is the mean over its T' slots; then the mean over directions.
std::vector<double> direct_costs(const std::vector<float>& A, int D, const std::vector<float>& Bt, int Tp, int dim,
                                 const std::vector<double>& dirs) {
  const int M = int(dirs.size()) / dim;
  std::vector<double> cost(sz(D), 0.0);
  for (int m = 0; m < M; ++m) {
    auto proj = [&](const std::vector<float>& P, int i) {
      double s = 0;
      for (int d = 0; d < dim; ++d) s += double(P[sz(i * dim + d)]) * dirs[sz(m * dim + d)];
      return s;
    };
    std::vector<int> oa(sz(D)), ob(sz(Tp));
    std::iota(oa.begin(), oa.end(), 0);
    std::iota(ob.begin(), ob.end(), 0);
    std::sort(oa.begin(), oa.end(), [&](int x, int y) { return proj(A, x) < proj(A, y); });
    std::sort(ob.begin(), ob.end(), [&](int x, int y) { return proj(Bt, x) < proj(Bt, y); });
    for (long long s = 0; s < (long long)D * Tp; ++s) {
      const int i = oa[sz(s / Tp)], j = ob[sz(s / D)];
      cost[sz(i)] += dist(&A[sz(i * dim)], &Bt[sz(j * dim)], dim) / double(Tp) / double(M);
    }
  }
  return cost;
}

UrlConfig wurl_config(int skills, int B) {
  UrlConfig c;
  c.algorithm = Algorithm::Wurl;
  c.skills = skills;
  c.target_batch = B;
  c.max_segment = B;
  c.cache_size = 20;
  return c;
}

void observe_points(UnsupervisedReward& r, int skill, const std::vector<float>& pts, int dim) {
  for (std::size_t t = 0; t < pts.size() / sz(dim); ++t) r.observe(skill, std::span<const float>(pts.data() + t * sz(dim), sz(dim)));
}

}  // namespace

TEST_CASE("url: the sliced transport costs equal the direct slot-by-slot estimator") {
  std::mt19937_64 rng(2);
  for (const auto& [D, Tp] : std::vector<std::pair<int, int>>{{5, 3}, {3, 5}, {4, 6}, {7, 7}, {1, 4}}) {
    CAPTURE(D);
    CAPTURE(Tp);
    const int dim = 4;
    const auto A = random_points(rng, D, dim), Bt = random_points(rng, Tp, dim, 1.5, 0.3);
    const auto dirs = random_unit_directions(rng, 3, dim);
    std::vector<double> cost(sz(D));
    sliced_transport_costs(A, D, Bt, Tp, dim, dirs, cost);
    const auto want = direct_costs(A, D, Bt, Tp, dim, dirs);
    for (int i = 0; i < D; ++i) CHECK(cost[sz(i)] == doctest::Approx(want[sz(i)]).epsilon(1e-12));
  }
}

TEST_CASE("url: with D = T' each point is charged the full-dimensional distance to the equal-rank target") {
  std::mt19937_64 rng(6);
  const int n = 6, dim = 3;
  const auto A = random_points(rng, n, dim), Bt = random_points(rng, n, dim);
  const auto dir = random_unit_directions(rng, 1, dim);
  std::vector<double> cost(sz(n));
  sliced_transport_costs(A, n, Bt, n, dim, dir, cost);
  auto rank_order = [&](const std::vector<float>& P) {
    std::vector<int> o(sz(n));
    std::iota(o.begin(), o.end(), 0);
    std::sort(o.begin(), o.end(), [&](int x, int y) {
      double px = 0, py = 0;
      for (int d = 0; d < dim; ++d) px += P[sz(x * dim + d)] * dir[sz(d)], py += P[sz(y * dim + d)] * dir[sz(d)];
      return px < py;
    });
    return o;
  };
  const auto oa = rank_order(A), ob = rank_order(Bt);
  for (int r = 0; r < n; ++r) {
    const int i = oa[sz(r)], j = ob[sz(r)];
    CHECK(cost[sz(i)] == doctest::Approx(dist(&A[sz(i * dim)], &Bt[sz(j * dim)], dim)).epsilon(1e-12));
  }
  // Unit directions of N(0, I): the norm is 1.
  const auto dirs = random_unit_directions(rng, 4, 5);
  for (int m = 0; m < 4; ++m) {
    double s = 0;
    for (int d = 0; d < 5; ++d) s += dirs[sz(m * 5 + d)] * dirs[sz(m * 5 + d)];
    CHECK(s == doctest::Approx(1.0));
  }
}

TEST_CASE("url: WURL rewards are the nearest other skill's per-step costs times beta_r B / T") {
  const int n = 2, dim = 4, B = 5, T = 3, Z = 4, z = 1;
  UrlConfig c = wurl_config(Z, B);
  c.beta_r = 2.0;
  WurlReward r(c, n);
  std::mt19937_64 rng(13);
  std::vector<std::vector<float>> recent(sz(Z));
  for (int k = 0; k < Z; ++k) {
    const auto older = random_points(rng, 3, dim, 1.0, 10.0);  // pushed out of the target batch
    recent[sz(k)] = random_points(rng, B, dim, 1.0, 0.8 * k);
    observe_points(r, k, older, dim);
    observe_points(r, k, recent[sz(k)], dim);
  }
  const auto segment = random_points(rng, T, dim, 1.0, 1.5);  // nearest: skill 2 (shift 1.6)
  std::vector<float> rewards(sz(T));
  std::mt19937_64 g(99), replay(99);
  const RewardInfo info = r.segment_rewards(z, SegmentView{T, n, segment.data()}, rewards, g);
  REQUIRE(info.rewarded);

  // Replays the draws: for each other skill in increasing order, wurl_projections directions.
  int best = -1;
  double best_sum = std::numeric_limits<double>::infinity();
  std::vector<double> best_cost;
  for (int k = 0; k < Z; ++k) {
    if (k == z) continue;
    const auto dirs = random_unit_directions(replay, c.wurl_projections, dim);
    const auto cost = direct_costs(segment, T, recent[sz(k)], B, dim, dirs);
    const double s = std::accumulate(cost.begin(), cost.end(), 0.0);
    if (s < best_sum) best_sum = s, best = k, best_cost = cost;
  }
  CHECK(g == replay);
  CHECK(info.nearest_skill == best);
  CHECK(best == 2);
  CHECK(info.d_sp == doctest::Approx(best_sum).epsilon(1e-12));
  double total = 0;
  for (int t = 0; t < T; ++t) {
    CHECK(rewards[sz(t)] == doctest::Approx(2.0 * B / T * best_cost[sz(t)]).epsilon(1e-6));
    total += rewards[sz(t)];
  }
  CHECK(info.pseudo_return == doctest::Approx(total));
}

TEST_CASE("url: a WURL reward belongs to its own step (no permutation by projection order)") {
  // The segment sits on the target points except step 2, which is far away: only its reward
  // can be large, whatever the order the projections sort the steps in.
  const int n = 2, dim = 4, B = 4;
  UrlConfig c = wurl_config(2, B);
  WurlReward r(c, n);
  std::mt19937_64 rng(5);
  const auto target = random_points(rng, B, dim);
  observe_points(r, 0, target, dim);
  std::vector<float> segment = target;
  std::swap_ranges(segment.begin(), segment.begin() + dim, segment.begin() + 3 * dim);  // another order
  for (int d = 0; d < dim; ++d) segment[sz(2 * dim + d)] += 20.0f;
  std::vector<float> rewards(sz(B));
  std::mt19937_64 g(1);
  REQUIRE(r.segment_rewards(1, SegmentView{B, n, segment.data()}, rewards, g).rewarded);
  const auto top = std::max_element(rewards.begin(), rewards.end()) - rewards.begin();
  CHECK(top == 2);
  CHECK(rewards[2] > 15.0f);
}

TEST_CASE("url: url.wurl_rewards = reference puts the costs in the reference's gather order, sums unchanged") {
  // The segment of "a WURL reward belongs to its own step" with one projection: the reference
  // gives step i the cost of the step of rank order[order[i]] (order: steps by projection).
  const int n = 2, dim = 4, B = 4;
  for (const int M : {1, 5}) {
    CAPTURE(M);
    UrlConfig c = wurl_config(2, B);
    c.wurl_projections = M;
    std::mt19937_64 rng(5);
    const auto target = random_points(rng, B, dim);
    std::vector<float> segment = target;
    std::swap_ranges(segment.begin(), segment.begin() + dim, segment.begin() + 3 * dim);
    for (int d = 0; d < dim; ++d) segment[sz(2 * dim + d)] += 20.0f;
    auto rewards_of = [&](WurlRewards mode, RewardInfo& info) {
      c.wurl_rewards = mode;
      WurlReward r(c, n);
      observe_points(r, 0, target, dim);
      std::vector<float> rewards(sz(B));
      std::mt19937_64 g(1);
      info = r.segment_rewards(1, SegmentView{B, n, segment.data()}, rewards, g);
      REQUIRE(info.rewarded);
      return rewards;
    };
    RewardInfo ia, ir;
    const auto aligned = rewards_of(WurlRewards::Aligned, ia), reference = rewards_of(WurlRewards::Reference, ir);
    CHECK(ia.nearest_skill == ir.nearest_skill);
    CHECK(ir.pseudo_return == doctest::Approx(ia.pseudo_return).epsilon(1e-6));
    CHECK(ir.d_sp == doctest::Approx(ia.d_sp).epsilon(1e-12));
    CHECK(reference != aligned);  // the far step's cost moved to another step
    if (M == 1) {
      std::mt19937_64 replay(1);
      const auto dir = random_unit_directions(replay, 1, dim);
      std::vector<int> order(sz(B));
      std::iota(order.begin(), order.end(), 0);
      auto proj = [&](int i) {
        double p = 0;
        for (int d = 0; d < dim; ++d) p += double(segment[sz(i * dim + d)]) * dir[sz(d)];
        return p;
      };
      std::sort(order.begin(), order.end(), [&](int x, int y) { return proj(x) < proj(y); });
      const auto own = direct_costs(segment, B, target, B, dim, dir);
      for (int i = 0; i < B; ++i)
        CHECK(reference[sz(i)] == doctest::Approx(own[sz(order[sz(order[sz(i)])])]).epsilon(1e-6));
    }
  }
}

TEST_CASE("url: WURL declines on short caches, allows T > B, and restores its caches from a checkpoint") {
  const int n = 2, dim = 4, B = 3;
  UrlConfig c = wurl_config(3, B);
  WurlReward r(c, n);
  std::mt19937_64 rng(8);
  observe_points(r, 0, random_points(rng, B, dim), dim);
  observe_points(r, 2, random_points(rng, B - 1, dim), dim);
  const auto seg = random_points(rng, 5, dim);
  std::vector<float> rewards(5, -3.0f);
  std::mt19937_64 g(1);
  CHECK_FALSE(r.segment_rewards(1, SegmentView{5, n, seg.data()}, rewards, g).rewarded);
  CHECK(rewards == std::vector<float>(5, -3.0f));
  observe_points(r, 2, random_points(rng, 1, dim), dim);
  std::stringstream s;
  r.save(s);
  WurlReward q(c, n);
  q.load(s);
  std::vector<float> rq(5);
  std::mt19937_64 a(4), b(4);
  const auto ir = r.segment_rewards(1, SegmentView{5, n, seg.data()}, rewards, a);
  const auto iq = q.segment_rewards(1, SegmentView{5, n, seg.data()}, rq, b);
  CHECK(ir.rewarded);  // T = 5 > B = 3
  CHECK(rewards == rq);
  CHECK(ir.d_sp == iq.d_sp);
  std::mt19937_64 other(5);
  std::vector<float> ro(5);
  r.segment_rewards(1, SegmentView{5, n, seg.data()}, ro, other);
  CHECK(ro != rq);  // the projections follow the generator
}
