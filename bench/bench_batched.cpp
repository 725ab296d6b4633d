// SPD's hot path: the pseudo-rewards of one episode. One skill's T = 50 synergy graphs against
// B = 50 graphs of each of the K other skills (MPE: K = 9, football: K = 19), 4 nodes each;
// also the batched solver alone on the same problems and the machine's measured peak for the
// FLOP/s ratio.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include <omp.h>

#include "gwot/batched.hpp"
#include "gwot/graph_set.hpp"

namespace {

// Distance graphs of random 2-D configurations of 4 entities in the MPE arena.
std::vector<double> graphs(gwot::Index count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> g(std::size_t(count * 16));
  for (gwot::Index c = 0; c < count; ++c) {
    double x[4], y[4];
    for (int i = 0; i < 4; ++i) {
      x[i] = U(rng);
      y[i] = U(rng);
    }
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) g[std::size_t(c * 16 + i * 4 + j)] = std::hypot(x[i] - x[j], y[i] - y[j]);
  }
  return g;
}

template <class S>
void BM_EpisodeRewards(benchmark::State& state) {
  const int K = int(state.range(0)), T = 50, B = 50;
  const bool reference = state.range(1) != 0;
  const auto cur_d = graphs(T, 1);
  const std::vector<S> cur(cur_d.begin(), cur_d.end());
  std::vector<std::vector<S>> sets;
  std::vector<gwot::GraphBatch<S>> others;
  for (int k = 0; k < K; ++k) {
    const auto g = graphs(B, unsigned(100 + k));
    sets.emplace_back(g.begin(), g.end());
  }
  for (int k = 0; k < K; ++k) others.push_back({sets[std::size_t(k)].data(), B, 4});
  gwot::GraphSetOptions o;
  if (reference) {
    o.gw.stopping = gwot::BatchedStopping::BatchWide;
    o.gw.numerics = gwot::BatchedNumerics::Reference;
  }
  double flops = 0, problems = 0;
  for (auto _ : state) {
    const auto r = gwot::graph_set_discrepancy(gwot::GraphBatch<S>{cur.data(), T, 4}, others, o);
    flops += r.flops;
    problems += double(r.problems);
    benchmark::DoNotOptimize(r.per_graph.data());
  }
  state.counters["problems_per_s"] = benchmark::Counter(problems, benchmark::Counter::kIsRate);
  state.counters["FLOP_per_s"] = benchmark::Counter(flops, benchmark::Counter::kIsRate);
}

// The batched solver alone on the same problems (all pairs of the T current graphs and the
// K * B others, per-problem mode): the episode's cost without the K assignments.
template <class S>
void BM_BatchedAllPairs(benchmark::State& state) {
  const int K = int(state.range(0)), T = 50, B = 50;
  const auto cur_d = graphs(T, 1);
  const std::vector<S> cur(cur_d.begin(), cur_d.end());
  std::vector<S> all;
  for (int k = 0; k < K; ++k) {
    const auto g = graphs(B, unsigned(100 + k));
    all.insert(all.end(), g.begin(), g.end());
  }
  double flops = 0, problems = 0;
  for (auto _ : state) {
    const auto r = gwot::batched_gw_all_pairs(gwot::GraphBatch<S>{cur.data(), T, 4}, gwot::GraphBatch<S>{all.data(), K * B, 4});
    flops += r.flops;
    problems += double(r.values.size());
    benchmark::DoNotOptimize(r.values.data());
  }
  state.counters["problems_per_s"] = benchmark::Counter(problems, benchmark::Counter::kIsRate);
  state.counters["FLOP_per_s"] = benchmark::Counter(flops, benchmark::Counter::kIsRate);
}

// Peak double / float FMA throughput of this machine on all OpenMP threads: independent
// accumulator chains of fixed-size Eigen arrays (one SIMD register each).
template <class S>
void BM_PeakFMA(benchmark::State& state) {
  constexpr int W = sizeof(S) == 8 ? 8 : 16;
  using Lane = Eigen::Array<S, W, 1>;
  const long reps = 1 << 22;
  double flops = 0;
  for (auto _ : state) {
    double sink = 0;
#pragma omp parallel reduction(+ : sink)
    {
      Lane a0 = Lane::Constant(S(1)), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0;
      const Lane x = Lane::Constant(S(0.999999)), y = Lane::Constant(S(1e-7));
      for (long r = 0; r < reps; ++r) {
        a0 = a0 * x + y; a1 = a1 * x + y; a2 = a2 * x + y; a3 = a3 * x + y;
        a4 = a4 * x + y; a5 = a5 * x + y; a6 = a6 * x + y; a7 = a7 * x + y;
        benchmark::DoNotOptimize(a0);
      }
      sink += double((a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7).sum());
    }
    benchmark::DoNotOptimize(sink);
    flops += double(omp_get_max_threads()) * double(reps) * 8.0 * 2.0 * W;
  }
  state.counters["FLOP_per_s"] = benchmark::Counter(flops, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_EpisodeRewards<double>)->ArgNames({"K", "reference"})->Args({9, 0})->Args({9, 1})->Args({19, 0})->Args({19, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EpisodeRewards<float>)->ArgNames({"K", "reference"})->Args({9, 0})->Args({9, 1})->Args({19, 0})->Args({19, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BatchedAllPairs<double>)->ArgNames({"K"})->Arg(9)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BatchedAllPairs<float>)->ArgNames({"K"})->Arg(9)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PeakFMA<double>)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PeakFMA<float>)->Unit(benchmark::kMillisecond)->UseRealTime();
