#pragma once
// Synergy pattern graphs (SPG, paper section 4.1): the graph of one step has a node per agent
// (or tracked object) and edge weights w_ij = zeta(i, j) given by a synergy pattern function.
// The paper's and the reference's zeta is the Euclidean distance of the nodes' 2-D absolute
// positions (dense, symmetric, zero diagonal, no kernel or normalisation); other functions plug
// in through SynergyFunction.
#include <functional>
#include <span>
#include <vector>

#include "url/unsupervised_reward.hpp"

namespace spd::url {

// Writes the nodes x nodes weights (row-major) of one step into graph from the positions
// (nodes x 2, node-major). Weights must be finite and >= 0 (the paper's R_0^+).
using SynergyFunction = std::function<void(std::span<const float> positions, int nodes, std::span<float> graph)>;

// w_ij = ||p_i - p_j||_2, computed in double.
void euclidean_synergy(std::span<const float> positions, int nodes, std::span<float> graph);

// The graphs of every step of a segment, steps x nodes x nodes floats (overwrites out).
void segment_graphs(const SynergyFunction& zeta, const SegmentView& segment, std::vector<float>& out);

// Divides each graph of `graphs` (a whole number of nodes x nodes blocks) by its own mean
// off-diagonal weight, so that graphs of one shape at different sizes become equal (a graph whose
// weights are all 0 is left as it is). Returns the mean over the graphs of that mean weight
// (NaN when there is no graph). Used by url.graph_scale = mean_distance and the scale-free d_sp.
double divide_by_mean_distance(std::span<float> graphs, int nodes);

}  // namespace spd::url
