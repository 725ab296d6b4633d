// SPD's pseudo-rewards against a brute-force reference: a direct proximal GW solver (the
// reference algorithm, one problem at a time), every injective matching enumerated, k* by
// exhaustive search; the ablations; declining; checkpoints; determinism.
// (Over 600 lines as one concept: the reward and the brute-force reference it is checked
// against live together, so every case reads against the same transcription.)
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <tuple>
#include <vector>

#include "../reference_gw.hpp"
#include "url/spd_reward.hpp"
#include "url/synergy_graph.hpp"
#include "index_cast.hpp"

using namespace spd::url;

namespace {

using spd::test::sz;

using Graph = std::vector<double>;  // n x n

// The SPD code's proximal GW (docs/reference-code.md, "GW solver and its guards") for one pair of
// graphs, written plainly in double: T0 = p q^T; L = cs 1^T + 1 ct^T - 2 Cs T0 Ct^T;
// K = exp(-L / beta) .* T0; Sinkhorn from a = 1/n until |a' - a|_1 / |a|_1 <= tol;
// T = diag(a) K diag(b); until |T - T0|_1 / |T0|_1 <= tol (each problem stopped by its own test,
// gwot's PerProblem). Returns sum (Cs_ik - Ct_jl)^2 T_ij T_kl of the final plan.
double direct_gw(const Graph& Cs, const Graph& Ct, int n, double beta, int outer, int inner, double tol_out,
                 double tol_in) {
  const double p = 1.0 / n, q = 1.0 / n;
  auto at = [n](const Graph& g, int i, int j) { return g[sz(i * n + j)]; };
  std::vector<double> T(sz(n * n), p * q), L(T.size()), K(T.size()), a(static_cast<std::size_t>(n)), b(static_cast<std::size_t>(n));
  std::vector<double> cs(static_cast<std::size_t>(n), 0.0), ct(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      cs[sz(i)] += at(Cs, i, k) * at(Cs, i, k) * p;
      ct[sz(i)] += at(Ct, i, k) * at(Ct, i, k) * q;
    }
  for (int it = 0; it < outer; ++it) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double s = 0.0;
        for (int k = 0; k < n; ++k)
          for (int l = 0; l < n; ++l) s += at(Cs, i, k) * T[sz(k * n + l)] * at(Ct, j, l);
        L[sz(i * n + j)] = cs[sz(i)] + ct[sz(j)] - 2.0 * s;
      }
    // gwot's Safe numerics: each row of L is shifted by its minimum before the exp. The plan
    // it converges to is the same, but the shift rescales a row by row and so changes the
    // relative-change stopping test of a: without it the values differ from gwot's (and from
    // the shift-free reference code) by up to ~0.2% at these tolerances.
    for (int i = 0; i < n; ++i) {
      double mn = L[sz(i * n)];
      for (int j = 1; j < n; ++j) mn = std::min(mn, L[sz(i * n + j)]);
      for (int j = 0; j < n; ++j) K[sz(i * n + j)] = std::exp((mn - L[sz(i * n + j)]) / beta) * T[sz(i * n + j)];
    }
    std::fill(a.begin(), a.end(), p);
    for (int s = 0; s < inner; ++s) {
      for (int j = 0; j < n; ++j) {
        double v = 0.0;
        for (int i = 0; i < n; ++i) v += K[sz(i * n + j)] * a[sz(i)];
        b[sz(j)] = q / v;
      }
      double num = 0.0, den = 0.0;
      for (int i = 0; i < n; ++i) {
        double v = 0.0;
        for (int j = 0; j < n; ++j) v += K[sz(i * n + j)] * b[sz(j)];
        const double an = p / v;
        num += std::abs(an - a[sz(i)]);
        den += std::abs(a[sz(i)]);
        a[sz(i)] = an;
      }
      if (num / den <= tol_in) break;
    }
    double num = 0.0, den = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const std::size_t k = sz(i * n + j);
        const double t = a[sz(i)] * K[k] * b[sz(j)];
        num += std::abs(t - T[k]);
        den += std::abs(T[k]);
        T[k] = t;
      }
    if (num / den <= tol_out) break;
  }
  double v = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (int l = 0; l < n; ++l) {
          const double d = at(Cs, i, k) - at(Ct, j, l);
          v += d * d * T[sz(i * n + j)] * T[sz(k * n + l)];
        }
  return v;
}

