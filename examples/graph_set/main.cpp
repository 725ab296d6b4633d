// Distance between empirical distributions of small graphs with gwot::graph_set_discrepancy:
// 10 noisy "line" formations of 4 agents are compared with 12 line formations and with 12
// "square" formations; the line set is the nearest, and each graph gets its matched cost.
#include <gwot/gwot.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

// count formations of 4 points around a template shape, as 4 x 4 distance matrices.
std::vector<double> formations(int count, bool square, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  const double line[4][2] = {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
  const double sq[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<double> g;
  for (int c = 0; c < count; ++c) {
    double x[4], y[4];
    for (int i = 0; i < 4; ++i) {
      x[i] = (square ? sq[i][0] : line[i][0]) + noise(rng);
      y[i] = (square ? sq[i][1] : line[i][1]) + noise(rng);
    }
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) g.push_back(std::hypot(x[i] - x[j], y[i] - y[j]));
  }
  return g;
}

int main() {
  const auto current = formations(10, false, 1);
  const auto lines = formations(12, false, 2), squares = formations(12, true, 3);
  const std::vector<gwot::GraphBatch<double>> others{{lines.data(), 12, 4}, {squares.data(), 12, 4}};
  const auto r = gwot::graph_set_discrepancy(gwot::GraphBatch<double>{current.data(), 10, 4}, others);
  std::printf("%s\n", r.message.c_str());
  std::printf("matched discrepancy to the line set %.5f, to the square set %.5f\n", r.matched_sum[0], r.matched_sum[1]);
  std::printf("per-graph costs against the nearest set:");
  for (int t = 0; t < 10; ++t) std::printf(" %.4f", r.per_graph[t]);
  std::printf("\n");
  return r.nearest == 0 ? 0 : 1;
}
