// Sinkhorn-Knopp benchmarks: kernel and log-domain modes, float and double, n = 250 .. 4000.
// Each benchmark runs a fixed number of iterations (tol = 0) so the time per iteration is
// comparable across sizes and with POT (bench/peers/run_peers.py).
#include <benchmark/benchmark.h>

#include <random>

#include "gwot/sinkhorn.hpp"

namespace {

template <class S>
struct Problem {
  gwot::Vector<S> a, b;
  gwot::Matrix<S> M;
};

// Two 2-D Gaussian clouds, squared Euclidean cost normalised by its maximum, uniform weights.
template <class S>
Problem<S> make_problem(gwot::Index n) {
  std::mt19937 rng(1234);
  std::normal_distribution<double> N(0.0, 1.0);
  gwot::Matrix<double> x(n, 2), y(n, 2);
  for (gwot::Index i = 0; i < n; ++i) {
    x(i, 0) = N(rng);
    x(i, 1) = N(rng);
    y(i, 0) = N(rng) + 1.0;
    y(i, 1) = N(rng);
  }
  gwot::Matrix<double> M(n, n);
  for (gwot::Index i = 0; i < n; ++i)
    for (gwot::Index j = 0; j < n; ++j) M(i, j) = (x.row(i) - y.row(j)).squaredNorm();
  M /= M.maxCoeff();
  Problem<S> p;
  p.a = gwot::Vector<S>::Constant(n, S(1) / S(n));
  p.b = p.a;
  p.M = M.cast<S>();
  return p;
}

template <class S>
void BM_Sinkhorn(benchmark::State& state, gwot::SinkhornMethod method, S reg) {
  const auto n = gwot::Index(state.range(0));
  const int iters = int(state.range(1));
  const auto p = make_problem<S>(n);
  gwot::SinkhornOptions o;
  o.method = method;
  o.max_iter = iters;
  o.tol = 0;
  double err = 0;
  for (auto _ : state) {
    auto r = gwot::sinkhorn(p.a, p.b, p.M, reg, o);
    err = r.marginal_error;
    benchmark::DoNotOptimize(r.plan.data());
  }
  state.counters["iters"] = iters;
  state.counters["s_per_iter"] = benchmark::Counter(double(iters), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["marginal_err"] = err;
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int n : {250, 500, 1000, 2000, 4000}) b->Args({n, 100});
  b->Unit(benchmark::kMillisecond);
}

void BM_Sinkhorn_f64(benchmark::State& s, gwot::SinkhornMethod m, double reg) { BM_Sinkhorn<double>(s, m, reg); }
void BM_Sinkhorn_f32(benchmark::State& s, gwot::SinkhornMethod m, float reg) { BM_Sinkhorn<float>(s, m, reg); }

}  // namespace

BENCHMARK_CAPTURE(BM_Sinkhorn_f64, kernel_f64, gwot::SinkhornMethod::Kernel, 0.05)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Sinkhorn_f32, kernel_f32, gwot::SinkhornMethod::Kernel, 0.05f)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Sinkhorn_f64, log_f64, gwot::SinkhornMethod::Log, 1e-3)->Apply(sizes);
BENCHMARK_CAPTURE(BM_Sinkhorn_f32, log_f32, gwot::SinkhornMethod::Log, 1e-3f)->Apply(sizes);
