// Matrix and vector types used throughout the public API of libgwot.
//
// Dense matrices are row-major, like NumPy arrays, so that Python callers (and C callers
// with plain row-major buffers) pass their data without a copy. Solvers take inputs as
// Eigen::Ref views: a row-major Eigen matrix, a Map over a raw buffer or a block of either
// binds without copying; a column-major matrix is accepted too, but Eigen then makes one
// temporary row-major copy. Sparse matrices (graph adjacency, structure matrices) are
// row-major CSR with the same 64-bit Index.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

/// libgwot: optimal transport on graphs. The whole public API is in this namespace.
namespace gwot {

/// Index type of every size and position: 64-bit signed (Eigen::Index).
using Index = Eigen::Index;  // 64-bit signed on every supported platform

/// Dense row-major matrix (NumPy order).
template <class Scalar>
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Dense column vector.
template <class Scalar>
using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
/// A vector of indices (e.g. an assignment's row -> column map).
using Indices = Eigen::Matrix<Index, Eigen::Dynamic, 1>;
/// Former spelling of Indices, kept for source compatibility (the parameter is unused).
template <class Scalar>
using IndexVector = Indices;

/// Read-only view of a dense matrix: a row-major matrix, a Map or a block binds without a copy.
template <class Scalar>
using MatrixCRef = Eigen::Ref<const Matrix<Scalar>>;
/// Read-only view of a vector, bound without a copy.
template <class Scalar>
using VectorCRef = Eigen::Ref<const Vector<Scalar>>;

/// Row-major sparse matrix (CSR), e.g. a graph adjacency or GW structure matrix.
template <class Scalar>
using SparseMatrix = Eigen::SparseMatrix<Scalar, Eigen::RowMajor, Index>;

}  // namespace gwot
