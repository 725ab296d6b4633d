// Does the stopping rule of the batched GW solver change SPD's rewards under the reference's
// numerics? The reference iterates its whole [K, T, B] batch until every problem has converged
// (batch-wide); gwot can stop each problem on its own tolerance (per-problem), which is ~25x
// faster. On the greedy episodes of a trained run's skills, every episode of every skill is
// rewarded as the pretraining loop does (its T graphs against the B = T graphs of the same
// episode index of each other skill) under both stopping rules, and the d_sp metric is drawn
// under both. Reported: per-step reward differences, matched sums, nearest skills, collapsed
// pairs (value <= 1e-9 where Safe numerics give more) and the time per episode.
// docs/unsupervised-rewards.md ("GW numerics") records the numbers.
//   spd_reward_stopping RUN_DIR [EPISODES_PER_SKILL=10] [DSP_REPEATS=20]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <gwot/graph_set.hpp>

#include "run_segments.hpp"

namespace {

using gwot::BatchedNumerics;
using gwot::BatchedStopping;

gwot::GraphSetOptions options(BatchedNumerics numerics, BatchedStopping stopping) {
  gwot::GraphSetOptions o;
  o.gw.numerics = numerics;
  o.gw.stopping = stopping;
  o.gw.num_threads = 1;
  return o;
}

struct Totals {
  double seconds = 0.0;
  long long collapsed = 0, problems = 0;
};

}  // namespace

int main(int argc, char** argv) try {
  const spd::bench::RunArgs args = spd::bench::run_args(argc, argv);
  if (args.usage) return 2;
  const int repeats = args.repeats;
  const spd::bench::RunSegments segs = spd::bench::load_run_segments(args.run, args.episodes);
  const auto& data = segs.data;
  const auto& graphs = segs.graphs;
  const int Z = segs.skills, n = segs.nodes;

  // Rewards of every (skill, episode) under both stopping rules, reference numerics; Safe for
  // the collapse count.
  const auto per_problem = options(BatchedNumerics::Reference, BatchedStopping::PerProblem);
  const auto batch_wide = options(BatchedNumerics::Reference, BatchedStopping::BatchWide);
  const auto safe = options(BatchedNumerics::Safe, BatchedStopping::PerProblem);
  double max_reward_abs = 0.0, max_dsp_rel = 0.0, sum_abs_diff = 0.0, sum_reward = 0.0;
  double dsp_pp = 0.0, dsp_bw = 0.0, worst_gap = 0.0;
  long long segments = 0, nearest_same = 0, steps = 0;
  Totals pp, bw;
  spd::bench::for_each_segment(segs, [&](int, int T, const gwot::GraphBatch<double>& cur,
                                          const std::vector<gwot::GraphBatch<double>>& others) {
      auto timed = [&](const gwot::GraphSetOptions& o, Totals* t) {
        const auto start = std::chrono::steady_clock::now();
        auto r = gwot::graph_set_discrepancy(cur, others, o);
        if (t) t->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return r;
      };
      const auto a = timed(per_problem, &pp), b = timed(batch_wide, &bw), s = timed(safe, nullptr);
      ++segments;
      dsp_pp += a.discrepancy;
      dsp_bw += b.discrepancy;
      if (a.nearest == b.nearest) {
        ++nearest_same;
      } else {
        // How close the two choices were: their matched sums under batch-wide stopping, relative
        // to the segment's mean matched sum over all other skills.
        const double gap = std::abs(b.matched_sum[a.nearest] - b.matched_sum[b.nearest]) /
                           std::max(b.matched_sum.mean(), 1e-12);
        worst_gap = std::max(worst_gap, gap);
      }
      for (int t = 0; t < T; ++t) {
        const double diff = std::abs(a.per_graph[t] - b.per_graph[t]);
        max_reward_abs = std::max(max_reward_abs, diff);
        sum_abs_diff += diff;
        sum_reward += std::abs(b.per_graph[t]);
        ++steps;
      }
      for (std::size_t k = 0; k < a.costs.size(); ++k) {
        pp.collapsed += ((a.costs[k].array() <= 1e-9) && (s.costs[k].array() > 1e-9)).count();
        bw.collapsed += ((b.costs[k].array() <= 1e-9) && (s.costs[k].array() > 1e-9)).count();
        pp.problems += a.costs[k].size();
        bw.problems += b.costs[k].size();
      }
  });
  std::printf("rewarded segments %lld (%lld steps): nearest skill equal in %lld\n", segments, steps, nearest_same);
  std::printf("  where they differ, the two skills' matched sums (batch-wide) differ by at most %.3g of the "
              "segment's mean matched sum\n", worst_gap);
  std::printf("logged d_sp (S_k*) summed over segments: per_problem %.6g, batch_wide %.6g (relative %.3g)\n", dsp_pp,
              dsp_bw, std::abs(dsp_pp - dsp_bw) / std::max(dsp_bw, 1e-12));
  std::printf("per-step rewards: mean |difference| / mean reward = %.3g, max |difference| = %.3g\n",
              sum_abs_diff / std::max(sum_reward, 1e-12), max_reward_abs);
  std::printf("collapsed pairs: per_problem %.2f %%, batch_wide %.2f %% (of %lld problems)\n",
              100.0 * double(pp.collapsed) / double(pp.problems), 100.0 * double(bw.collapsed) / double(bw.problems),
              pp.problems);
  std::printf("time per segment (1 thread): per_problem %.2f ms, batch_wide %.2f ms (%.1fx)\n",
              1e3 * pp.seconds / double(segments), 1e3 * bw.seconds / double(segments), bw.seconds / pp.seconds);

  // d_sp (float graphs, as spd_app evaluate) under both stopping rules, the same draws.
  std::vector<std::vector<float>> fgraphs(graphs.size());
  std::vector<gwot::GraphBatch<float>> sets;
  for (int z = 0; z < Z; ++z) {
    fgraphs[std::size_t(z)].assign(graphs[std::size_t(z)].begin(), graphs[std::size_t(z)].end());
    sets.push_back({fgraphs[std::size_t(z)].data(), data.skills[std::size_t(z)].steps(), n});
  }
  gwot::DspMetricOptions d;
  d.subset = 25;
  d.repeats = repeats;
  d.seed = 7;
  d.set = per_problem;
  d.compare_gw = batch_wide.gw;
  const auto start = std::chrono::steady_clock::now();
  const auto m = gwot::dsp_metric(sets, d);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Skills whose d_sp is below 1e-3 of the mean would make a relative difference meaningless.
  for (int z = 0; z < Z; ++z)
    max_dsp_rel = std::max(max_dsp_rel, std::abs(m.per_set_mean[z] - m.compare_per_set_mean[z]) /
                                            std::max(std::abs(m.compare_per_set_mean[z]), 1e-3 * m.compare_mean));
  std::printf("d_sp (reference numerics, %d draws of 25): per_problem %.6g, batch_wide %.6g; largest per-skill "
              "difference %.3g of that skill's d_sp (or of 1e-3 d_sp); pairs <= 1e-9 under one rule only: "
              "%lld / %lld of %lld (%.1f s both)\n",
              repeats, m.mean, m.compare_mean, max_dsp_rel, static_cast<long long>(m.collapsed),
              static_cast<long long>(m.compare_collapsed), static_cast<long long>(m.problems), secs);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "spd_reward_stopping: %s\n", e.what());
  return 1;
}