struct Brute {
  std::vector<double> rewards;  // before beta_r
  int nearest = -1;              // skill id
  double d_sp = 0;               // S_k* under the matching used
  double optimal_d_sp = 0;       // min_k S_k under the optimal matching
  std::vector<int> rho;          // matching of k*
};

Graph graph_of(const float* pos, int n) {
  std::vector<float> g(sz(n * n));
  euclidean_synergy(std::span<const float>(pos, sz(2 * n)), n, g);
  return Graph(g.begin(), g.end());
}

using Costs = std::vector<std::vector<double>>;  // T x B GW values of one other skill

// The matching, k* and rewards by exhaustive search from the GW values: costs[skill] (empty for
// the current skill) and the values the matching is computed on (the same unless sub-optimal).
Brute brute_force_costs(const std::vector<Costs>& costs, const std::vector<Costs>& matching_costs, int T,
                        const UrlConfig& c) {
  Brute out;
  double best = std::numeric_limits<double>::infinity(), best_opt = best;
  for (std::size_t k = 0; k < costs.size(); ++k) {
    if (costs[k].empty()) continue;
    const Costs& D = costs[k];
    const Costs& Dm = matching_costs[k];
    const int B = int(D.front().size());
    // Every injective map of the T steps into the B graphs: the first T entries of every
    // permutation of the columns.
    std::vector<int> cols(sz(B));
    std::iota(cols.begin(), cols.end(), 0);
    std::vector<int> rho_opt, rho_m;
    double s_opt = std::numeric_limits<double>::infinity(), s_m = s_opt;
    do {
      double so = 0, sm = 0;
      for (int t = 0; t < T; ++t) {
        so += D[sz(t)][sz(cols[sz(t)])];
        sm += Dm[sz(t)][sz(cols[sz(t)])];
      }
      if (so < s_opt) s_opt = so, rho_opt.assign(cols.begin(), cols.begin() + T);
      if (sm < s_m) s_m = sm, rho_m.assign(cols.begin(), cols.begin() + T);
    } while (std::next_permutation(cols.begin(), cols.end()));
    std::vector<int> rho = rho_m;
    if (c.no_match) std::iota(rho.begin(), rho.end(), 0);
    double s = 0;
    for (int t = 0; t < T; ++t) s += D[sz(t)][sz(rho[sz(t)])];
    best_opt = std::min(best_opt, s_opt);
    if (s < best) {
      best = s;
      out.nearest = int(k);
      out.rho = rho;
      out.rewards.assign(sz(T), 0.0);
      for (int t = 0; t < T; ++t) out.rewards[sz(t)] = D[sz(t)][sz(rho[sz(t)])];
    }
  }
  out.d_sp = best;
  out.optimal_d_sp = best_opt;
  if (c.sparse_return) {
    std::fill(out.rewards.begin(), out.rewards.end(), 0.0);
    out.rewards.back() = best;
  }
  return out;
}

// current: T graphs; targets[skill]: B graphs each (empty for the current skill); every GW
// value from direct_gw (Safe numerics, per-problem stopping).
Brute brute_force_graphs(const std::vector<Graph>& current, const std::vector<std::vector<Graph>>& targets, int n,
                         const UrlConfig& c) {
  const int T = int(current.size());
  auto gw = [&](const Graph& x, const Graph& y, int outer) {
    const double v = direct_gw(x, y, n, c.gw_beta, outer, c.gw_inner_iterations, c.gw_outer_tol, c.gw_inner_tol);
    return c.gw_value == GwValue::Root ? std::sqrt(std::max(v, 0.0)) : v;
  };
  std::vector<Costs> costs(targets.size()), matching_costs(targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k) {
    if (targets[k].empty()) continue;
    const int B = int(targets[k].size());
    Costs& D = costs[k];
    Costs& Dm = matching_costs[k];
    D.assign(sz(T), std::vector<double>(sz(B)));
    Dm = D;
    for (int t = 0; t < T; ++t)
      for (int b = 0; b < B; ++b) {
        const Graph& x = current[sz(t)];
        const Graph& y = targets[k][sz(b)];
        D[sz(t)][sz(b)] = gw(x, y, c.gw_outer_iterations);
        Dm[sz(t)][sz(b)] =
            c.suboptimal_outer_iterations > 0 ? gw(x, y, c.suboptimal_outer_iterations) : D[sz(t)][sz(b)];
      }
  }
  return brute_force_costs(costs, matching_costs, T, c);
}

