// Synergy pattern graphs: the Euclidean SPG of one step, a segment's graphs, a plugged-in
// synergy function.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "url/synergy_graph.hpp"

using namespace spd::url;

TEST_CASE("url: the Euclidean SPG holds the pairwise distances, symmetric with a zero diagonal") {
  const std::vector<float> pos = {0.0f, 0.0f, 3.0f, 4.0f, -1.0f, 0.5f};  // 3 nodes
  std::vector<float> g(9, -7.0f);
  euclidean_synergy(pos, 3, g);
  CHECK(g[0] == 0.0f);
  CHECK(g[4] == 0.0f);
  CHECK(g[8] == 0.0f);
  CHECK(g[1] == doctest::Approx(5.0));
  CHECK(g[2] == doctest::Approx(std::hypot(1.0, 0.5)));
  CHECK(g[5] == doctest::Approx(std::hypot(4.0, 3.5)));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK(g[std::size_t(i * 3 + j)] == g[std::size_t(j * 3 + i)]);
  CHECK_THROWS_AS(euclidean_synergy(pos, 4, g), std::invalid_argument);
  std::vector<float> small(4);
  CHECK_THROWS_AS(euclidean_synergy(pos, 3, small), std::invalid_argument);
}

TEST_CASE("url: segment graphs are one SPG per step, in step order; synergy functions plug in") {
  // Two steps of two nodes: distances 1 and 2.
  const std::vector<float> pos = {0, 0, 1, 0, 0, 0, 0, 2};
  const SegmentView seg{2, 2, pos.data()};
  std::vector<float> out;
  segment_graphs(euclidean_synergy, seg, out);
  REQUIRE(out.size() == 8);
  CHECK(out == std::vector<float>{0, 1, 1, 0, 0, 2, 2, 0});

  // A squared-distance pattern function, as another zeta would be added.
  const SynergyFunction squared = [](std::span<const float> p, int n, std::span<float> g) {
    euclidean_synergy(p, n, g);
    for (auto& w : g) w *= w;
  };
  segment_graphs(squared, seg, out);
  CHECK(out == std::vector<float>{0, 1, 1, 0, 0, 4, 4, 0});
  CHECK_THROWS_AS(segment_graphs(euclidean_synergy, SegmentView{2, 2, nullptr}, out), std::invalid_argument);
}
