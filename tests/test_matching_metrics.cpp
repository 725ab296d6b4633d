// Tests of gwot/matching_metrics.hpp: node correctness, structural-twin classes (against a
// brute-force comparison of neighbourhoods, and as automorphisms), twin-aware node correctness
// and edge correctness (against a count over all node pairs); and hop_distances
// (graph_structure.hpp), the structure matrix beyond the adjacency, against Floyd-Warshall.
#include <doctest/doctest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "gwot/error.hpp"
#include "gwot/graph.hpp"
#include "graph_test_util.hpp"
#include "test_util.hpp"

using gwot::Index;
using namespace gwot::testing;  // test_util.hpp, graph_test_util.hpp
using Sp = gwot::SparseMatrix<double>;
using gwot::Matrix;

namespace {

Sp graph_of(Index n, const std::vector<std::pair<Index, Index>>& edges) {
  Sp A(n, n);
  for (auto [a, b] : edges) A.insert(a, b) = 1.0;  // stored once, as the PPI files
  A.makeCompressed();
  return A;
}

// Neighbour sets of the undirected pattern, by brute force over the dense matrix.
std::vector<std::set<Index>> neighbour_sets(const Sp& A) {
  const auto D = dense(A);
  std::vector<std::set<Index>> out(std::size_t(A.rows()));
  for (Index i = 0; i < A.rows(); ++i)
    for (Index j = 0; j < A.rows(); ++j)
      if (i != j && (D(i, j) != 0.0 || D(j, i) != 0.0)) out[std::size_t(i)].insert(j);
  return out;
}

}  // namespace

TEST_CASE("node_correctness") {
  CHECK(gwot::node_correctness({0, 1, 2, 3}, {0, 1, 3, 2}) == 0.5);
  CHECK(gwot::node_correctness({2, 0, 1}, {2, 0, 1}) == 1.0);
  CHECK(contains(message_of([] { (void)gwot::node_correctness({0}, {0, 1}); }), "correspondence"));
  CHECK(contains(message_of([] { (void)gwot::node_correctness({}, {}); }), "truth"));
}

TEST_CASE("structural_twin_classes: stars, cliques, paths and isolated nodes") {
  // Star 0-{1,2,3} (leaves: open twins), triangle 4-5-6 with a pendant 7 on 6 (4, 5: closed
  // twins), path 8-9-10-11 (none), isolated 12 and 13 (open twins: both have no neighbours).
  const Sp A = graph_of(14, {{0, 1}, {0, 2}, {0, 3}, {4, 5}, {5, 6}, {4, 6}, {6, 7}, {8, 9}, {9, 10}, {10, 11}});
  const std::vector<Index> c = gwot::structural_twin_classes(A);
  REQUIRE(c.size() == 14);
  CHECK(c == std::vector<Index>{0, 1, 1, 1, 2, 2, 3, 4, 5, 6, 7, 8, 9, 9});
  CHECK(gwot::count_classes(c) == 10);
  CHECK(gwot::count_classes({}) == 0);
  // K4: all four are closed twins; a self-loop changes nothing.
  Sp K = graph_of(4, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}, {2, 2}});
  CHECK(gwot::structural_twin_classes(K) == std::vector<Index>{0, 0, 0, 0});
  CHECK(contains(message_of([] { (void)gwot::structural_twin_classes(Sp(2, 3)); }), "not square"));
}

TEST_CASE("structural_twin_classes on random graphs: the brute-force relation, and each swap an automorphism") {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    // Sparse enough for many twins (leaves of one hub, isolated nodes).
    const Sp A = gwot::barabasi_albert_graph(60, 1, seed);
    const std::vector<Index> c = gwot::structural_twin_classes(A);
    const auto nb = neighbour_sets(A);
    Index pairs = 0;
    for (Index a = 0; a < A.rows(); ++a)
      for (Index b = a + 1; b < A.rows(); ++b) {
        std::set<Index> ca = nb[std::size_t(a)], cb = nb[std::size_t(b)];
        ca.insert(a);
        cb.insert(b);
        const bool twins = nb[std::size_t(a)] == nb[std::size_t(b)] || ca == cb;
        CHECK(twins == (c[std::size_t(a)] == c[std::size_t(b)]));
        if (!twins) continue;
        ++pairs;
        std::vector<Index> swap(std::size_t(A.rows()));
        for (Index i = 0; i < A.rows(); ++i) swap[std::size_t(i)] = i;
        std::swap(swap[std::size_t(a)], swap[std::size_t(b)]);
        const Sp S = gwot::symmetrize(A);
        CHECK(dense(gwot::permute_graph(S, swap)) == dense(S));
      }
    CHECK(pairs > 10);  // the check above saw twins
  }
}