std::vector<Graph> graphs_of(const std::vector<float>& pos, int n) {
  std::vector<Graph> g;
  for (std::size_t t = 0; t < pos.size() / sz(2 * n); ++t) g.push_back(graph_of(pos.data() + t * sz(2 * n), n));
  return g;
}

// The same on positions (steps x n x 2).
Brute brute_force(const std::vector<float>& current, const std::vector<std::vector<float>>& targets, int n,
                  const UrlConfig& c) {
  std::vector<std::vector<Graph>> t;
  for (const auto& x : targets) t.push_back(graphs_of(x, n));
  return brute_force_graphs(graphs_of(current, n), t, n, c);
}

std::vector<float> random_positions(std::mt19937_64& rng, int steps, int n, double scale = 1.0) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<float> p(sz(steps * n * 2));
  for (auto& x : p) x = float(scale * U(rng));
  return p;
}

UrlConfig tiny_config(int skills, int B) {
  UrlConfig c;
  c.skills = skills;
  c.target_batch = B;
  c.max_segment = B;
  c.cache_size = 8;
  return c;
}

void observe_positions(UnsupervisedReward& r, int skill, const std::vector<float>& pos, int n) {
  for (std::size_t t = 0; t < pos.size() / sz(2 * n); ++t)
    r.observe(skill, std::span<const float>(pos.data() + t * sz(2 * n), sz(2 * n)));
}

struct Outcome {
  RewardInfo info;
  std::vector<float> rewards;
  std::shared_ptr<SpdReward> reward;  // for last_result()
};

// Skill `z`'s segment against caches in which skill k saw history[k] (its last B steps are
// the target batch).
Outcome run(const UrlConfig& c, int n, int z, const std::vector<float>& segment,
            const std::vector<std::vector<float>>& history) {
  Outcome o;
  o.reward = std::make_shared<SpdReward>(c, n);
  for (int k = 0; k < c.skills; ++k) observe_positions(*o.reward, k, history[sz(k)], n);
  const int T = int(segment.size()) / (2 * n);
  o.rewards.assign(sz(T), -99.0f);
  std::mt19937_64 rng(5);
  o.info = o.reward->segment_rewards(z, SegmentView{T, n, segment.data()}, o.rewards, rng);
  return o;
}

std::vector<std::vector<float>> last_b(const std::vector<std::vector<float>>& history, int B, int n, int z) {
  std::vector<std::vector<float>> t(history.size());
  for (std::size_t k = 0; k < history.size(); ++k)
    if (int(k) != z) t[k].assign(history[k].end() - 2 * n * B, history[k].end());
  return t;
}

void check_against(const Outcome& o, const Brute& b, double beta_r, double tol = 1e-7) {
  REQUIRE(o.info.rewarded);
  CHECK(o.info.nearest_skill == b.nearest);
  REQUIRE(o.rewards.size() == b.rewards.size());
  double sum = 0;
  for (std::size_t t = 0; t < b.rewards.size(); ++t) {
    CAPTURE(t);
    CHECK(double(o.rewards[t]) == doctest::Approx(beta_r * b.rewards[t]).epsilon(1e-6).scale(tol));
    sum += double(o.rewards[t]);
  }
  CHECK(o.info.pseudo_return == doctest::Approx(sum));
}

