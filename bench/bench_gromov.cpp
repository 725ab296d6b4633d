// Gromov-Wasserstein benchmarks (dense): exact CG, entropic PGD, proximal PPA, n = 50 .. 2000.
// Point clouds in 2-D and 3-D with normalised squared-distance structure matrices.
#include <benchmark/benchmark.h>

#include <random>

#include "gwot/gromov.hpp"

namespace {

gwot::Matrix<double> structure(gwot::Index n, int dim, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  gwot::Matrix<double> x(n, dim);
  for (gwot::Index i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) x(i, k) = N(rng);
  gwot::Matrix<double> C(n, n);
  for (gwot::Index i = 0; i < n; ++i)
    for (gwot::Index j = 0; j < n; ++j) C(i, j) = (x.row(i) - x.row(j)).squaredNorm();
  return C / C.maxCoeff();
}

struct Problem {
  gwot::Matrix<double> C1, C2;
  gwot::Vector<double> p, q;
};

Problem make(gwot::Index n) {
  Problem P{structure(n, 2, 1), structure(n, 3, 2), {}, {}};
  P.p = gwot::Vector<double>::Constant(n, 1.0 / double(n));
  P.q = P.p;
  return P;
}

void BM_GW_CG(benchmark::State& state) {
  const auto P = make(state.range(0));
  gwot::GromovOptions o;
  o.max_iter = 200;
  gwot::GromovResult<double> r;
  for (auto _ : state) {
    r = gwot::gromov_wasserstein(P.C1, P.C2, P.p, P.q, o);
    benchmark::DoNotOptimize(r.plan.data());
  }
  state.counters["iters"] = r.iterations;
  state.counters["pivots"] = double(r.inner_iterations);
  state.counters["value"] = r.value;
}

void BM_GW_Entropic(benchmark::State& state, gwot::EntropicSolver solver) {
  const auto P = make(state.range(0));
  gwot::EntropicGromovOptions o;
  o.solver = solver;
  o.max_iter = int(state.range(1));
  o.tol = 0;  // fixed outer iteration count
  gwot::GromovResult<double> r;
  for (auto _ : state) {
    r = gwot::entropic_gromov_wasserstein(P.C1, P.C2, P.p, P.q, 0.01, o);
    benchmark::DoNotOptimize(r.plan.data());
  }
  state.counters["outer"] = r.iterations;
  state.counters["sinkhorn_iters"] = double(r.inner_iterations);
  state.counters["value"] = r.value;
}

void sizes_cg(benchmark::internal::Benchmark* b) {
  for (int n : {50, 100, 250, 500, 1000, 2000}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}
void sizes_entropic(benchmark::internal::Benchmark* b) {
  for (int n : {50, 100, 250, 500, 1000, 2000}) b->Args({n, 20});
  b->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_GW_CG)->Apply(sizes_cg);
BENCHMARK_CAPTURE(BM_GW_Entropic, pgd, gwot::EntropicSolver::PGD)->Apply(sizes_entropic);
BENCHMARK_CAPTURE(BM_GW_Entropic, ppa, gwot::EntropicSolver::PPA)->Apply(sizes_entropic);
