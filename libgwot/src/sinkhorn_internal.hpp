// Sinkhorn entry point for other solvers of the library (entropic and proximal GW): no input
// validation, and +inf entries of M allowed (they mean a zero kernel entry).
#pragma once

#include "gwot/sinkhorn.hpp"

namespace gwot::detail {

/// a, b: histograms of sizes M.rows(), M.cols(), already validated, total mass sa.
template <class S>
SinkhornResult<S> sinkhorn_unchecked(const S* a, const S* b, double sa, MatrixCRef<S> M, S reg,
                                     const SinkhornOptions& opt, const Vector<S>* warm_log_u);

}  // namespace gwot::detail
