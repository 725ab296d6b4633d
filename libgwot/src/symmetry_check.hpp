// Whether a structure matrix is symmetric, by POT's test |C - C^T| <= 1e-10 (internal; what
// Symmetry::Auto decides by).
#pragma once

#include <cmath>

#include "gwot/types.hpp"

namespace gwot::detail {

template <class S>
bool dense_symmetric(const MatrixCRef<S>& C) {
  return (C - C.transpose()).cwiseAbs().maxCoeff() <= S(1e-10);
}

template <class S>
bool sparse_symmetric(const SparseMatrix<S>& C) {
  const SparseMatrix<S> d = C - SparseMatrix<S>(C.transpose());
  for (Index k = 0; k < d.nonZeros(); ++k)
    if (std::abs(d.valuePtr()[k]) > S(1e-10)) return false;
  return true;
}

}  // namespace gwot::detail
