// Matrix and vector types used throughout the public API of libgwot.
//
// Dense matrices are row-major, like NumPy arrays, so that Python callers (and C callers
// with plain row-major buffers) pass their data without a copy. Solvers take inputs as
// Eigen::Ref views: a row-major Eigen matrix, a Map over a raw buffer or a block of either
// binds without copying; a column-major matrix is accepted too, but Eigen then makes one
// temporary row-major copy.
#pragma once

#include <Eigen/Core>

namespace gwot {

using Index = Eigen::Index;  // 64-bit signed on every supported platform

template <class Scalar>
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class Scalar>
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
template <class Scalar>
using IndexVector = Eigen::Matrix<Index, Eigen::Dynamic, 1>;

template <class Scalar>
using MatrixCRef = Eigen::Ref<const Matrix<Scalar>>;
template <class Scalar>
using VectorCRef = Eigen::Ref<const Vector<Scalar>>;

}  // namespace gwot