// The designed case: skill 1's recent graphs are the segment's graphs in another order (plus a
// little noise), skill 2 moves on a larger scale; so k* = 1 and the optimal matching is that
// permutation, not the identity.
struct Designed {
  int n = 4, B = 3;
  std::vector<float> segment;
  std::vector<std::vector<float>> history;
  explicit Designed(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    segment = random_positions(rng, B, n);
    const int perm[3] = {2, 0, 1};
    std::vector<float> s1 = random_positions(rng, 2, n);  // older graphs, not in the target batch
    std::normal_distribution<double> noise(0.0, 0.02);
    for (int b = 0; b < B; ++b)
      for (int d = 0; d < 2 * n; ++d) s1.push_back(segment[sz(2 * n * perm[b] + d)] + float(noise(rng)));
    history = {random_positions(rng, 1, n), s1, random_positions(rng, B, n, 2.5)};
  }
};

}  // namespace

TEST_CASE("url: the direct proximal GW agrees with gwot's batched solver (the test's own yardstick)") {
  std::mt19937_64 rng(3);
  for (int rep = 0; rep < 40; ++rep) {
    const auto p = random_positions(rng, 2, 4, 1.0 + 0.05 * rep);
    const Graph x = graph_of(p.data(), 4), y = graph_of(p.data() + 8, 4);
    const double v = direct_gw(x, y, 4, 0.1, 100, 50, 1e-3, 1e-3);
    const gwot::GraphBatch<double> bx{x.data(), 1, 4}, by{y.data(), 1, 4};
    const auto r = gwot::batched_gw_all_pairs(bx, by);
    CHECK(r.values[0] == doctest::Approx(v).epsilon(1e-9));
    CHECK(v > 0.0);
  }
}

TEST_CASE("url: SPD rewards equal the brute-force matching of the nearest other skill (T = B = 3, K = 2)") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    CAPTURE(seed);
    std::mt19937_64 rng(seed);
    const int n = 4, B = 3, z = int(seed % 3);
    UrlConfig c = tiny_config(3, B);
    c.beta_r = 0.5 * double(seed);
    std::vector<std::vector<float>> history(3);
    for (int k = 0; k < 3; ++k) history[sz(k)] = random_positions(rng, k == z ? 1 : B + k, n);
    const auto segment = random_positions(rng, B, n);
    const auto o = run(c, n, z, segment, history);
    const auto b = brute_force(segment, last_b(history, B, n, z), n, c);
    check_against(o, b, c.beta_r);
    CHECK(o.info.d_sp == doctest::Approx(b.d_sp).epsilon(1e-9));
  }
  // T < B: an injective matching into a larger batch; and a larger square case (6! matchings).
  std::mt19937_64 rng(9);
  for (const auto& [n, B, T] : std::vector<std::tuple<int, int, int>>{{3, 4, 2}, {3, 6, 5}, {5, 6, 6}}) {
    CAPTURE(B);
    CAPTURE(T);
    UrlConfig c = tiny_config(3, B);
    std::vector<std::vector<float>> history = {random_positions(rng, B, n), {}, random_positions(rng, B + 2, n)};
    const auto segment = random_positions(rng, T, n);
    const auto o = run(c, n, 1, segment, history);
    check_against(o, brute_force(segment, last_b(history, B, n, 1), n, c), 1.0);
  }
}

TEST_CASE("url: the designed case: k* is the permuted copy and the matching undoes the permutation") {
  const Designed d(21);
  const UrlConfig c = tiny_config(3, d.B);
  const auto o = run(c, d.n, 0, d.segment, d.history);
  const auto b = brute_force(d.segment, last_b(d.history, d.B, d.n, 0), d.n, c);
  check_against(o, b, 1.0);
  CHECK(o.info.nearest_skill == 1);
  CHECK(b.rho == std::vector<int>{1, 2, 0});
  const auto& res = o.reward->last_result();
  REQUIRE(res.matching.size() == 2);
  for (int t = 0; t < 3; ++t) CHECK(res.matching[0][t] == b.rho[sz(t)]);
  for (const float x : o.rewards) CHECK(x < 0.01f);  // near copies
}

