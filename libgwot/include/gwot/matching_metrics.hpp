// Scores of a graph matching against the true correspondence, and the structural-twin classes
// that bound what any structure-only method can get right. Part of the graph API (gwot/graph.hpp
// includes it).
//
// A correspondence maps node i of G1 to node correspondence[i] of G2 (-1: unmatched).
//   node correctness NC          fraction of i with correspondence[i] == truth[i]
//   twin-aware node correctness  fraction of i matched to the true node of i or of one of i's
//                                structural twins in G1: swapping twins is an automorphism of
//                                G1, so no score computed from the adjacency matrices can tell
//                                these answers apart (docs/graph-matching.md, "Why about 85 %
//                                is the ceiling")
//   edge correctness EC          fraction of G1's edges {i, j} whose image {pi(i), pi(j)} is an
//                                edge of G2 (Kuchaiev et al., J. R. Soc. Interface 2010)
// Graphs are sparse adjacency matrices; an edge is a non-zero off-diagonal entry in either
// triangle (the pattern of A + A^T), whatever its weight.
#pragma once

#include <vector>

#include "gwot/error.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// Fraction (0..1) of nodes i with correspondence[i] == truth[i] (GWL's node correctness,
/// divided by 100). Throws unless both have the same non-zero size.
double node_correctness(const std::vector<Index>& correspondence, const std::vector<Index>& truth);

/// Structural-twin classes of a graph: a and b are twins when they have the same neighbours
/// (N(a) = N(b), open twins, never adjacent) or the same neighbours besides each other
/// (N[a] = N[b], closed twins, adjacent). No node has twins of both kinds, so the classes are
/// equivalence classes; isolated nodes form one class. Returns each node's class, numbered
/// 0, 1, ... in the order of the classes' first nodes (singletons included).
/// O(E log V) time, O(E) memory. Throws gwot::invalid_argument for a non-square A.
std::vector<Index> structural_twin_classes(const SparseMatrix<double>& A);

/// Number of classes of structural_twin_classes (max + 1; 0 for an empty vector).
Index count_classes(const std::vector<Index>& classes);

/// Fraction (0..1) of nodes i of G1 whose match is the true node of some j in i's class
/// (twin_class over G1's nodes, e.g. structural_twin_classes(C1)): correspondence[i] ==
/// truth[j] with twin_class[j] == twin_class[i]. Equals node_correctness when every class is a
/// singleton. Throws unless the three have the same non-zero size and truth's non-negative
/// entries are distinct.
double twin_aware_node_correctness(const std::vector<Index>& correspondence, const std::vector<Index>& truth,
                                   const std::vector<Index>& twin_class);

/// Fraction (0..1) of G1's edges {i, j} (i < j, an entry in either triangle of C1) with both ends
/// matched and {correspondence[i], correspondence[j]} an edge of G2. Throws for non-square
/// graphs, a correspondence of the wrong size or out of range, or a C1 without edges.
double edge_correctness(const SparseMatrix<double>& C1, const SparseMatrix<double>& C2,
                        const std::vector<Index>& correspondence);

}  // namespace gwot
