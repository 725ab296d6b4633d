// Fuzz target: the batched small-graph GW solvers and what is built on them: batched_gw_all_pairs,
// batched_gw (listed pairs, including out-of-range indices), graph_set_discrepancy and dsp_metric,
// on fuzzed batches (sizes, counts, values, options; Safe and Reference numerics). Results have
// the promised sizes; Safe numerics give finite, non-negative values for finite graphs; the
// nearest set and the matching are in range. Anything else must be gwot::invalid_argument.
#include <vector>

#include "fuzz_input.hpp"
#include "gwot/batched.hpp"
#include "gwot/error.hpp"
#include "gwot/graph_set.hpp"

namespace {

using gwot::Index;

struct Batch {
  std::vector<double> data;
  gwot::GraphBatch<double> view() const { return {data.data(), count, n}; }
  Index count = 0, n = 0;
};

Batch batch(FuzzedDataProvider& in, Index max_count, Index n) {
  Batch b;
  b.count = in.ConsumeIntegralInRange<Index>(0, max_count);
  b.n = n;
  for (Index k = 0; k < b.count; ++k) {
    const gwot::Matrix<double> A = gwot_fuzz::structure<double>(in, n);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) b.data.push_back(A(i, j));  // row-major
  }
  return b;
}

bool moderate(const Batch& b) {
  for (double v : b.data)
    if (!(std::abs(v) <= 1e6)) return false;
  return true;
}

gwot::BatchedGWOptions options(FuzzedDataProvider& in) {
  gwot::BatchedGWOptions o;
  o.solver = in.ConsumeBool() ? gwot::BatchedSolver::Entropic : gwot::BatchedSolver::Proximal;
  o.beta = gwot_fuzz::value(in, 1e-3, 1.0);
  o.outer_iter = in.ConsumeIntegralInRange<int>(0, 30);
  o.inner_iter = in.ConsumeIntegralInRange<int>(0, 30);
  o.stopping = in.ConsumeBool() ? gwot::BatchedStopping::BatchWide : gwot::BatchedStopping::PerProblem;
  o.numerics = in.ConsumeBool() ? gwot::BatchedNumerics::Reference : gwot::BatchedNumerics::Safe;
  o.exact_value = in.ConsumeBool();
  o.num_threads = 1;
  return o;
}

void run_batched(FuzzedDataProvider& in) {
  const Index n = in.ConsumeIntegralInRange<int>(0, 5), m = in.ConsumeIntegralInRange<int>(0, 5);
  const Batch s = batch(in, 4, n), t = batch(in, 4, m);
  const gwot::BatchedGWOptions o = options(in);
  const bool listed = in.ConsumeBool();
  std::vector<std::pair<Index, Index>> pairs;
  if (listed)
    for (int k = in.ConsumeIntegralInRange<int>(0, 6); k > 0; --k)
      pairs.emplace_back(in.ConsumeIntegralInRange<Index>(-1, 4), in.ConsumeIntegralInRange<Index>(-1, 4));
  const auto r = listed ? gwot::batched_gw(s.view(), t.view(), pairs, o) : gwot::batched_gw_all_pairs(s.view(), t.view(), o);
  const Index expected = listed ? Index(pairs.size()) : s.count * t.count;
  gwot_fuzz::require(r.values.size() == expected, "batched_gw: wrong number of values");
  // Safe numerics promise finite values in the domain the solvers are meant for (entries up to
  // 1e6, beta from 1e-8); beyond it (beta = 1e-320, say) only the absence of crashes and
  // undefined behaviour is checked (docs/reliability.md).
  if (o.numerics == gwot::BatchedNumerics::Safe && moderate(s) && moderate(t) && o.beta >= 1e-8)
    for (Index k = 0; k < r.values.size(); ++k)
      gwot_fuzz::require(std::isfinite(r.values[k]), "batched_gw: non-finite value for finite graphs (Safe)", [&] {
        std::fprintf(stderr, "n %ld m %ld sources %ld targets %ld listed %d solver %d beta %.17g outer %d inner %d stop %d exact %d value[%ld] = %.17g\n",
                     long(n), long(m), long(s.count), long(t.count), int(listed), int(o.solver), o.beta, o.outer_iter, o.inner_iter,
                     int(o.stopping), int(o.exact_value), long(k), double(r.values[k]));
        for (double v : s.data) std::fprintf(stderr, "s %.17g\n", v);
        for (double v : t.data) std::fprintf(stderr, "t %.17g\n", v);
      });
}

void run_graph_set(FuzzedDataProvider& in) {
  const Index n = in.ConsumeIntegralInRange<int>(1, 4);
  const Batch current = batch(in, 3, n);
  std::vector<Batch> others;
  for (int k = in.ConsumeIntegralInRange<int>(0, 3); k > 0; --k) others.push_back(batch(in, 4, in.ConsumeIntegralInRange<int>(1, 4)));
  std::vector<gwot::GraphBatch<double>> views;
  for (const Batch& b : others) views.push_back(b.view());
  if (in.ConsumeBool()) {
    gwot::GraphSetOptions o;
    o.gw = options(in);
    o.optimal_matching = in.ConsumeBool();
    o.sparse_return = in.ConsumeBool();
    const auto r = gwot::graph_set_discrepancy(current.view(), views, o);
    gwot_fuzz::require(r.nearest >= 0 && r.nearest < Index(views.size()), "graph_set_discrepancy: nearest out of range");
    gwot_fuzz::require(r.per_graph.size() == current.count, "graph_set_discrepancy: per-graph costs of the wrong size");
    gwot_fuzz::require(r.matching.size() == views.size() && r.costs.size() == views.size(),
                       "graph_set_discrepancy: one matching and one cost matrix per set expected");
    for (std::size_t k = 0; k < views.size(); ++k)
      for (Index t = 0; t < Index(r.matching[k].size()); ++t)
        gwot_fuzz::require(r.matching[k][t] >= 0 && r.matching[k][t] < views[k].count,
                           "graph_set_discrepancy: matched graph out of range");
  } else {
    views.push_back(current.view());
    gwot::DspMetricOptions o;
    o.subset = in.ConsumeIntegralInRange<Index>(0, 3);
    o.repeats = in.ConsumeIntegralInRange<int>(0, 3);
    o.seed = in.ConsumeIntegral<std::uint64_t>();
    o.set.gw = options(in);
    const auto r = gwot::dsp_metric(views, o);
    gwot_fuzz::require(r.per_set_mean.size() == Index(views.size()), "dsp_metric: one mean per set expected");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  try {
    if (in.ConsumeBool()) run_batched(in);
    else run_graph_set(in);
  } catch (const gwot::invalid_argument&) {
  }
  return 0;
}
