// Fuzz target: graph matching (gwot/graph_matching.hpp): match_graphs on small graphs (dense
// proximal GW or the anchor pipeline, both roundings, node weightings, annealing, priors,
// refinement), round_plan, refine_correspondence and edge_overlap. A run either throws
// gwot::invalid_argument or returns a correspondence that is a one-to-one partial map of G1's
// nodes into G2's; Assignment rounding matches min(n1, n2) nodes and its matched plan entries
// sum to **the brute-force maximum over all matchings**; refinement never lowers the edge
// overlap.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "fuzz_input.hpp"
#include "gwot/error.hpp"
#include "gwot/graph_matching.hpp"

namespace {

using gwot::Index;
using Mat = gwot::Matrix<double>;

// A graph of n <= 6 nodes: 0/1 edges from the input's bits, sometimes weighted or odd values.
Mat graph(FuzzedDataProvider& in, Index n) {
  Mat A = Mat::Zero(n, n);
  const bool weighted = in.ConsumeBool();
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j)
      if (i != j || in.ConsumeBool()) A(i, j) = weighted ? gwot_fuzz::value(in, 0.0, 2.0) : double(in.ConsumeBool());
  if (in.ConsumeBool()) A = (0.5 * (A + A.transpose())).eval();
  return A;
}

void require_partial_map(const std::vector<Index>& c, Index n1, Index n2, const char* what) {
  gwot_fuzz::require(Index(c.size()) == n1, std::string(what) + ": not one entry per node of G1");
  std::vector<char> used(std::size_t(std::max<Index>(n2, 0)), 0);
  for (const Index t : c) {
    gwot_fuzz::require(t >= -1 && t < n2, std::string(what) + ": an image outside G2");
    if (t < 0) continue;
    gwot_fuzz::require(!used[std::size_t(t)], std::string(what) + ": two nodes mapped to one");
    used[std::size_t(t)] = 1;
  }
}

