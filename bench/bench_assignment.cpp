// Benchmarks of gwot::linear_sum_assignment (Auto, i.e. LAPJV on these square finite
// matrices) and of the SAP solver, on three classes of n x n costs with fixed seeds:
//   uniform    U[0, 1) reals,
//   int100     integers 1..100 stored as double (many ties),
//   geometric  Euclidean distances between two sets of n uniform points of the unit square.
// The optimal cost is reported as a counter so that runs can be compared with peers.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "gwot/assignment.hpp"

namespace {

using Mat = gwot::Matrix<double>;

enum Kind { Uniform, Int100, Geometric };

Mat make_cost(Kind kind, gwot::Index n) {
  std::mt19937_64 rng(1000003u * unsigned(kind) + unsigned(n));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_int_distribution<int> i100(1, 100);
  Mat c(n, n);
  if (kind == Geometric) {
    Mat a(n, 2), b(n, 2);
    for (gwot::Index i = 0; i < n; ++i) a.row(i) << u01(rng), u01(rng);
    for (gwot::Index i = 0; i < n; ++i) b.row(i) << u01(rng), u01(rng);
    for (gwot::Index i = 0; i < n; ++i)
      for (gwot::Index j = 0; j < n; ++j) c(i, j) = (a.row(i) - b.row(j)).norm();
  } else {
    for (gwot::Index i = 0; i < n; ++i)
      for (gwot::Index j = 0; j < n; ++j)
        c(i, j) = kind == Uniform ? u01(rng) : double(i100(rng));
  }
  return c;
}

const Mat& cached_cost(Kind kind, gwot::Index n) {
  static std::map<std::pair<int, gwot::Index>, Mat> cache;
  auto it = cache.find({int(kind), n});
  if (it == cache.end()) it = cache.emplace(std::make_pair(int(kind), n), make_cost(kind, n)).first;
  return it->second;
}

void run(benchmark::State& state, Kind kind, gwot::AssignmentAlgorithm algo) {
  const gwot::Index n = state.range(0);
  const Mat& c = cached_cost(kind, n);
  gwot::AssignmentOptions o;
  o.algorithm = algo;
  double cost = 0.0;
  for (auto _ : state) {
    const gwot::AssignmentResult r = gwot::linear_sum_assignment(c, o);
    if (!r.optimal()) state.SkipWithError("assignment not optimal");
    cost = r.cost;
    benchmark::DoNotOptimize(r.row_to_col.data());
  }
  state.counters["n"] = double(n);
  state.counters["cost"] = cost;
}

void BM_lsa_uniform(benchmark::State& s) { run(s, Uniform, gwot::AssignmentAlgorithm::Auto); }
void BM_lsa_int100(benchmark::State& s) { run(s, Int100, gwot::AssignmentAlgorithm::Auto); }
void BM_lsa_geometric(benchmark::State& s) { run(s, Geometric, gwot::AssignmentAlgorithm::Auto); }
void BM_sap_uniform(benchmark::State& s) {
  run(s, Uniform, gwot::AssignmentAlgorithm::ShortestAugmentingPath);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {100, 250, 500, 1000, 2000, 4000}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_lsa_uniform)->Apply(sizes);
BENCHMARK(BM_lsa_int100)->Apply(sizes);
BENCHMARK(BM_lsa_geometric)->Apply(sizes);
BENCHMARK(BM_sap_uniform)->Arg(100)->Arg(250)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);
