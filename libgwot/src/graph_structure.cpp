// Structure helpers of gwot/graph_structure.hpp: symmetrisation, edge counts, degrees and
// node weights of graphs given as sparse adjacency matrices.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gwot/graph_structure.hpp"

#include <Eigen/SparseCore>
#include "graph_neighbours.hpp"
#include "validate.hpp"

namespace gwot {

template <class Scalar>
SparseMatrix<Scalar> symmetrize(const SparseMatrix<Scalar>& A) {
  if (A.rows() != A.cols())
    detail::throw_invalid_arg("symmetrize", "A", "is not square (" + std::to_string(A.rows()) +
                                                     " x " + std::to_string(A.cols()) + ")");
  const SparseMatrix<Scalar> At = A.transpose();
  SparseMatrix<Scalar> S = (A + At) * Scalar(0.5);
  S.makeCompressed();
  return S;
}


template <class Scalar>
Index count_edges(const SparseMatrix<Scalar>& A) {
  const auto nb = detail::neighbours(A, "count_edges");
  Index s = 0;
  for (const auto& v : nb) s += Index(v.size());
  return s / 2;
}

template <class Scalar>
Vector<double> degrees(const SparseMatrix<Scalar>& A) {
  const auto nb = detail::neighbours(A, "degrees");
  Vector<double> d(A.rows());
  for (Index i = 0; i < A.rows(); ++i) d(i) = double(nb[std::size_t(i)].size());
  return d;
}

template <class Scalar>
Vector<double> node_weights(const SparseMatrix<Scalar>& A, NodeWeighting weighting,
                            double degree_power, double degree_offset) {
  constexpr const char* fn = "node_weights";
  if (A.rows() != A.cols())
    detail::throw_invalid_arg(fn, "A", "is not square (" + std::to_string(A.rows()) + " x " +
                                           std::to_string(A.cols()) + ")");
  if (A.rows() == 0) detail::throw_invalid_arg(fn, "A", "has no nodes");
  if (!std::isfinite(degree_power))
    detail::throw_invalid_arg(fn, "degree_power", "must be finite");
  if (!(degree_offset >= 0) || !std::isfinite(degree_offset))
    detail::throw_invalid_arg(fn, "degree_offset", "must be finite and >= 0, got " + std::to_string(degree_offset));
  const Index n = A.rows();
  if (weighting == NodeWeighting::Uniform) return Vector<double>::Constant(n, 1.0 / double(n));
  Vector<double> d = degrees(A);
  Vector<double> w(n);
  for (Index i = 0; i < n; ++i) {
    const double x = d(i) + degree_offset;
    w(i) = x > 0 ? std::pow(x, degree_power) : 0.0;
  }
  const double s = w.sum();
  if (!(s > 0) || !std::isfinite(s)) return Vector<double>::Constant(n, 1.0 / double(n));
  return w / s;
}

template SparseMatrix<double> symmetrize<double>(const SparseMatrix<double>&);
template SparseMatrix<float> symmetrize<float>(const SparseMatrix<float>&);
SparseMatrix<double> hop_distances(const SparseMatrix<double>& A, int max_hops) {
  constexpr const char* fn = "hop_distances";
  if (max_hops < 1) detail::throw_invalid_arg(fn, "max_hops", "must be >= 1");
  const auto nb = detail::neighbours(A, fn);
  const Index n = A.rows();
  std::vector<Eigen::Triplet<double, Index>> entries;
  std::vector<int> depth(std::size_t(n), -1);
  std::vector<Index> frontier, next, seen;
  for (Index s = 0; s < n; ++s) {
    depth[std::size_t(s)] = 0;
    seen.assign(1, s);
    frontier.assign(1, s);
    for (int d = 1; d <= max_hops && !frontier.empty(); ++d) {
      next.clear();
      for (const Index u : frontier)
        for (const Index v : nb[std::size_t(u)])
          if (depth[std::size_t(v)] < 0) {
            depth[std::size_t(v)] = d;
            next.push_back(v);
            seen.push_back(v);
            entries.emplace_back(s, v, double(d));
          }
      frontier.swap(next);
    }
    for (const Index v : seen) depth[std::size_t(v)] = -1;  // reset only what this search touched
  }
  SparseMatrix<double> H(n, n);
  H.setFromTriplets(entries.begin(), entries.end());
  H.makeCompressed();
  return H;
}

template Index count_edges<double>(const SparseMatrix<double>&);
template Index count_edges<float>(const SparseMatrix<float>&);
template Vector<double> degrees<double>(const SparseMatrix<double>&);
template Vector<double> degrees<float>(const SparseMatrix<float>&);
template Vector<double> node_weights<double>(const SparseMatrix<double>&, NodeWeighting, double, double);
template Vector<double> node_weights<float>(const SparseMatrix<float>&, NodeWeighting, double, double);

}  // namespace gwot
