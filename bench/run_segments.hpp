#pragma once
// What the SPD reward benchmarks on a trained run share (spd_reward_stopping,
// spd_reward_precision): the greedy episodes of the run's skills as synergy graphs, and every
// segment the pretraining loop would reward: an episode's T graphs of skill z against the
// graphs of the same episode index of each other skill (B >= T each).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gwot/graph_set.hpp>

#include "cli/env_factory.hpp"
#include "cli/trained_run.hpp"
#include "url/greedy_play.hpp"
#include "url/synergy_graph.hpp"

namespace spd::bench {

// RUN_DIR [EPISODES_PER_SKILL=10] [DSP_REPEATS=20]; usage printed (and usage = true) when wrong.
struct RunArgs {
  std::string run;
  int episodes = 10, repeats = 20;
  bool usage = false;
};
inline RunArgs run_args(int argc, char** argv) {
  RunArgs a;
  if (argc >= 2) a.run = argv[1];
  if (argc > 2) a.episodes = std::atoi(argv[2]);
  if (argc > 3) a.repeats = std::atoi(argv[3]);
  if (argc < 2 || argc > 4 || a.episodes < 1 || a.repeats < 1) {
    std::fprintf(stderr, "usage: %s RUN_DIR [EPISODES_PER_SKILL=10 (>= 1)] [DSP_REPEATS=20 (>= 1)]\n", argv[0]);
    a.usage = true;
  }
  return a;
}

struct RunSegments {
  cli::TrainedRun run;
  url::EvaluationData data;
  int skills = 0, nodes = 0;
  std::vector<std::vector<double>> graphs;  // per skill: steps x nodes x nodes
};

inline RunSegments load_run_segments(const std::string& dir, int episodes) {
  RunSegments s{cli::load_trained_run(dir), {}, 0, 0, {}};
  s.data = url::collect_greedy_samples(
      s.run.policies, [&s](std::uint64_t seed) { return cli::make_env(s.run.config, seed); }, episodes, 1, 1);
  s.skills = static_cast<int>(s.data.skills.size());
  s.nodes = s.data.nodes;
  s.graphs.resize(s.data.skills.size());
  for (int z = 0; z < s.skills; ++z) {
    const auto& sk = s.data.skills[std::size_t(z)];
    std::vector<float> g;
    url::segment_graphs(url::euclidean_synergy, {sk.steps(), s.nodes, sk.positions.data()}, g);
    s.graphs[std::size_t(z)].assign(g.begin(), g.end());
  }
  std::printf("run %s (%s): %d skills, %d greedy episodes each\n", dir.c_str(), s.run.algorithm.c_str(), s.skills,
              episodes);
  return s;
}

// fn(z, T, current, others) for every rewardable segment.
template <class Fn>
void for_each_segment(const RunSegments& s, Fn fn) {
  const auto nn = static_cast<std::size_t>(s.nodes) * static_cast<std::size_t>(s.nodes);
  for (int z = 0; z < s.skills; ++z) {
    const auto& sz = s.data.skills[std::size_t(z)];
    for (int e = 0; e < sz.episodes(); ++e) {
      const int b0 = sz.episode_begin[std::size_t(e)], T = sz.episode_begin[std::size_t(e) + 1] - b0;
      std::vector<gwot::GraphBatch<double>> others;
      bool usable = true;
      for (int k = 0; k < s.skills; ++k) {
        if (k == z) continue;
        const auto& sk = s.data.skills[std::size_t(k)];
        const int c0 = sk.episode_begin[std::size_t(e)], B = sk.episode_begin[std::size_t(e) + 1] - c0;
        usable = usable && B >= T;
        others.push_back({s.graphs[std::size_t(k)].data() + std::size_t(c0) * nn, B, s.nodes});
      }
      if (!usable) continue;
      fn(z, T, gwot::GraphBatch<double>{s.graphs[std::size_t(z)].data() + std::size_t(b0) * nn, T, s.nodes}, others);
    }
  }
}

}  // namespace spd::bench
