// Exact low-rank factors of a square structure matrix (squared distances of points in R^d have
// rank at most d + 2), which make the GW products O(n m r) instead of O(n m (n + m)).
#pragma once

#include "gwot/types.hpp"

namespace gwot::detail {

/// H = U V^T exactly (relative Frobenius residual below tol), or ok = false.
struct LowRankFactor {
  bool ok = false;
  Matrix<double> U, V;
};

/// A randomized range finder with a fixed seed and at most n / 8 columns (n <= 8192), truncated
/// to the numerical rank; ok = false when A is not of low rank (the dense products are used then).
LowRankFactor low_rank_factor(const MatrixCRef<double>& A, double tol);

}  // namespace gwot::detail
