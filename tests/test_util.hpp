// Small helpers shared by the test files: reproducible point clouds and distance matrices.
#pragma once

#include <random>
#include <string>

#include "gwot/error.hpp"

#include "gwot/types.hpp"

namespace gwot::testing {

/// n points in d dimensions, i.i.d. standard normal, from a fixed seed.
inline Matrix<double> gaussian_points(Index n, Index d, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  Matrix<double> x(n, d);
  for (Index i = 0; i < n; ++i)
    for (Index k = 0; k < d; ++k) x(i, k) = N(rng);
  return x;
}

/// n weights drawn uniformly from [0.2, 1), scaled to the given total, from a fixed seed.
inline Vector<double> random_histogram(Index n, unsigned seed, double total = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.2, 1.0);
  Vector<double> w(n);
  for (Index i = 0; i < n; ++i) w[i] = U(rng);
  return w * (total / w.sum());
}

/// Uniform weights 1/n.
inline Vector<double> uniform(Index n) { return Vector<double>::Constant(n, 1.0 / double(n)); }

/// Squared Euclidean distances between the rows of x and the rows of y.
inline Matrix<double> sq_distances(const Matrix<double>& x, const Matrix<double>& y) {
  Matrix<double> D(x.rows(), y.rows());
  for (Index i = 0; i < x.rows(); ++i)
    for (Index j = 0; j < y.rows(); ++j) D(i, j) = (x.row(i) - y.row(j)).squaredNorm();
  return D;
}

template <class A, class B>
double max_abs_diff(const A& x, const B& y) {
  return (x.template cast<double>() - y.template cast<double>()).cwiseAbs().maxCoeff();
}

/// The message of the gwot::invalid_argument that f() throws, or "no exception".
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const gwot::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string("no exception");
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace gwot::testing
