// Benchmarks of exact OT (gwot::emd): 2-D Gaussian point clouds with squared Euclidean cost,
// uniform and random histograms, cold solves and warm-started sequences of slowly changing
// costs (the pattern of conditional-gradient Gromov-Wasserstein).
//
//   bench_emd --benchmark_filter=Cold/1000
#include <benchmark/benchmark.h>

#include <random>

#include "gwot/emd.hpp"

namespace {

using gwot::Index;
using gwot::Matrix;
using gwot::Vector;

struct Problem {
  Vector<double> a, b;
  Matrix<double> M;
};

Problem make_problem(Index n, bool random_weights, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.1, 1.1);
  Matrix<double> x(n, 2), y(n, 2);
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < 2; ++k) {
      x(i, k) = N(rng);
      y(i, k) = N(rng) + 0.5;
    }
  Problem p;
  p.M.resize(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) p.M(i, j) = (x.row(i) - y.row(j)).squaredNorm();
  p.a.resize(n);
  p.b.resize(n);
  for (Index i = 0; i < n; ++i) {
    p.a[i] = random_weights ? U(rng) : 1.0;
    p.b[i] = random_weights ? U(rng) : 1.0;
  }
  p.a /= p.a.sum();
  p.b /= p.b.sum();
  return p;
}

void run_cold(benchmark::State& state, bool random_weights) {
  const Index n = state.range(0);
  const Problem p = make_problem(n, random_weights, unsigned(n));
  gwot::EmdOptions opt;
  opt.max_iter = 0;
  opt.dense_plan = false;
  Index pivots = 0;
  for (auto _ : state) {
    auto r = gwot::emd(p.a, p.b, p.M, opt);
    pivots = r.iterations;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["pivots"] = double(pivots);
}

void BM_EmdColdUniform(benchmark::State& state) { run_cold(state, false); }
void BM_EmdColdRandom(benchmark::State& state) { run_cold(state, true); }

void BM_EmdColdFloat(benchmark::State& state) {
  const Index n = state.range(0);
  const Problem p = make_problem(n, true, unsigned(n));
  const Vector<float> a = p.a.cast<float>(), b = p.b.cast<float>();
  const Matrix<float> M = p.M.cast<float>();
  gwot::EmdOptions opt;
  opt.max_iter = 0;
  opt.dense_plan = false;
  for (auto _ : state) {
    auto r = gwot::emd(a, b, M, opt);
    benchmark::DoNotOptimize(r.cost);
  }
}

// A sequence of `steps` cost matrices M_k = M + k * noise (relative step 1e-2 of the cost
// scale), solved cold each time or by one EmdSolver that warm-starts from the previous basis.
std::vector<Matrix<double>> perturbed_sequence(const Problem& p, int steps, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  const double s = 1e-2 * p.M.mean();
  std::vector<Matrix<double>> seq;
  Matrix<double> M = p.M;
  for (int k = 0; k < steps; ++k) {
    seq.push_back(M);
    for (Index i = 0; i < M.rows(); ++i)
      for (Index j = 0; j < M.cols(); ++j) M(i, j) += s * N(rng);
  }
  return seq;
}

constexpr int kSteps = 10;

// One timed pass solves the kSteps costs of the sequence with make_solve(p, opt)'s solver, made
// inside the timed loop: a fresh emd per cost (cold) or one EmdSolver kept across them (warm).
template <class MakeSolve>
void time_sequence(benchmark::State& state, MakeSolve make_solve) {
  const Index n = state.range(0);
  const Problem p = make_problem(n, true, unsigned(n) + 1);
  const auto seq = perturbed_sequence(p, kSteps, 7);
  gwot::EmdOptions opt;
  opt.max_iter = 0;
  opt.dense_plan = false;
  Index pivots = 0;
  for (auto _ : state) {
    auto solve = make_solve(p, opt);
    pivots = 0;
    for (const auto& M : seq) {
      auto r = solve(M);
      pivots += r.iterations;
      benchmark::DoNotOptimize(r.cost);
    }
  }
  state.counters["pivots"] = double(pivots);
}

void BM_EmdSequenceCold(benchmark::State& state) {
  time_sequence(state, [](const Problem& p, const gwot::EmdOptions& opt) {
    return [&a = p.a, &b = p.b, opt](const Matrix<double>& M) { return gwot::emd(a, b, M, opt); };
  });
}

void BM_EmdSequenceWarm(benchmark::State& state) {
  time_sequence(state, [](const Problem& p, const gwot::EmdOptions& opt) {
    return [solver = gwot::EmdSolver<double>(p.a, p.b, opt)](const Matrix<double>& M) mutable {
      return solver.solve(M);
    };
  });
}

}  // namespace

BENCHMARK(BM_EmdColdUniform)->Arg(100)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EmdColdRandom)->Arg(100)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EmdColdFloat)->Arg(500)->Arg(2000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EmdSequenceCold)->Arg(250)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EmdSequenceWarm)->Arg(250)->Arg(1000)->Unit(benchmark::kMillisecond);
