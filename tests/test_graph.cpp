// Tests of gwot/graph_structure.hpp, graph_generators.hpp and graph_matching.hpp: structure
// helpers, the seeded graph generators, plan rounding, and graph matching of synthetic graphs
// against permuted and noisy copies; the yeast PPI files when they are present. (Matrix Market
// I/O: test_graph_io.cpp.)
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include "gwot/error.hpp"
#include "gwot/graph.hpp"
#include "graph_test_util.hpp"
#include "test_util.hpp"

using gwot::Index;
using namespace gwot::testing;  // test_util.hpp, graph_test_util.hpp
using Sp = gwot::SparseMatrix<double>;
namespace fs = std::filesystem;

// --- structure helpers ----------------------------------------------------------------------

TEST_CASE("symmetrize, count_edges, degrees, node_weights") {
  // Path 0-1-2 stored once (upper triangle), an isolated node 3, and a self-loop on 2.
  Sp A(4, 4);
  A.insert(0, 1) = 1.0;
  A.insert(1, 2) = 1.0;
  A.insert(2, 2) = 1.0;
  A.makeCompressed();
  const auto S = dense(gwot::symmetrize(A));
  CHECK(S(0, 1) == 0.5);
  CHECK(S(1, 0) == 0.5);
  CHECK(S(2, 2) == 1.0);
  CHECK((S - S.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(gwot::count_edges(A) == 2);
  CHECK(gwot::count_edges(gwot::symmetrize(A)) == 2);
  const auto d = gwot::degrees(A);
  CHECK(d(0) == 1);
  CHECK(d(1) == 2);
  CHECK(d(2) == 1);
  CHECK(d(3) == 0);

  const auto u = gwot::node_weights(A, gwot::NodeWeighting::Uniform);
  CHECK(u.isApproxToConstant(0.25));
  const auto w0 = gwot::node_weights(A, gwot::NodeWeighting::Degree, 1.0, 0.0);
  CHECK(w0(1) == doctest::Approx(0.5));
  CHECK(w0(3) == 0.0);
  const auto w1 = gwot::node_weights(A, gwot::NodeWeighting::Degree, 1.0, 1.0);
  CHECK(w1.sum() == doctest::Approx(1.0));
  CHECK(w1(3) == doctest::Approx(1.0 / 8.0));  // (0 + 1) / (2 + 3 + 2 + 1)
  const auto wp = gwot::node_weights(A, gwot::NodeWeighting::Degree, 0.5, 0.0);
  CHECK(wp(1) / wp(0) == doctest::Approx(std::sqrt(2.0)));
  // A graph without edges: uniform even with offset 0.
  CHECK(gwot::node_weights(Sp(3, 3), gwot::NodeWeighting::Degree, 1.0, 0.0).isApproxToConstant(1.0 / 3));

  CHECK(contains(message_of([] { (void)gwot::symmetrize(Sp(2, 3)); }), "not square"));
  CHECK(contains(message_of([&] { (void)gwot::node_weights(A, gwot::NodeWeighting::Degree, 1.0, -1.0); }),
                 "degree_offset"));
}

// --- generators ------------------------------------------------------------------------------

TEST_CASE("barabasi_albert_graph: edge count, degrees, symmetry, determinism") {
  const Index n = 300, m = 3;
  const Sp G = gwot::barabasi_albert_graph(n, m, 42);
  const auto D = dense(G);
  CHECK((D - D.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(D.diagonal().cwiseAbs().maxCoeff() == 0.0);
  CHECK(((D.array() == 0) || (D.array() == 1)).all());
  CHECK(gwot::count_edges(G) == m * (n - m));
  const auto d = gwot::degrees(G);
  CHECK(d.sum() == doctest::Approx(double(2 * m * (n - m))));
  for (Index v = m; v < n; ++v) CHECK(d(v) >= m);
  // Preferential attachment: the oldest nodes become hubs.
  CHECK(d.head(10).mean() > 3 * d.tail(100).mean());
  // Deterministic: same seed same graph, another seed another graph.
  CHECK((dense(gwot::barabasi_albert_graph(n, m, 42)) - D).cwiseAbs().maxCoeff() == 0.0);
  CHECK((dense(gwot::barabasi_albert_graph(n, m, 43)) - D).cwiseAbs().maxCoeff() == 1.0);
  CHECK(contains(message_of([] { (void)gwot::barabasi_albert_graph(3, 3, 1); }), "'n'"));
  CHECK(contains(message_of([] { (void)gwot::barabasi_albert_graph(3, 0, 1); }), "'m'"));
}

TEST_CASE("stochastic_block_model: densities, extremes, determinism") {
  const Index n = 400, k = 4;
  const Sp G = gwot::stochastic_block_model(n, k, 0.1, 0.01, 5);
  const auto D = dense(G);
  CHECK((D - D.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(D.diagonal().cwiseAbs().maxCoeff() == 0.0);
  double in = 0, out = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 1; j < n; ++j) (i / 100 == j / 100 ? in : out) += D(i, j);
  const double pairs_in = 4 * 100 * 99 / 2.0, pairs_out = n * (n - 1) / 2.0 - pairs_in;
  // Binomial counts: within 5 standard deviations of their means.
  CHECK(std::abs(in - 0.1 * pairs_in) < 5 * std::sqrt(pairs_in * 0.1 * 0.9));
  CHECK(std::abs(out - 0.01 * pairs_out) < 5 * std::sqrt(pairs_out * 0.01 * 0.99));
  CHECK((dense(gwot::stochastic_block_model(n, k, 0.1, 0.01, 5)) - D).cwiseAbs().maxCoeff() == 0.0);
  CHECK((dense(gwot::stochastic_block_model(n, k, 0.1, 0.01, 6)) - D).cwiseAbs().maxCoeff() == 1.0);
  // p_in = 1, p_out = 0: disjoint cliques; blocks of sizes 4, 3, 3 for n = 10, k = 3.
  const Sp C = gwot::stochastic_block_model(10, 3, 1.0, 0.0, 1);
  CHECK(gwot::count_edges(C) == 6 + 3 + 3);
  CHECK(gwot::degrees(C)(0) == 3);
  CHECK(gwot::degrees(C)(9) == 2);
  CHECK(gwot::stochastic_block_model(50, 5, 0.0, 0.0, 1).nonZeros() == 0);
  CHECK(gwot::count_edges(gwot::stochastic_block_model(12, 1, 1.0, 0.0, 1)) == 66);
  CHECK(contains(message_of([] { (void)gwot::stochastic_block_model(10, 11, 0.5, 0.1, 1); }), "blocks"));
  CHECK(contains(message_of([] { (void)gwot::stochastic_block_model(10, 2, 1.5, 0.1, 1); }), "p_in"));
}

TEST_CASE("add_noise_edges, random_permutation, permute_graph") {
  const Sp G = gwot::barabasi_albert_graph(200, 2, 3);
  const Index E = gwot::count_edges(G);
  const Sp N = gwot::add_noise_edges(G, 0.1, 11);
  CHECK(gwot::count_edges(N) == E + std::llround(0.1 * double(E)));
  const auto DG = dense(G), DN = dense(N);
  CHECK((DN - DN.transpose()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(DN.diagonal().cwiseAbs().maxCoeff() == 0.0);
  CHECK(((DG.array() != 0) <= (DN.array() == DG.array())).all());  // old edges kept as they were
  CHECK((dense(gwot::add_noise_edges(G, 0.1, 11)) - DN).cwiseAbs().maxCoeff() == 0.0);
  CHECK(gwot::count_edges(gwot::add_noise_edges(G, 0.0, 11)) == E);
  CHECK(contains(message_of([&] { (void)gwot::add_noise_edges(G, 1000.0, 1); }), "free"));
  CHECK(contains(message_of([&] { (void)gwot::add_noise_edges(G, -0.1, 1); }), "fraction"));

  const auto perm = gwot::random_permutation(200, 9);
  CHECK(is_permutation_of_range(perm));
  CHECK(perm == gwot::random_permutation(200, 9));
  CHECK(perm != gwot::random_permutation(200, 10));
  const Sp P = gwot::permute_graph(G, perm);
  const auto DP = dense(P);
  for (Index i = 0; i < 200; ++i)
    for (Index j = 0; j < 200; ++j) REQUIRE(DP(perm[std::size_t(i)], perm[std::size_t(j)]) == DG(i, j));
  CHECK(gwot::degrees(P)(perm[0]) == gwot::degrees(G)(0));
  std::vector<Index> bad = perm;
  bad[0] = bad[1];
  CHECK(contains(message_of([&] { (void)gwot::permute_graph(G, bad); }), "not a permutation"));
  CHECK(contains(message_of([&] { (void)gwot::permute_graph(G, std::vector<Index>{0, 1}); }), "perm"));
}

// --- rounding and node correctness ---------------------------------------------------------

TEST_CASE("round_plan: greedy (S-GWL) versus optimal assignment") {
  // Greedy takes column 0's best row first (row 0, 0.5) and leaves row 1 to column 1 (0.0):
  // total 0.5. The optimal assignment takes 0.45 + 0.4 = 0.85.
  gwot::Matrix<double> T(2, 2);
  T << 0.5, 0.4, 0.45, 0.0;
  CHECK(gwot::round_plan(T, gwot::MatchingRounding::Greedy) == std::vector<Index>{0, 1});
  CHECK(gwot::round_plan(T, gwot::MatchingRounding::Assignment) == std::vector<Index>{1, 0});
  // Greedy divides by p: with p = (0.9, 0.1) row 1 wins column 0 (4.5 > 0.56).
  gwot::Vector<double> p(2);
  p << 0.9, 0.1;
  CHECK(gwot::round_plan(T, gwot::MatchingRounding::Greedy, p) == std::vector<Index>{1, 0});
  // Rectangular: 3 rows, 2 columns leaves one row unmatched (-1) in both rules.
  gwot::Matrix<double> R(3, 2);
  R << 0.1, 0.0, 0.0, 0.3, 0.2, 0.05;
  CHECK(gwot::round_plan(R, gwot::MatchingRounding::Greedy) == std::vector<Index>{-1, 1, 0});
  CHECK(gwot::round_plan(R, gwot::MatchingRounding::Assignment) == std::vector<Index>{-1, 1, 0});
  // 2 rows, 3 columns: greedy walks the rows.
  CHECK(gwot::round_plan(R.transpose(), gwot::MatchingRounding::Greedy) == std::vector<Index>{2, 1});
}


// --- graph matching -------------------------------------------------------------------------

TEST_CASE("GraphMatchingOptions: defaults valid, invalid options named") {
  CHECK(gwot::GraphMatchingOptions{}.is_valid());
  CHECK(gwot::gwl_reference_options().is_valid());
  {
    // The S-GWL settings docs/graph-matching.md states for gwl_reference_options() (its PPI
    // "--gwl" row): degree weights deg^1 with offset 0, beta 0.025 without annealing,
    // 2000 x 2 iterations that never stop early, node prior 1e3, greedy rounding.
    const gwot::GraphMatchingOptions g = gwot::gwl_reference_options();
    CHECK(g.node_weights == gwot::NodeWeighting::Degree);
    CHECK(g.degree_power == 1.0);
    CHECK(g.degree_offset == 0.0);
    CHECK(g.beta == 0.025);
    CHECK(g.beta_start == 0.0);
    CHECK(g.annealing_stages == 1);
    CHECK(g.outer_iterations == 2000);
    CHECK(g.inner_iterations == 2);
    CHECK(g.relative_tol == 0.0);
    CHECK(g.node_prior == 1e3);
    CHECK(g.rounding == gwot::MatchingRounding::Greedy);
  }
  auto why = [](auto change) {
    gwot::GraphMatchingOptions o;
    change(o);
    std::string w;
    CHECK_FALSE(o.is_valid(&w));
    CHECK_THROWS_AS(o.validate(), gwot::invalid_argument);
    return w;
  };
  CHECK(contains(why([](auto& o) { o.beta = 0; }), "beta"));
  CHECK(contains(why([](auto& o) { o.beta = std::nan(""); }), "beta"));
  CHECK(contains(why([](auto& o) { o.outer_iterations = 0; }), "outer_iterations"));
  CHECK(contains(why([](auto& o) { o.inner_iterations = 0; }), "inner_iterations"));
  CHECK(contains(why([](auto& o) { o.relative_tol = -1; }), "relative_tol"));
  CHECK(contains(why([](auto& o) { o.node_prior = -1; }), "node_prior"));
  CHECK(contains(why([](auto& o) { o.degree_offset = -1; }), "degree_offset"));
  CHECK(contains(why([](auto& o) { o.beta_start = o.beta / 2; }), "beta_start"));
  CHECK(contains(why([](auto& o) { o.annealing_stages = 0; }), "annealing_stages"));
  CHECK(contains(why([](auto& o) { o.beta_start = 1.0; o.annealing_stages = 5; o.outer_iterations = 4; }),
                 "annealing_stages"));
  CHECK(contains(why([](auto& o) { o.num_threads = -1; }), "num_threads"));
  CHECK(contains(why([](auto& o) { o.refinement_sweeps = -1; }), "refinement_sweeps"));

  const Sp G = gwot::barabasi_albert_graph(20, 2, 1);
  gwot::GraphMatchingOptions o;
  o.prior_cost = gwot::Matrix<double>::Zero(20, 19);
  CHECK(contains(message_of([&] { (void)gwot::match_graphs(G, G, o); }), "prior_cost"));
  CHECK(contains(message_of([&] { (void)gwot::match_graphs(Sp(3, 4), G); }), "G1"));
  Sp bad = G;
  bad.coeffRef(0, 1) = std::nan("");
  CHECK(contains(message_of([&] { (void)gwot::match_graphs(G, bad); }), "G2"));
}

namespace {
gwot::GraphMatchingOptions small_graph_options() {
  gwot::GraphMatchingOptions o;
  o.node_weights = gwot::NodeWeighting::Degree;
  o.beta = 0.01;
  o.outer_iterations = 300;
  o.inner_iterations = 2;
  o.node_prior = 10.0;
  return o;
}
}  // namespace

TEST_CASE("match_graphs: a Barabasi-Albert graph against a permuted copy") {
  const Index n = 150;
  const Sp G = gwot::barabasi_albert_graph(n, 3, 2024);
  const auto perm = gwot::random_permutation(n, 77);
  const Sp H = gwot::permute_graph(G, perm);
  auto o = small_graph_options();
  o.keep_plan = true;
  const auto r = gwot::match_graphs(G, H, o);
  MESSAGE("BA n=150 permuted: " << r.message);
  REQUIRE(r.correspondence.size() == std::size_t(n));
  CHECK(is_permutation_of_range(r.correspondence));
  CHECK(r.iterations > 0);
  CHECK(r.iterations <= 300);
  CHECK((r.status == gwot::Status::MaxIterations || r.status == gwot::Status::Converged));
  const double nc = gwot::node_correctness(r.correspondence, perm);
  MESSAGE("node correctness " << nc);
  CHECK(nc >= 0.95);
  // The plan is a coupling of the degree weights and the GW value is the one of the plan.
  REQUIRE(r.plan.rows() == n);
  CHECK((r.plan.rowwise().sum() - r.p).cwiseAbs().maxCoeff() < 1e-6);
  CHECK((r.plan.colwise().sum().transpose() - r.q).cwiseAbs().maxCoeff() < 1e-3);
  const gwot::Matrix<double> C1 = dense(gwot::symmetrize(G)), C2 = dense(gwot::symmetrize(H));
  CHECK(r.gw_value == doctest::Approx(gwot::gw_loss(C1, C2, r.p, r.q, r.plan)).epsilon(1e-6));
  CHECK(r.objective >= r.gw_value);
  CHECK(r.seconds >= r.seconds_gw);
  // The weights are degree-proportional (offset 1): permuted graphs give permuted weights.
  for (Index i = 0; i < n; ++i) CHECK(r.q(perm[std::size_t(i)]) == doctest::Approx(r.p(i)));
}

TEST_CASE("match_graphs: 5 % noise edges, greedy versus assignment rounding, float") {
  const Index n = 150;
  const Sp G = gwot::barabasi_albert_graph(n, 3, 99);
  const auto perm = gwot::random_permutation(n, 5);
  const Sp H = gwot::permute_graph(gwot::add_noise_edges(G, 0.05, 17), perm);
  auto o = small_graph_options();
  o.keep_plan = true;
  const auto ra = gwot::match_graphs(G, H, o);
  const double nc_a = gwot::node_correctness(ra.correspondence, perm);
  o.rounding = gwot::MatchingRounding::Greedy;
  const auto rg = gwot::match_graphs(G, H, o);
  const double nc_g = gwot::node_correctness(rg.correspondence, perm);
  MESSAGE("BA n=150 +5% noise: assignment " << nc_a << ", greedy " << nc_g);
  CHECK(nc_a >= 0.9);
  CHECK(nc_g >= 0.85);
  CHECK(is_permutation_of_range(rg.correspondence));
  // Same GW run: the optimal assignment collects at least as much plan mass as greedy.
  REQUIRE(ra.plan.rows() == n);
  double mass_a = 0, mass_g = 0;
  for (Index i = 0; i < n; ++i) {
    mass_a += ra.plan(i, ra.correspondence[std::size_t(i)]);
    mass_g += ra.plan(i, rg.correspondence[std::size_t(i)]);
  }
  CHECK(mass_a >= mass_g - 1e-12);

  o.rounding = gwot::MatchingRounding::Assignment;
  o.precision = gwot::MatchingPrecision::Float;
  const auto rf = gwot::match_graphs(G, H, o);
  const double nc_f = gwot::node_correctness(rf.correspondence, perm);
  MESSAGE("float: " << nc_f);
  CHECK(nc_f >= nc_a - 0.05);

  // The swap refinement never lowers the edge overlap of the rounded answer.
  o.precision = gwot::MatchingPrecision::Double;
  o.refinement_sweeps = 5;
  const auto rr = gwot::match_graphs(G, H, o);
  const Sp C1 = gwot::symmetrize(G), C2 = gwot::symmetrize(H);
  CHECK(gwot::edge_overlap(C1, C2, rr.correspondence) >= gwot::edge_overlap(C1, C2, ra.correspondence));
  CHECK(gwot::node_correctness(rr.correspondence, perm) >= 0.9);
}

TEST_CASE("match_graphs: community graphs, uniform weights, annealing, user prior") {
  const Index n = 120;
  const Sp G = gwot::stochastic_block_model(n, 4, 0.25, 0.02, 8);
  const auto perm = gwot::random_permutation(n, 3);
  const Sp H = gwot::permute_graph(G, perm);
  auto o = small_graph_options();
  o.node_weights = gwot::NodeWeighting::Uniform;
  o.beta_start = 0.05;
  o.annealing_stages = 3;
  const auto r = gwot::match_graphs(G, H, o);
  MESSAGE("SBM n=120 annealed: " << r.message);
  // A stage stops early once the plan no longer changes (a fixed point); at most 300 in all.
  CHECK(r.iterations > 0);
  CHECK(r.iterations <= 300);
  CHECK(gwot::node_correctness(r.correspondence, perm) >= 0.9);

  // A cycle has n rotations and n reflections as automorphisms: GW alone cannot tell which
  // one is meant (well below 100 % node correctness). A user prior that is zero on the true
  // pairs and 1 elsewhere singles out the permutation.
  const Index c = 60;
  Sp ring(c, c);
  for (Index i = 0; i < c; ++i) {
    ring.insert(i, (i + 1) % c) = 1.0;
    ring.insert((i + 1) % c, i) = 1.0;
  }
  ring.makeCompressed();
  const auto cperm = gwot::random_permutation(c, 12);
  const Sp ring2 = gwot::permute_graph(ring, cperm);
  gwot::GraphMatchingOptions u;
  u.node_weights = gwot::NodeWeighting::Uniform;
  u.node_prior = 0.0;
  u.outer_iterations = 50;
  u.beta = 0.05;
  const auto weak = gwot::match_graphs(ring, ring2, u);
  u.prior_cost = gwot::Matrix<double>::Constant(c, c, 1.0);
  for (Index i = 0; i < c; ++i) u.prior_cost(i, cperm[std::size_t(i)]) = 0.0;
  const auto forced = gwot::match_graphs(ring, ring2, u);
  const double nc_weak = gwot::node_correctness(weak.correspondence, cperm);
  MESSAGE("cycle, uniform weights, no prior: " << nc_weak << "; with the user prior: "
                                               << gwot::node_correctness(forced.correspondence, cperm));
  CHECK(nc_weak < 0.5);
  CHECK(gwot::node_correctness(forced.correspondence, cperm) == 1.0);
  CHECK(forced.objective >= forced.gw_value - 1e-12);  // the prior term is >= 0
}

TEST_CASE("match_graphs: the prior goes through the fused solver with GWL's scaling") {
  // A constant prior P = c shifts every cost of the proximal step by the same amount, which
  // the Sinkhorn duals absorb: the plans must agree with the prior-free run. The prior-free
  // run uses the plain solver (epsilon = 2 beta), the prior run the fused one (alpha = 1/2,
  // M = 2P, epsilon = beta), so this checks that the two scalings coincide.
  const Index n = 80;
  const Sp G = gwot::barabasi_albert_graph(n, 2, 31);
  const Sp H = gwot::permute_graph(gwot::add_noise_edges(G, 0.1, 4), gwot::random_permutation(n, 6));
  gwot::GraphMatchingOptions o;
  o.node_weights = gwot::NodeWeighting::Uniform;
  o.beta = 0.02;
  o.outer_iterations = 60;
  o.keep_plan = true;
  const auto plain = gwot::match_graphs(G, H, o);
  o.prior_cost = gwot::Matrix<double>::Constant(n, n, 5.0);
  const auto fused = gwot::match_graphs(G, H, o);
  REQUIRE(plain.plan.rows() == n);
  REQUIRE(fused.plan.rows() == n);
  CHECK((plain.plan - fused.plan).cwiseAbs().maxCoeff() < 1e-9 * plain.plan.maxCoeff());
  CHECK(plain.correspondence == fused.correspondence);
  CHECK(fused.gw_value == doctest::Approx(plain.gw_value).epsilon(1e-8));
  CHECK(fused.objective == doctest::Approx(plain.gw_value + 2 * 5.0).epsilon(1e-8));
  CHECK(plain.objective == plain.gw_value);
  // A non-constant prior does change the plan.
  o.prior_cost(0, 0) = 0.0;
  const auto other = gwot::match_graphs(G, H, o);
  CHECK((other.plan - plain.plan).cwiseAbs().maxCoeff() > 1e-6 * plain.plan.maxCoeff());
}

TEST_CASE("refine_correspondence and edge_overlap") {
  const Index n = 120;
  const Sp G = gwot::barabasi_albert_graph(n, 3, 8);
  const auto perm = gwot::random_permutation(n, 2);
  const Sp H = gwot::permute_graph(G, perm);
  CHECK(gwot::edge_overlap(G, H, perm) == doctest::Approx(2.0 * double(gwot::count_edges(G))));
  // Spoil the true correspondence by 10 random transpositions; the local search must not
  // lower the overlap and here recovers (almost) all of it.
  std::vector<Index> spoiled = perm;
  const auto shuffle = gwot::random_permutation(n, 3);
  for (int k = 0; k < 10; ++k)
    std::swap(spoiled[std::size_t(shuffle[std::size_t(2 * k)])], spoiled[std::size_t(shuffle[std::size_t(2 * k + 1)])]);
  const double before = gwot::edge_overlap(G, H, spoiled);
  std::vector<Index> fixed = spoiled;
  const Index swaps = gwot::refine_correspondence(G, H, fixed, 10);
  const double after = gwot::edge_overlap(G, H, fixed);
  MESSAGE("refinement: " << swaps << " swaps, overlap " << before << " -> " << after << ", node correctness "
                         << gwot::node_correctness(spoiled, perm) << " -> " << gwot::node_correctness(fixed, perm));
  CHECK(is_permutation_of_range(fixed));
  CHECK(swaps > 0);
  CHECK(after > before);
  CHECK(gwot::node_correctness(fixed, perm) > gwot::node_correctness(spoiled, perm));
  // The truth is a fixed point: no swap can increase its (maximal) overlap.
  std::vector<Index> truth = perm;
  CHECK(gwot::refine_correspondence(G, H, truth, 5) == 0);
  CHECK(truth == perm);
  std::vector<Index> bad(std::size_t(n), 0);
  CHECK(contains(message_of([&] { (void)gwot::refine_correspondence(G, H, bad, 1); }), "not a permutation"));
}

// Its own CTest entry (gwot_ppi_data): missing data is reported as skipped there, and is a
// failure under CI=true, where the suite is meant to have it.
TEST_CASE("yeast PPI data") {
  const char* from_env = std::getenv("GWOT_PPI_DIR");
  const fs::path dir = from_env && *from_env ? fs::path(from_env) : fs::path(GWOT_PPI_DIR);
  if (!fs::exists(dir / "yeast_clean.mtx")) {
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true")
      FAIL("CI=true and the yeast PPI data is missing: no yeast_clean.mtx in " << dir.string()
                                                                               << " (set GWOT_PPI_DIR)");
    MESSAGE("yeast PPI data not found in " << dir.string() << " (set GWOT_PPI_DIR): test skipped");
    return;
  }
  const Sp clean = gwot::read_matrix_market((dir / "yeast_clean.mtx").string());
  CHECK(clean.rows() == 1004);
  CHECK(clean.cols() == 1004);
  CHECK(clean.nonZeros() == 8323);
  const Sp sym = gwot::symmetrize(clean);
  CHECK(gwot::count_edges(sym) == gwot::count_edges(clean));
  if (fs::exists(dir / "yeast_noise05.mtx") && fs::exists(dir / "yeast_noise05.truth")) {
    const Sp noisy = gwot::read_matrix_market((dir / "yeast_noise05.mtx").string());
    CHECK(noisy.rows() == 1004);
    CHECK(noisy.nonZeros() == 8739);
    const auto truth = gwot::read_index_file((dir / "yeast_noise05.truth").string());
    REQUIRE(truth.size() == 1004);
    CHECK(is_permutation_of_range(truth));
    // The truth maps the clean graph into the noisy one: (almost) every clean edge is there.
    const auto N = dense(gwot::symmetrize(noisy));
    Index kept = 0;
    for (Index k = 0; k < clean.outerSize(); ++k)
      for (Sp::InnerIterator it(clean, k); it; ++it)
        kept += N(truth[std::size_t(it.row())], truth[std::size_t(it.col())]) != 0 ? 1 : 0;
    CHECK(double(kept) >= 0.99 * double(clean.nonZeros()));
  }
}