TEST_CASE("twin_aware_node_correctness counts a match into the true node's twin class") {
  // Star 0-{1,2,3}: any arrangement of the leaves is as good as the truth.
  const Sp A = graph_of(4, {{0, 1}, {0, 2}, {0, 3}});
  const std::vector<Index> classes = gwot::structural_twin_classes(A);
  const std::vector<Index> truth{3, 0, 1, 2};
  const std::vector<Index> leaves_rotated{3, 1, 2, 0};  // the hub right, the leaves permuted
  CHECK(gwot::node_correctness(leaves_rotated, truth) == 0.25);
  CHECK(gwot::twin_aware_node_correctness(leaves_rotated, truth, classes) == 1.0);
  const std::vector<Index> hub_wrong{0, 3, 1, 2};  // hub and leaf 1 exchanged
  CHECK(gwot::twin_aware_node_correctness(hub_wrong, truth, classes) == 0.5);
  // Singleton classes: the same as node correctness; unmatched (-1) counts as wrong.
  const std::vector<Index> singletons{0, 1, 2, 3};
  CHECK(gwot::twin_aware_node_correctness(leaves_rotated, truth, singletons) == 0.25);
  CHECK(gwot::twin_aware_node_correctness({-1, 1, 2, 0}, truth, classes) == 0.75);
  CHECK(contains(message_of([&] { (void)gwot::twin_aware_node_correctness({0, 1}, truth, classes); }),
                 "correspondence"));
  CHECK(contains(message_of([&] { (void)gwot::twin_aware_node_correctness(truth, truth, {0, 1}); }), "twin_class"));
  CHECK(contains(message_of([&] { (void)gwot::twin_aware_node_correctness(truth, {3, 3, 1, 2}, classes); }),
                 "both to 3"));
}

TEST_CASE("edge_correctness against a count over all pairs") {
  const Sp A = gwot::barabasi_albert_graph(50, 2, 7);
  const Sp B = gwot::add_noise_edges(A, 0.2, 8);
  const std::vector<Index> perm = gwot::random_permutation(50, 9);
  const Sp C2 = gwot::permute_graph(B, perm);
  const auto D1 = dense(gwot::symmetrize(A)), D2 = dense(gwot::symmetrize(C2));
  for (const std::vector<Index>& pi : {perm, gwot::random_permutation(50, 10)}) {
    Index edges = 0, kept = 0;
    for (Index i = 0; i < 50; ++i)
      for (Index j = i + 1; j < 50; ++j)
        if (D1(i, j) != 0.0) {
          ++edges;
          kept += D2(pi[std::size_t(i)], pi[std::size_t(j)]) != 0.0 ? 1 : 0;
        }
    CHECK(gwot::edge_correctness(A, C2, pi) == doctest::Approx(double(kept) / double(edges)).epsilon(1e-15));
  }
  // The truth keeps every edge (noise only adds edges); unmatched ends lose theirs.
  CHECK(gwot::edge_correctness(A, C2, perm) == 1.0);
  std::vector<Index> partial = perm;
  partial[0] = -1;
  CHECK(gwot::edge_correctness(A, C2, partial) < 1.0);
  CHECK(contains(message_of([&] { (void)gwot::edge_correctness(A, C2, {0, 1}); }), "correspondence"));
  std::vector<Index> beyond = perm;
  beyond[3] = 50;
  CHECK(contains(message_of([&] { (void)gwot::edge_correctness(A, C2, beyond); }), "beyond C2's 50 nodes"));
  CHECK(contains(message_of([] { (void)gwot::edge_correctness(Sp(3, 3), Sp(3, 3), {0, 1, 2}); }), "no edges"));
}

TEST_CASE("hop_distances against Floyd-Warshall, cut at max_hops") {
  for (const std::uint64_t seed : {1u, 2u}) {
    CAPTURE(seed);
    Sp A = gwot::barabasi_albert_graph(40, 1, seed);  // a tree: long paths
    A.coeffRef(0, 0) = 1.0;                          // a self-loop is not a hop
    const auto D = dense(gwot::symmetrize(A));
    const Index n = A.rows();
    const double inf = 1e9;
    Matrix<double> F = Matrix<double>::Constant(n, n, inf);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j)
        if (i == j) F(i, j) = 0;
        else if (D(i, j) != 0.0) F(i, j) = 1;
    for (Index k = 0; k < n; ++k)
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j < n; ++j) F(i, j) = std::min(F(i, j), F(i, k) + F(k, j));
    for (const int max_hops : {1, 2, 3, 40}) {
      CAPTURE(max_hops);
      const auto H = dense(gwot::hop_distances(A, max_hops));
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j < n; ++j) {
          const double want = (i != j && F(i, j) <= max_hops) ? F(i, j) : 0.0;
          REQUIRE(H(i, j) == want);
        }
    }
  }
  CHECK(contains(message_of([] { (void)gwot::hop_distances(Sp(3, 3), 0); }), "max_hops"));
  CHECK(contains(message_of([] { (void)gwot::hop_distances(Sp(2, 3), 2); }), "not square"));
}