TEST_CASE("url: each SPD ablation changes what it should and nothing else") {
  const Designed d(21);
  const UrlConfig base = tiny_config(3, d.B);
  const auto o0 = run(base, d.n, 0, d.segment, d.history);
  const auto costs0 = o0.reward->last_result().costs;

  SUBCASE("beta_r scales the rewards and nothing else") {
    UrlConfig c = base;
    c.beta_r = 10.0;
    const auto o = run(c, d.n, 0, d.segment, d.history);
    for (std::size_t t = 0; t < 3; ++t) CHECK(o.rewards[t] == doctest::Approx(10.0 * o0.rewards[t]).epsilon(1e-6));
    CHECK(o.info.d_sp == doctest::Approx(o0.info.d_sp));
    CHECK(o.info.nearest_skill == o0.info.nearest_skill);
  }
  SUBCASE("sparse_return: the whole S_k* on the last step, the same k*, d_sp and return") {
    UrlConfig c = base;
    c.sparse_return = true;
    const auto o = run(c, d.n, 0, d.segment, d.history);
    check_against(o, brute_force(d.segment, last_b(d.history, d.B, d.n, 0), d.n, c), 1.0);
    CHECK(o.rewards[0] == 0.0f);
    CHECK(o.rewards[1] == 0.0f);
    CHECK(o.rewards[2] == doctest::Approx(o0.info.pseudo_return).epsilon(1e-6));
    CHECK(o.info.d_sp == o0.info.d_sp);
    CHECK(o.info.nearest_skill == o0.info.nearest_skill);
  }
  SUBCASE("no_match: rho(t) = t for the rewards and k*, d_sp still the matched one") {
    UrlConfig c = base;
    c.no_match = true;
    const auto o = run(c, d.n, 0, d.segment, d.history);
    const auto b = brute_force(d.segment, last_b(d.history, d.B, d.n, 0), d.n, c);
    check_against(o, b, 1.0);
    CHECK(b.rho == std::vector<int>{0, 1, 2});
    CHECK(o.info.d_sp == doctest::Approx(o0.info.d_sp).epsilon(1e-12));
    CHECK(o.info.d_sp == doctest::Approx(b.optimal_d_sp).epsilon(1e-9));
    CHECK(o.info.pseudo_return > o0.info.pseudo_return + 0.01);  // the identity is far worse here
  }
  SUBCASE("suboptimal_outer_iterations: the matching from the capped solver, the costs from the full one") {
    UrlConfig c = base;
    c.suboptimal_outer_iterations = 1;
    const auto o = run(c, d.n, 0, d.segment, d.history);
    const auto b = brute_force(d.segment, last_b(d.history, d.B, d.n, 0), d.n, c);
    check_against(o, b, 1.0);
    REQUIRE(o.reward->last_result().costs.size() == costs0.size());
    for (std::size_t k = 0; k < costs0.size(); ++k) CHECK((o.reward->last_result().costs[k] - costs0[k]).cwiseAbs().maxCoeff() == 0.0);
    // The capped solver really is different (one outer step from the product plan).
    const Graph x = graph_of(d.segment.data(), d.n), y = graph_of(d.history[1].data() + 2 * d.n * 2, d.n);
    CHECK(std::abs(direct_gw(x, y, d.n, 0.1, 1, 50, 1e-3, 1e-3) - direct_gw(x, y, d.n, 0.1, 100, 50, 1e-3, 1e-3)) > 1e-4);
  }
  SUBCASE("gw_value Root: square roots of the GW values, matched on the roots") {
    UrlConfig c = base;
    c.gw_value = GwValue::Root;
    const auto o = run(c, d.n, 0, d.segment, d.history);
    check_against(o, brute_force(d.segment, last_b(d.history, d.B, d.n, 0), d.n, c), 1.0);
    for (std::size_t k = 0; k < costs0.size(); ++k)
      CHECK((o.reward->last_result().costs[k] - costs0[k].cwiseSqrt()).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("url: the sub-optimal matching differs from the optimal one where the capped values mislead") {
  // Random small cases until the one-iteration solver picks another matching than the full one
  // (the ablation must be able to change the matching at all).
  const int n = 4, B = 3;
  UrlConfig c = tiny_config(2, B);
  c.suboptimal_outer_iterations = 1;
  UrlConfig full = tiny_config(2, B);
  bool differed = false;
  std::mt19937_64 rng(77);
  for (int rep = 0; rep < 40 && !differed; ++rep) {
    std::vector<std::vector<float>> history = {{}, random_positions(rng, B, n)};
    const auto segment = random_positions(rng, B, n);
    const auto bs = brute_force(segment, last_b(history, B, n, 0), n, c);
    const auto bf = brute_force(segment, last_b(history, B, n, 0), n, full);
    if (bs.rho == bf.rho) continue;
    differed = true;
    const auto o = run(c, n, 0, segment, history);
    check_against(o, bs, 1.0);
    CHECK(o.info.pseudo_return > run(full, n, 0, segment, history).info.pseudo_return);
  }
  CHECK(differed);
}

TEST_CASE("url: SPD declines when T > B or another skill has fewer than B graphs, whatever its own cache") {
  std::mt19937_64 rng(4);
  const int n = 4, B = 3;
  const UrlConfig c = tiny_config(3, B);
  SpdReward r(c, n);
  std::vector<float> rewards(3, -5.0f);
  const auto segment = random_positions(rng, 3, n);
  std::mt19937_64 g(1);
  observe_positions(r, 1, random_positions(rng, B, n), n);
  observe_positions(r, 2, random_positions(rng, B - 1, n), n);
  auto info = r.segment_rewards(0, SegmentView{3, n, segment.data()}, rewards, g);
  CHECK_FALSE(info.rewarded);
  CHECK(info.nearest_skill == -1);
  CHECK(rewards == std::vector<float>(3, -5.0f));
  observe_positions(r, 2, random_positions(rng, 1, n), n);
  info = r.segment_rewards(0, SegmentView{3, n, segment.data()}, rewards, g);
  CHECK(info.rewarded);  // skill 0 itself has no graph: it is not a target
  CHECK(rewards != std::vector<float>(3, -5.0f));

  const auto longer = random_positions(rng, 4, n);
  std::vector<float> r4(4, -5.0f);
  info = r.segment_rewards(0, SegmentView{4, n, longer.data()}, r4, g);
  CHECK_FALSE(info.rewarded);
  CHECK(r4 == std::vector<float>(4, -5.0f));

  CHECK_THROWS_AS(r.segment_rewards(0, SegmentView{3, 3, segment.data()}, rewards, g), std::invalid_argument);
  CHECK_THROWS_AS(r.segment_rewards(0, SegmentView{2, n, segment.data()}, rewards, g), std::invalid_argument);
  CHECK_THROWS_AS(r.segment_rewards(3, SegmentView{3, n, segment.data()}, rewards, g), std::out_of_range);
}

TEST_CASE("url: SPD checkpoints restore the caches; uniform targets are fixed by the seed") {
  std::mt19937_64 rng(8);
  const int n = 4, B = 3;
  UrlConfig c = tiny_config(3, B);
  c.target_sampling = TargetSampling::Uniform;
  SpdReward a(c, n);
  for (int k = 0; k < 3; ++k) observe_positions(a, k, random_positions(rng, 6, n), n);
  const auto segment = random_positions(rng, 3, n);
  std::stringstream s;
  a.save(s);
  SpdReward b(c, n);
  b.load(s);
  std::vector<float> ra(3), rb(3);
  std::mt19937_64 ga(42), gb(42);
  const auto ia = a.segment_rewards(2, SegmentView{3, n, segment.data()}, ra, ga);
  const auto ib = b.segment_rewards(2, SegmentView{3, n, segment.data()}, rb, gb);
  CHECK(ia.rewarded);
  CHECK(ra == rb);
  CHECK(ia.nearest_skill == ib.nearest_skill);
  CHECK(ga == gb);

  // The brute force over the graphs the uniform draw picked (the same draws replayed).
  std::mt19937_64 replay(42);
  std::vector<std::vector<Graph>> picked(3);
  for (int k = 0; k < 2; ++k) {
    std::vector<float> rows;
    a.caches().target_batch(k, B, TargetSampling::Uniform, replay, rows);
    for (int j = 0; j < B; ++j)
      picked[sz(k)].emplace_back(rows.begin() + j * n * n, rows.begin() + (j + 1) * n * n);
  }
  CHECK(replay == ga);
  check_against(Outcome{ia, ra, nullptr}, brute_force_graphs(graphs_of(segment, n), picked, n, c), 1.0);

  SpdReward wrong(tiny_config(4, B), n);
  std::stringstream s2;
  a.save(s2);
  CHECK_THROWS_AS(wrong.load(s2), std::runtime_error);
}

namespace {

// Positions whose graphs mix compact (scale 0.5) and spread (scale 2.5) formations, so that
// under the reference's numerics some pairs collapse to 0 and others do not.
std::vector<float> mixed_positions(std::mt19937_64& rng, int steps, int n) {
  std::vector<float> p;
  std::bernoulli_distribution spread(0.5);
  for (int t = 0; t < steps; ++t) {
    const auto one = random_positions(rng, 1, n, spread(rng) ? 2.5 : 0.5);
    p.insert(p.end(), one.begin(), one.end());
  }
  return p;
}

// The reference's rewards: every (t, k, b) problem of the segment in ONE batch-wide solve of
// the plain transcription (tests/reference_gw.hpp), then the exhaustive matching. per_problem:
// each problem solved alone instead (what per-problem stopping computes).
Brute reference_rewards(const std::vector<float>& segment, const std::vector<std::vector<float>>& targets, int n,
                        const UrlConfig& c, bool per_problem) {
  const auto cur = graphs_of(segment, n);
  std::vector<std::vector<Graph>> tg;
  for (const auto& x : targets) tg.push_back(graphs_of(x, n));
  std::vector<gwot_test::RefProblem> problems;
  for (std::size_t k = 0; k < tg.size(); ++k)
    for (const Graph& x : cur)
      for (const Graph& y : tg[k]) problems.push_back({x.data(), y.data()});
  gwot::BatchedGWOptions o;
  o.beta = c.gw_beta;
  o.outer_iter = c.gw_outer_iterations;
  o.inner_iter = c.gw_inner_iterations;
  o.outer_tol = c.gw_outer_tol;
  o.inner_tol = c.gw_inner_tol;
  std::vector<double> values;
  if (per_problem) {
    for (const auto& pr : problems) values.push_back(gwot_test::reference_batch({pr}, n, n, o)[0]);
  } else {
    values = gwot_test::reference_batch(problems, n, n, o);
  }
  std::vector<Costs> costs(tg.size());
  std::size_t at = 0;
  for (std::size_t k = 0; k < tg.size(); ++k)
    for (std::size_t t = 0; t < cur.size() && !tg[k].empty(); ++t) {
      if (t == 0) costs[k].assign(cur.size(), std::vector<double>(tg[k].size()));
      for (std::size_t b = 0; b < tg[k].size(); ++b) costs[k][t][b] = values[at++];
    }
  return brute_force_costs(costs, costs, int(cur.size()), c);
}

}  // namespace

TEST_CASE("url: under url.gw_numerics = reference the rewards are the reference algorithm's, collapsed pairs included") {
  int collapsed = 0, differ = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    CAPTURE(seed);
    std::mt19937_64 rng(100 + seed);
    const int n = 4, B = 3, z = int(seed % 3);
    UrlConfig c = tiny_config(3, B);
    c.gw_numerics = GwNumerics::Reference;
    std::vector<std::vector<float>> history(3);
    for (int k = 0; k < 3; ++k) history[sz(k)] = mixed_positions(rng, k == z ? 1 : B, n);
    const auto segment = mixed_positions(rng, B, n);
    const auto targets = last_b(history, B, n, z);
    for (const auto stopping : {GwStopping::BatchWide, GwStopping::PerProblem}) {
      CAPTURE(int(stopping));
      c.gw_stopping = stopping;
      const auto o = run(c, n, z, segment, history);
      const auto ref = reference_rewards(segment, targets, n, c, stopping == GwStopping::PerProblem);
      check_against(o, ref, c.beta_r, 1e-7);
      CHECK(o.info.d_sp == doctest::Approx(ref.d_sp).epsilon(1e-6).scale(1e-9));
      // The other stopping rule's values are not these: the key reaches the solver.
      const auto other = reference_rewards(segment, targets, n, c, stopping != GwStopping::PerProblem);
      for (const auto& row : o.reward->last_result().costs)
        for (Eigen::Index e = 0; e < row.size(); ++e) collapsed += row.data()[e] < 1e-9;
      for (std::size_t t = 0; t < ref.rewards.size(); ++t)
        differ += std::abs(other.rewards[t] - ref.rewards[t]) > 1e-6 * (1.0 + std::abs(ref.rewards[t]));
    }
    // Safe numerics on the same data give other values (the key reaches the solver).
    c.gw_numerics = GwNumerics::Safe;
    c.gw_stopping = GwStopping::PerProblem;
    const auto safe = run(c, n, z, segment, history);
    check_against(safe, brute_force(segment, targets, n, c), c.beta_r);
  }
  CHECK(collapsed > 0);  // the data does exercise the collapse
  CHECK(differ > 0);     // and the two stopping rules are told apart
}

TEST_CASE("url: url.gw_numerics decides whether a spread formation earns its GW value or 0") {
  // Skill 1 holds a unit-square formation, skill 2 a square of side 3: under Safe numerics the
  // segment (squares of side 0.6) is nearer skill 1; under the reference's, skill 2's graphs
  // collapse against it (d_gw = 0), so skill 2 is "nearest" and the rewards are 0.
  const int n = 4, B = 3;
  auto squares = [](int steps, float side) {
    std::vector<float> p;
    for (int t = 0; t < steps; ++t)
      for (const float v : {0.f, 0.f, side, 0.f, side, side, 0.f, side}) p.push_back(v + 0.01f * float(t));
    return p;
  };
  const std::vector<std::vector<float>> history = {{}, squares(B, 1.0f), squares(B, 3.0f)};
  UrlConfig c = tiny_config(3, B);
  const auto safe = run(c, n, 0, squares(B, 0.6f), history);
  c.gw_numerics = GwNumerics::Reference;
  const auto ref = run(c, n, 0, squares(B, 0.6f), history);
  CHECK(safe.info.nearest_skill == 1);
  CHECK(safe.info.d_sp > 0.1);
  CHECK(ref.info.nearest_skill == 2);
  CHECK(ref.info.d_sp < 1e-8);
  for (const float r : ref.rewards) CHECK(r < 1e-8f);
}

TEST_CASE("url: url.graph_scale = mean_distance makes the rewards blind to the size of a formation") {
  std::mt19937_64 rng(77);
  const int n = 4, B = 3;
  std::vector<std::vector<float>> history = {{}, random_positions(rng, B, n), random_positions(rng, B, n, 1.7)};
  const auto segment = random_positions(rng, B, n);
  auto scaled = [](std::vector<float> p, float f) {
    for (float& x : p) x *= f;
    return p;
  };
  UrlConfig c = tiny_config(3, B);
  c.graph_scale = GraphScale::MeanDistance;
  const auto a = run(c, n, 0, segment, history);
  const auto b = run(c, n, 0, scaled(segment, 2.5f), {{}, scaled(history[1], 0.4f), scaled(history[2], 3.0f)});
  REQUIRE(a.info.rewarded);
  CHECK(a.info.nearest_skill == b.info.nearest_skill);
  for (std::size_t t = 0; t < a.rewards.size(); ++t) CHECK(b.rewards[t] == doctest::Approx(a.rewards[t]).epsilon(1e-4));
  // It is the brute force on graphs divided by their mean distance by hand.
  auto divided = [n](const std::vector<float>& pos) {
    std::vector<Graph> out;
    for (Graph g : graphs_of(pos, n)) {
      std::vector<float> f(g.begin(), g.end());
      divide_by_mean_distance(f, n);
      out.emplace_back(f.begin(), f.end());
    }
    return out;
  };
  const auto t = last_b(history, B, n, 0);
  check_against(a, brute_force_graphs(divided(segment), {{}, divided(t[1]), divided(t[2])}, n, c), 1.0);
  // Without it the sizes count.
  c.graph_scale = GraphScale::None;
  const auto plain = run(c, n, 0, scaled(segment, 2.5f), {{}, scaled(history[1], 0.4f), scaled(history[2], 3.0f)});
  CHECK(std::abs(plain.info.d_sp - b.info.d_sp) > 0.1 * b.info.d_sp);
}