// The largest sum of plan entries over all matchings of min(n1, n2) pairs (n <= 6: 720 at most).
double best_matching_sum(const Mat& T) {
  const bool rows_fewer = T.rows() <= T.cols();
  const Mat A = rows_fewer ? T : Mat(T.transpose());
  std::vector<Index> cols(std::size_t(A.cols()));
  std::iota(cols.begin(), cols.end(), Index(0));
  double best = -INFINITY;
  // Permutations of the columns; the first A.rows() of each is a matching of all rows.
  do {
    double s = 0;
    for (Index i = 0; i < A.rows(); ++i) s += A(i, cols[std::size_t(i)]);
    best = std::max(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

void run_match(FuzzedDataProvider& in) {
  const Index n1 = in.ConsumeIntegralInRange<int>(0, 6), n2 = in.ConsumeIntegralInRange<int>(0, 6);
  const Mat A1 = graph(in, n1), A2 = graph(in, n2);
  gwot::GraphMatchingOptions o = in.ConsumeBool() ? gwot::gwl_reference_options() : gwot::GraphMatchingOptions{};
  o.scheme = static_cast<gwot::GraphMatchingScheme>(in.ConsumeIntegralInRange<int>(0, 2));
  o.symmetrize = in.ConsumeBool();
  o.node_weights = static_cast<gwot::NodeWeighting>(in.ConsumeIntegralInRange<int>(0, 1));
  o.beta = gwot_fuzz::value(in, 1e-3, 1.0);
  if (in.ConsumeBool()) {
    o.beta_start = gwot_fuzz::value(in, 1e-3, 10.0);
    o.annealing_stages = in.ConsumeIntegralInRange<int>(0, 4);
  }
  o.outer_iterations = in.ConsumeIntegralInRange<int>(0, 30);
  o.inner_iterations = in.ConsumeIntegralInRange<int>(0, 4);
  o.node_prior = in.ConsumeBool() ? 0.0 : gwot_fuzz::value(in, 0.0, 1e3);
  if (in.ConsumeBool()) o.prior_cost = gwot_fuzz::matrix<double>(in, n1, n2, 0.0, 1.0);
  o.rounding = static_cast<gwot::MatchingRounding>(in.ConsumeIntegralInRange<int>(0, 1));
  o.refinement_sweeps = in.ConsumeIntegralInRange<int>(0, 2);
  o.precision = static_cast<gwot::MatchingPrecision>(in.ConsumeIntegralInRange<int>(0, 1));
  o.keep_plan = in.ConsumeBool();
  o.num_threads = 1;
  try {
    const gwot::SparseMatrix<double> G1 = A1.sparseView(), G2 = A2.sparseView();
    const auto r = gwot::match_graphs(G1, G2, o);
    if (gwot_fuzz::tracing()) std::fprintf(stderr, "[trace] %s\n", r.message.c_str());
    const auto dump = [&] {
      std::fprintf(stderr, "G1 =\n%s\nG2 =\n%s\nscheme %d rounding %d precision %d beta %.17g\n%s\n",
                   gwot_fuzz::show(A1).c_str(), gwot_fuzz::show(A2).c_str(), int(o.scheme), int(o.rounding),
                   int(o.precision), o.beta, r.message.c_str());
    };
    if (r.status == gwot::Status::NumericalFailure) return;
    require_partial_map(r.correspondence, n1, n2, "match_graphs");
    const Index matched = Index(std::count_if(r.correspondence.begin(), r.correspondence.end(), [](Index t) { return t >= 0; }));
    if (o.rounding == gwot::MatchingRounding::Assignment && r.scheme == gwot::GraphMatchingScheme::Dense)
      gwot_fuzz::require(matched == std::min(n1, n2), "match_graphs: Assignment left nodes unmatched", dump);
    if (r.plan.size() > 0) {
      gwot_fuzz::require(r.plan.rows() == n1 && r.plan.cols() == n2 && r.plan.allFinite() && (r.plan.array() >= 0).all(),
                         "match_graphs: kept plan of the wrong shape, non-finite or negative", dump);
      // The rounding: an assignment maximising the matched entries, checked by brute force.
      const auto c = gwot::round_plan(r.plan, gwot::MatchingRounding::Assignment);
      require_partial_map(c, n1, n2, "round_plan");
      double s = 0;
      for (Index i = 0; i < n1; ++i)
        if (c[std::size_t(i)] >= 0) s += r.plan(i, c[std::size_t(i)]);
      const double best = best_matching_sum(r.plan);
      gwot_fuzz::require(s >= best - 1e-12 * (1 + std::abs(best)), "round_plan: not a maximum-sum assignment", [&] {
        dump();
        std::fprintf(stderr, "plan =\n%s\nsum %.17g best %.17g\n", gwot_fuzz::show(r.plan).c_str(), s, best);
      });
      const auto g = gwot::round_plan(r.plan, gwot::MatchingRounding::Greedy, r.p, r.q);
      require_partial_map(g, n1, n2, "round_plan (greedy)");
    }
    // Refinement of a full permutation between equal sizes never lowers the edge overlap.
    const bool symmetric = (A1 - A1.transpose()).cwiseAbs().maxCoeff() == 0 && (A2 - A2.transpose()).cwiseAbs().maxCoeff() == 0;
    if (n1 == n2 && n1 > 0 && matched == n1 && symmetric && A1.allFinite() && A2.allFinite() &&
        A1.cwiseAbs().maxCoeff() <= 1e100 && A2.cwiseAbs().maxCoeff() <= 1e100) {
      std::vector<Index> pi = r.correspondence;
      const double before = gwot::edge_overlap(G1, G2, pi);
      gwot::refine_correspondence(G1, G2, pi, 3);
      require_partial_map(pi, n1, n2, "refine_correspondence");
      const double after = gwot::edge_overlap(G1, G2, pi);
      gwot_fuzz::require(after >= before - 1e-9 * (1 + std::abs(before)), "refine_correspondence lowered the edge overlap", [&] {
        dump();
        std::fprintf(stderr, "before %.17g after %.17g\n", before, after);
      });
    }
  } catch (const gwot::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  run_match(in);
  return 0;
}
