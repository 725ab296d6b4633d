// Structure of graphs given as sparse adjacency matrices: symmetrisation, edges, degrees and
// node weights. Part of the graph API (gwot/graph.hpp includes it).
//
// Graphs are sparse adjacency matrices (SparseMatrix<Scalar>, row-major CSR). An undirected
// graph is a symmetric matrix; a directed or "stored once" graph (each edge kept in one
// triangle, as the yeast PPI files do) is made undirected with symmetrize(A) = 0.5 (A + A^T),
// the convention of the GWL / S-GWL code (H. Xu, D. Luo, H. Zha, L. Carin, ICML 2019;
// H. Xu, D. Luo, L. Carin, "Scalable Gromov-Wasserstein learning for graph partitioning and
// matching", NeurIPS 2019).
#pragma once

#include <string_view>

#include "gwot/error.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// 0.5 (A + A^T) for a square A.
template <class Scalar>
SparseMatrix<Scalar> symmetrize(const SparseMatrix<Scalar>& A);

/// Number of undirected edges: pairs i < j with A_ij != 0 or A_ji != 0 (self-loops not
/// counted).
template <class Scalar>
Index count_edges(const SparseMatrix<Scalar>& A);

/// Structural degree of each node: the number of neighbours j != i with A_ij != 0 or
/// A_ji != 0 (so a graph stored in one triangle has the same degrees as its symmetrisation).
template <class Scalar>
Vector<double> degrees(const SparseMatrix<Scalar>& A);

/// Shortest-path hop counts of the undirected pattern (j != i with A_ij != 0 or A_ji != 0): entry
/// (i, j) = d(i, j) for 1 <= d(i, j) <= max_hops, by a breadth-first search from every node cut
/// at max_hops; farther pairs and the diagonal are not stored. A structure matrix for GW beyond
/// the adjacency (max_hops = 1 gives the 0/1 adjacency of the pattern). Symmetric; O(sum over
/// nodes of the edges within max_hops) time and memory. Throws gwot::invalid_argument for a
/// non-square A or max_hops < 1.
SparseMatrix<double> hop_distances(const SparseMatrix<double>& A, int max_hops);

/// Node weights of a graph: uniform or degree-based.
enum class NodeWeighting {
  Uniform,  ///< p_i = 1 / n.
  Degree,   ///< p_i proportional to (degree_i + offset)^power (S-GWL's DataIO: p ~ degree).
};

/// Node weights (a probability vector) of a graph. For Degree, w_i = (deg_i + offset)^power,
/// normalised. A positive offset keeps isolated nodes (degree 0) at a positive weight, so
/// every row of a transport plan can carry mass; with offset 0, isolated nodes get weight 0
/// (and a graph without edges falls back to uniform weights). power = 1 is S-GWL's
/// degree-proportional distribution; power < 1 flattens it towards uniform.
/// Throws gwot::invalid_argument for a non-square A, a negative offset or a non-finite power.
template <class Scalar>
Vector<double> node_weights(const SparseMatrix<Scalar>& A, NodeWeighting weighting,
                            double degree_power = 1.0, double degree_offset = 1.0);

/// "uniform", "degree".
std::string_view to_string(NodeWeighting w) noexcept;

}  // namespace gwot
