// The undirected neighbour lists of a sparse adjacency matrix (internal): what the structure
// helpers and the matching metrics count on.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "gwot/types.hpp"
#include "validate.hpp"

namespace gwot::detail {

/// Sorted neighbour lists of the undirected pattern: j != i with A_ij != 0 or A_ji != 0.
/// Throws gwot::invalid_argument (naming fn) for a non-square A.
template <class Scalar>
std::vector<std::vector<Index>> neighbours(const SparseMatrix<Scalar>& A, const char* fn) {
  if (A.rows() != A.cols())
    throw_invalid_arg(fn, "A", "is not square (" + std::to_string(A.rows()) + " x " + std::to_string(A.cols()) + ")");
  std::vector<std::vector<Index>> nb(static_cast<std::size_t>(A.rows()));
  for (Index k = 0; k < A.outerSize(); ++k)
    for (typename SparseMatrix<Scalar>::InnerIterator it(A, k); it; ++it)
      if (it.value() != Scalar(0) && it.row() != it.col()) {
        nb[std::size_t(it.row())].push_back(it.col());
        nb[std::size_t(it.col())].push_back(it.row());
      }
  for (auto& v : nb) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  return nb;
}

}  // namespace gwot::detail
