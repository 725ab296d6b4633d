// Semi-relaxed Gromov-Wasserstein (srGW; C. Vincent-Cuaz, R. Flamary, M. Corneli, T. Vayer,
// N. Courty, "Semi-relaxed Gromov-Wasserstein divergence and applications on graphs", ICLR 2022;
// POT >= 0.9's ot.gromov.semirelaxed_gromov_wasserstein, square loss).
//
// Problem: given structure matrices C1 (n x n), C2 (m x m) and node weights p of the first
// space only, find
//     T* = argmin_{T >= 0, T 1 = p}  srGW(T) = sum_{i,j,k,l} (C1_ik - C2_jl)^2 T_ij T_kl,
// the column weights q = T^T 1 being free: the second space is re-weighted to fit the first.
// With the square loss,
//     srGW(T) = p^T C1^2 p + q^T C2^2 q - 2 <C1 T C2^T, T>        (C^2 elementwise),
// a quadratic in T whose gradient is 1 ((C2^2 + C2^2^T) q)^T - 2 (C1 T C2^T + C1^T T C2).
// Algorithm: conditional gradient (Frank-Wolfe) as in the paper: the linear problem over
// {T >= 0, T 1 = p} puts each row's mass p_i on its smallest gradient entry (first index on
// ties), followed by the exact line search of the quadratic on [0, 1]. One iteration costs
// a product C1 X C2^T with X the new vertex (one non-zero per row): O(nnz(C1) + n m^2), so a
// sparse C1 (a graph's adjacency) is partitioned in O(E m + n m^2) per iteration.
// Stopping rule (POT's): the relative or absolute change of the objective below tol_rel or
// tol_abs, or a vertex that does not descend (the Frank-Wolfe gap <= 0: a stationary point).
// The problem is not convex: the result is a stationary point that depends on the start.
//
// Graph partitioning (the paper's Sec. 4.1): srGW between a graph's adjacency C1 and the K x K
// identity C2 assigns each node to the column holding its mass (partition_graph below); srGW
// pays 1 per (weighted) edge cut and per non-adjacent pair put together, so it balances
// parts against cut edges, and columns may empty (the number of parts found can be < K).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gwot/gromov.hpp"
#include "gwot/status.hpp"
#include "gwot/types.hpp"

namespace gwot {

/// Options of semirelaxed_gromov_wasserstein (defaults: POT's).
struct SemiRelaxedGromovOptions {
  Symmetry symmetry = Symmetry::Auto;  ///< whether C1, C2 are symmetric (Auto: checked, |C - C^T| <= 1e-10)
  int max_iter = 10000;                ///< conditional-gradient iterations at most
  double tol_rel = 1e-9;               ///< stop when the relative change of the objective is below this
  double tol_abs = 1e-9;               ///< ... or its absolute change
  bool record_history = false;         ///< the objective after each iteration in the result's history

  /// True when the options are usable; otherwise false with the reason in *why.
  bool is_valid(std::string* why = nullptr) const;
  /// Throws gwot::invalid_argument naming the invalid option.
  void validate() const;
};

/// What semirelaxed_gromov_wasserstein returns.
struct SemiRelaxedGromovResult {
  Status status = Status::MaxIterations;  ///< Converged, MaxIterations, or NumericalFailure (the objective overflowed: message says so)
  int iterations = 0;                     ///< conditional-gradient iterations run
  Matrix<double> plan;                    ///< T (n x m), rows summing to p
  Vector<double> q;                       ///< T^T 1, the second space's fitted weights
  double value = 0.0;                     ///< srGW(T)
  double frank_wolfe_gap = 0.0;           ///< <grad, T - X> at the last vertex X (>= 0; 0 at a stationary point)
  std::vector<double> history;            ///< srGW after each iteration (record_history)
  std::string message;                    ///< human-readable summary

  /// True for Status::Converged.
  bool converged() const noexcept { return status == Status::Converged; }
};

/// srGW with a dense C1. Empty p means uniform; G0 empty means p (1/m) 1^T (POT's start),
/// otherwise G0 must be non-negative with rows summing to p (to 1e-6 of the total mass; they
/// are then rescaled to p exactly, so the plan's rows are p to rounding).
/// Throws gwot::invalid_argument for non-square or non-finite structures, a bad p or G0.
SemiRelaxedGromovResult semirelaxed_gromov_wasserstein(MatrixCRef<double> C1, MatrixCRef<double> C2,
                                                       VectorCRef<double> p = Vector<double>(),
                                                       const SemiRelaxedGromovOptions& options = {},
                                                       MatrixCRef<double> G0 = Matrix<double>());
/// \overload
/// A sparse C1 (e.g. a graph's adjacency; its zeros are structure values 0).
SemiRelaxedGromovResult semirelaxed_gromov_wasserstein(const SparseMatrix<double>& C1, MatrixCRef<double> C2,
                                                       VectorCRef<double> p = Vector<double>(),
                                                       const SemiRelaxedGromovOptions& options = {},
                                                       MatrixCRef<double> G0 = Matrix<double>());

/// Options of partition_graph.
struct GraphPartitionOptions {
  SemiRelaxedGromovOptions srgw = {};  ///< the solver's options
  /// Random starts (each a row-stochastic plan with U(0.5, 1.5) entries before normalisation,
  /// from mt19937_64(seed + restart)); the start with the smallest srGW value is kept.
  int restarts = 5;
  std::uint64_t seed = 0;   ///< see restarts
  bool symmetrize = true;   ///< use 0.5 (A + A^T), as the matching front end does

  bool is_valid(std::string* why = nullptr) const;  ///< see SemiRelaxedGromovOptions
  void validate() const;                            ///< see SemiRelaxedGromovOptions
};

/// What partition_graph returns.
struct GraphPartition {
  std::vector<Index> labels;  ///< each node's part, renumbered 0, 1, ... in order of first node
  Index parts = 0;            ///< number of non-empty parts (<= K)
  double value = 0.0;         ///< srGW of the kept start
  int iterations = 0;         ///< conditional-gradient iterations summed over the starts
  SemiRelaxedGromovResult best;  ///< the kept start's full result
};

/// Partitions a graph into at most K parts by srGW against the K x K identity, uniform node
/// weights; node i goes to argmax_j T_ij. Throws gwot::invalid_argument for a non-square A,
/// K < 1, or an entry of A that is not finite or beyond 1e150 in magnitude.
GraphPartition partition_graph(const SparseMatrix<double>& A, Index K, const GraphPartitionOptions& options = {});

/// Normalised mutual information of two labellings of the same nodes, arithmetic-mean
/// normalisation NMI = 2 I(a; b) / (H(a) + H(b)) (scikit-learn's default; 1 for identical
/// partitions up to renaming, 1 as well when both have one part). Labels are any integers.
/// Throws unless both have the same non-zero size.
double normalized_mutual_information(const std::vector<Index>& a, const std::vector<Index>& b);

/// Newman's modularity Q = sum_c (e_c / E - (d_c / 2E)^2) of a partition of an undirected graph
/// (edge weights of 0.5 (A + A^T), self-loops ignored): e_c the weight inside part c, d_c its
/// parts' degree sum. Throws for a non-square A, a labelling of the wrong size or a graph
/// without edges.
double modularity(const SparseMatrix<double>& A, const std::vector<Index>& labels);

}  // namespace gwot
