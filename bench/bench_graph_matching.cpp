// Graph-matching benchmarks: sparse proximal-point GW (the GWL / S-GWL iteration that
// gwot::match_graphs runs) on Barabasi-Albert and community graphs, n = 1000 .. 20000, and
// the yeast PPI matching when the data is present.
//
//   BM_SparsePPA_BA/<n>/<outer> and BM_SparsePPA_SBM/<n>/<outer>: a graph against a permuted
//     copy with 5 % noise edges, `outer` proximal iterations of 2 Sinkhorn sweeps (few, to
//     keep runs short) with match_graphs' defaults (uniform weights, GWL beta 0.0025, i.e.
//     epsilon 0.005). Counter "per_outer" = seconds per outer iteration (the first one
//     included, which also forms p q^T).
//     Double up to n = 5000, float above (a 20000 x 20000 float plan is 1.6 GB and the solver
//     keeps a handful of plan-sized buffers: about 10 GB in all at n = 20000).
//   BM_AnchorMatch_BA/<n> and BM_AnchorMatch_SBM/<n>: gwot::match_large_graphs with its defaults
//     (anchor-quantized GW, one thread) on the same pairs, n = 10^3 .. 10^5; counters: node
//     correctness (%), anchors, profile MB, and the seconds of the profiles, the anchors' GW
//     and the members (the SBM rows show the scheme's failure on homogeneous degrees,
//     docs/graph-matching.md, "Large graphs").
//   BM_PPI_Match/<level>: gwot::match_graphs with its default options on yeast_clean against
//     yeast_noise<level>; counters: node correctness (%), outer iterations. The data directory
//     is $GWOT_PPI_DIR, else ../shared/data/ppi next to the source tree; skipped (with an
//     error line) when absent.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "gwot/graph.hpp"

namespace {

namespace fs = std::filesystem;

struct GraphPair {
  gwot::SparseMatrix<double> G, H;
  gwot::Vector<double> p, q;
};

GraphPair make_pair(bool ba, gwot::Index n) {
  GraphPair P;
  P.G = ba ? gwot::barabasi_albert_graph(n, 4, 1)
           : gwot::stochastic_block_model(n, 10, 40.0 / double(n), 2.0 / double(n), 1);
  P.H = gwot::permute_graph(gwot::add_noise_edges(P.G, 0.05, 2), gwot::random_permutation(n, 3));
  P.p = gwot::node_weights(P.G, gwot::NodeWeighting::Uniform);
  P.q = gwot::node_weights(P.H, gwot::NodeWeighting::Uniform);
  return P;
}

template <class S>
void run_ppa(benchmark::State& state, const GraphPair& P) {
  const int outer = int(state.range(1));
  const gwot::SparseMatrix<S> C1 = P.G.cast<S>(), C2 = P.H.cast<S>();
  const gwot::Vector<S> p = P.p.cast<S>(), q = P.q.cast<S>();
  gwot::EntropicGromovOptions o;
  o.solver = gwot::EntropicSolver::PPA;
  o.symmetry = gwot::Symmetry::Symmetric;
  o.max_iter = outer;
  o.tol = 0;  // fixed number of outer iterations
  o.sinkhorn.max_iter = 2;
  o.sinkhorn.tol = 0;
  o.sinkhorn.check_every = 2;
  o.record_history = false;
  if constexpr (sizeof(S) < 8) {  // float rounding of the weights: sums differ by ~n 2^-24
    o.mass_tol = 1e-4;
    o.sinkhorn.mass_tol = 1e-4;
  }
  const double eps = gwot::epsilon_from_gwl_beta(gwot::GraphMatchingOptions{}.beta);
  double value = 0;
  for (auto _ : state) {
    auto r = gwot::entropic_gromov_wasserstein(C1, C2, p, q, eps, o);
    benchmark::DoNotOptimize(r.plan.data());
    value = r.value;
  }
  state.counters["per_outer"] =
      benchmark::Counter(double(outer), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["edges"] = double(gwot::count_edges(P.G));
  state.counters["gw"] = value;
}

void BM_SparsePPA_BA(benchmark::State& state) {
  const gwot::Index n = state.range(0);
  const GraphPair P = make_pair(true, n);
  if (n <= 5000) run_ppa<double>(state, P);
  else run_ppa<float>(state, P);
}

void BM_SparsePPA_SBM(benchmark::State& state) {
  const gwot::Index n = state.range(0);
  const GraphPair P = make_pair(false, n);
  if (n <= 5000) run_ppa<double>(state, P);
  else run_ppa<float>(state, P);
}

void run_anchors(benchmark::State& state, bool ba) {
  const gwot::Index n = state.range(0);
  const GraphPair P = make_pair(ba, n);
  const auto perm = gwot::random_permutation(n, 3);
  gwot::AnchorMatchingOptions o;
  o.num_threads = 1;
  gwot::AnchorMatchingResult r;
  for (auto _ : state) {
    r = gwot::match_large_graphs(P.G, P.H, o);
    benchmark::DoNotOptimize(r.correspondence.data());
  }
  state.counters["node_correctness_pct"] = 100.0 * gwot::node_correctness(r.correspondence, perm);
  state.counters["anchors"] = double(r.anchors1.size());
  state.counters["profile_MB"] = double(r.profile_bytes) / 1e6;
  state.counters["s_profiles"] = r.seconds_profiles;
  state.counters["s_anchors"] = r.seconds_anchors;
  state.counters["s_members"] = r.seconds_members;
  state.counters["s_refinement"] = r.seconds_refinement;
}

void BM_AnchorMatch_BA(benchmark::State& state) { run_anchors(state, true); }
void BM_AnchorMatch_SBM(benchmark::State& state) { run_anchors(state, false); }

fs::path ppi_dir() {
  if (const char* e = std::getenv("GWOT_PPI_DIR")) return e;
  return fs::path(__FILE__).parent_path().parent_path().parent_path() / "shared" / "data" / "ppi";
}

void BM_PPI_Match(benchmark::State& state) {
  char level[8];
  std::snprintf(level, sizeof level, "%02d", int(state.range(0)));
  const fs::path dir = ppi_dir();
  const fs::path noisy_path = dir / (std::string("yeast_noise") + level + ".mtx");
  if (!fs::exists(dir / "yeast_clean.mtx") || !fs::exists(noisy_path)) {
    state.SkipWithError(("yeast PPI data not found in " + dir.string() + " (set GWOT_PPI_DIR)").c_str());
    return;
  }
  const auto clean = gwot::read_matrix_market((dir / "yeast_clean.mtx").string());
  const auto noisy = gwot::read_matrix_market(noisy_path.string());
  const auto truth = gwot::read_index_file((dir / (std::string("yeast_noise") + level + ".truth")).string());
  const gwot::GraphMatchingOptions o;  // the documented defaults
  double nc = 0;
  int iters = 0;
  for (auto _ : state) {
    const auto r = gwot::match_graphs(clean, noisy, o);
    nc = 100.0 * gwot::node_correctness(r.correspondence, truth);
    iters = r.iterations;
  }
  state.counters["node_correctness_pct"] = nc;
  state.counters["outer"] = iters;
}

}  // namespace

BENCHMARK(BM_SparsePPA_BA)
    ->Args({1000, 5})->Args({2000, 5})->Args({5000, 3})->Args({10000, 2})->Args({20000, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_SparsePPA_SBM)
    ->Args({1000, 5})->Args({2000, 5})->Args({5000, 3})->Args({10000, 2})->Args({20000, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_AnchorMatch_BA)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_AnchorMatch_SBM)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_PPI_Match)->Arg(5)->Arg(25)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
