// Sinkhorn entry point for other solvers of the library (entropic and proximal GW): no input
// validation, and +inf entries of M allowed (they mean a zero kernel entry).
#pragma once

#include <cmath>

#include "gwot/sinkhorn.hpp"

namespace gwot::detail {

/// Buffers a caller solving many problems of one size keeps between calls, so that no n x m
/// matrix is allocated (and page-faulted) per call.
template <class S>
struct SinkhornWorkspace {
  Matrix<S> K;     ///< kernel-mode scratch
  Matrix<S> plan;  ///< when the workspace is given, the plan is written here (not in the result)
  /// false: the caller does not read the result's transport_cost (NaN then), which saves a
  /// pass over M.
  bool transport_cost = true;
  /// The finite extremes of M when the caller has them (else min > max: computed here).
  double known_min = INFINITY, known_max = -INFINITY;
};

/// a, b: histograms of sizes M.rows(), M.cols(), already validated, total mass sa.
template <class S>
SinkhornResult<S> sinkhorn_unchecked(const S* a, const S* b, double sa, MatrixCRef<S> M, S reg,
                                     const SinkhornOptions& opt, const Vector<S>* warm_log_u,
                                     SinkhornWorkspace<S>* workspace = nullptr);

}  // namespace gwot::detail
