// Would computing SPD's rewards in float instead of double pay (issue 15's float32 synergy
// graphs)? On the
// greedy episodes of a trained run's skills, every segment the pretraining loop would reward is
// solved with the run's GW settings (numerics, stopping) in double and in float, from the same
// graphs (cached as float in both: the caches hold floats). Reported: nearest skills, per-step
// reward differences, the logged matched sum S_k* (d_sp of the metrics), the d_sp metric in both
// precisions (same draws), and the time per segment on one thread, side by side.
// docs/unsupervised-rewards.md ("GW precision") records the numbers.
//   spd_reward_precision RUN_DIR [EPISODES_PER_SKILL=10] [DSP_REPEATS=20]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "run_segments.hpp"
#include "url/spd_reward.hpp"

int main(int argc, char** argv) try {
  const spd::bench::RunArgs args = spd::bench::run_args(argc, argv);
  if (args.usage) return 2;
  const int repeats = args.repeats;
  const spd::bench::RunSegments segs = spd::bench::load_run_segments(args.run, args.episodes);
  gwot::GraphSetOptions o = spd::url::spd_graph_set_options(segs.run.config.url);
  o.gw.num_threads = 1;
  std::printf("GW settings of the run: numerics %s, stopping %s\n", std::string(gwot::to_string(o.gw.numerics)).c_str(),
              std::string(gwot::to_string(o.gw.stopping)).c_str());

  double seconds_d = 0.0, seconds_f = 0.0, sum_abs = 0.0, sum_reward = 0.0, max_rel = 0.0;
  double dsp_d = 0.0, dsp_f = 0.0;
  long long segments = 0, nearest_same = 0, steps = 0;
  spd::bench::for_each_segment(segs, [&](int, int T, const gwot::GraphBatch<double>& cur,
                                          const std::vector<gwot::GraphBatch<double>>& others) {
    // The float side from the same (float-cached, hence exactly representable) values.
    std::vector<float> cf(cur.data, cur.data + std::size_t(T) * std::size_t(cur.n) * std::size_t(cur.n));
    std::vector<std::vector<float>> of;
    std::vector<gwot::GraphBatch<float>> ob;
    for (const auto& b : others) of.emplace_back(b.data, b.data + std::size_t(b.count) * std::size_t(b.n) * std::size_t(b.n));
    for (std::size_t k = 0; k < others.size(); ++k) ob.push_back({of[k].data(), others[k].count, others[k].n});
    auto t0 = std::chrono::steady_clock::now();
    const auto d = gwot::graph_set_discrepancy(cur, others, o);
    auto t1 = std::chrono::steady_clock::now();
    const auto f = gwot::graph_set_discrepancy(gwot::GraphBatch<float>{cf.data(), T, cur.n}, ob, o);
    auto t2 = std::chrono::steady_clock::now();
    seconds_d += std::chrono::duration<double>(t1 - t0).count();
    seconds_f += std::chrono::duration<double>(t2 - t1).count();
    ++segments;
    nearest_same += d.nearest == f.nearest ? 1 : 0;
    dsp_d += d.discrepancy;
    dsp_f += f.discrepancy;
    for (int t = 0; t < T; ++t) {
      const double diff = std::abs(d.per_graph[t] - double(f.per_graph[t]));
      sum_abs += diff;
      sum_reward += std::abs(d.per_graph[t]);
      max_rel = std::max(max_rel, diff / std::max(std::abs(d.per_graph[t]), 1e-6));
      ++steps;
    }
  });
  std::printf("rewarded segments %lld (%lld steps): nearest skill equal in %lld\n", segments, steps, nearest_same);
  std::printf("per-step rewards: mean |difference| / mean reward = %.3g, largest relative difference %.3g "
              "(of max(|reward|, 1e-6))\n", sum_abs / std::max(sum_reward, 1e-12), max_rel);
  std::printf("logged S_k* summed over segments: double %.8g, float %.8g (relative %.3g)\n", dsp_d, dsp_f,
              std::abs(dsp_d - dsp_f) / std::max(dsp_d, 1e-12));
  std::printf("time per segment (1 thread): double %.2f ms, float %.2f ms (%.2fx)\n", 1e3 * seconds_d / double(segments),
              1e3 * seconds_f / double(segments), seconds_d / std::max(seconds_f, 1e-12));

  // The d_sp metric in both precisions, the same draws.
  std::vector<std::vector<float>> fgraphs;
  std::vector<gwot::GraphBatch<float>> fsets;
  std::vector<gwot::GraphBatch<double>> dsets;
  for (int z = 0; z < segs.skills; ++z) {
    const auto& g = segs.graphs[std::size_t(z)];
    fgraphs.emplace_back(g.begin(), g.end());
  }
  for (int z = 0; z < segs.skills; ++z) {
    const int count = segs.data.skills[std::size_t(z)].steps();
    fsets.push_back({fgraphs[std::size_t(z)].data(), count, segs.nodes});
    dsets.push_back({segs.graphs[std::size_t(z)].data(), count, segs.nodes});
  }
  gwot::DspMetricOptions m;
  m.subset = 25;
  m.repeats = repeats;
  m.seed = 7;
  m.set = o;
  const auto md = gwot::dsp_metric(dsets, m), mf = gwot::dsp_metric(fsets, m);
  double worst = 0.0;
  for (int z = 0; z < segs.skills; ++z)
    worst = std::max(worst, std::abs(md.per_set_mean[z] - mf.per_set_mean[z]) /
                                std::max(std::abs(md.per_set_mean[z]), 1e-3 * md.mean));
  std::printf("d_sp (%d draws of 25): double %.8g, float %.8g; largest per-skill relative difference %.3g\n", repeats,
              md.mean, mf.mean, worst);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "spd_reward_precision: %s\n", e.what());
  return 1;
}
