#include "url/synergy_graph.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace spd::url {

void euclidean_synergy(std::span<const float> positions, int nodes, std::span<float> graph) {
  const auto n = static_cast<std::size_t>(nodes);
  if (nodes < 1 || positions.size() != 2 * n || graph.size() != n * n)
    throw std::invalid_argument("euclidean_synergy: " + std::to_string(positions.size()) + " coordinates and " +
                                std::to_string(graph.size()) + " weights for " + std::to_string(nodes) + " nodes");
  for (std::size_t i = 0; i < n; ++i) {
    graph[i * n + i] = 0.0f;
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = double(positions[2 * i]) - double(positions[2 * j]);
      const double dy = double(positions[2 * i + 1]) - double(positions[2 * j + 1]);
      // Written to both halves from one value so the matrix is exactly symmetric.
      const auto w = static_cast<float>(std::sqrt(dx * dx + dy * dy));
      graph[i * n + j] = w;
      graph[j * n + i] = w;
    }
  }
}

void segment_graphs(const SynergyFunction& zeta, const SegmentView& segment, std::vector<float>& out) {
  if (segment.steps < 0 || segment.nodes < 1 || (segment.steps > 0 && segment.positions == nullptr))
    throw std::invalid_argument("segment_graphs: a segment of " + std::to_string(segment.steps) + " steps and " +
                                std::to_string(segment.nodes) + " nodes without positions");
  const auto n = static_cast<std::size_t>(segment.nodes);
  out.assign(static_cast<std::size_t>(segment.steps) * n * n, 0.0f);
  for (std::size_t t = 0; t < static_cast<std::size_t>(segment.steps); ++t)
    zeta(std::span<const float>(segment.positions + t * 2 * n, 2 * n), segment.nodes,
         std::span<float>(out.data() + t * n * n, n * n));
}

double divide_by_mean_distance(std::span<float> graphs, int nodes) {
  const auto n = static_cast<std::size_t>(nodes);
  if (nodes < 1 || graphs.size() % (n * n) != 0)
    throw std::invalid_argument("divide_by_mean_distance: " + std::to_string(graphs.size()) +
                                " weights are not a whole number of graphs of " + std::to_string(nodes) + " nodes");
  const std::size_t per_graph = n * n;
  double mean_sum = 0.0;
  std::size_t count = 0;
  for (std::size_t at = 0; at < graphs.size(); at += per_graph, ++count) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (i != j) sum += graphs[at + i * n + j];
    const double mean = n > 1 ? sum / double(n * (n - 1)) : 0.0;
    mean_sum += mean;
    if (mean > 0.0)
      for (std::size_t e = 0; e < per_graph; ++e) graphs[at + e] = float(graphs[at + e] / mean);
  }
  return count > 0 ? mean_sum / double(count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace spd::url
