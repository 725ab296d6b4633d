#pragma once
// Shared helpers of the nn tests: the deterministic fills that tests/app/data/gen_nn_reference.py
// uses too, comparisons, and a central-difference gradient checker.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "nn/layers.hpp"

namespace spd::test {

using nn::Matrix;

// value[k] = scale * sin(0.7 k + phase), k row-major: the fill of tests/app/data/gen_nn_reference.py.
inline Matrix formula(int rows, int cols, double scale, double phase) {
  Matrix m(rows, cols);
  for (int k = 0; k < rows * cols; ++k) m.data()[k] = static_cast<float>(scale * std::sin(0.7 * k + phase));
  return m;
}

inline Matrix from_array(const float* a, int rows, int cols) {
  return Eigen::Map<const Matrix>(a, rows, cols);
}

inline double max_abs_diff(const Matrix& a, const Matrix& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  return (a - b).cwiseAbs().maxCoeff();
}

inline double weighted_sum(const Matrix& out, const Matrix& w) {
  return (out.cast<double>().array() * w.cast<double>().array()).sum();
}

// The gradients of every parameter of a module (GRUCell, QMixer, ...), back to back in
// parameters() order, as one 1 x n row.
template <class Module>
Matrix flat_grads(Module& module) {
  Eigen::Index n = 0;
  for (auto* p : module.parameters()) n += p->grad.size();
  Matrix out(1, n);
  n = 0;
  for (auto* p : module.parameters()) {
    std::copy(p->grad.data(), p->grad.data() + p->grad.size(), out.data() + n);
    n += p->grad.size();
  }
  return out;
}

// Central differences of loss() in every entry of `value` against `analytic`; returns the
// number of entries off by more than abs_tol + rel_tol * max(|analytic|, |fd|).
inline int gradient_mismatches(Matrix& value, const Matrix& analytic, const std::function<double()>& loss,
                               bool report = true, float h = 1e-2f, double rel_tol = 1e-2,
                               double abs_tol = 1e-3) {
  REQUIRE(analytic.rows() == value.rows());
  REQUIRE(analytic.cols() == value.cols());
  int bad = 0;
  for (Eigen::Index k = 0; k < value.size(); ++k) {
    const float v = value.data()[k];
    const float up = v + h, down = v - h;
    value.data()[k] = up;
    const double lp = loss();
    value.data()[k] = down;
    const double lm = loss();
    value.data()[k] = v;
    const double fd = (lp - lm) / (static_cast<double>(up) - static_cast<double>(down));
    const double a = analytic.data()[k];
    if (std::abs(a - fd) > abs_tol + rel_tol * std::max(std::abs(a), std::abs(fd))) {
      ++bad;
      if (report) MESSAGE("entry " << k << ": analytic " << a << ", finite difference " << fd);
    }
  }
  return bad;
}

// Shifts each bias of `lin` (by multiples of margin) until column j of values() - which moves
// one for one with bias j - stays at least `margin` from 0 in every row: finite differences
// must not straddle the kinks of ReLU and |.| (or ELU's jump in curvature).
inline void clear_of_zero(nn::Linear& lin, const std::function<Matrix()>& values, float margin) {
  for (Eigen::Index j = 0; j < lin.out_features(); ++j) {
    const float b0 = lin.bias.value(0, j);
    for (int k = 0; k < 64; ++k) {
      const int step = (k + 1) / 2 * (k % 2 == 0 ? -1 : 1);  // 0, +1, -1, +2, -2, ...
      lin.bias.value(0, j) = b0 + static_cast<float>(step) * margin;
      if (values().col(j).cwiseAbs().minCoeff() >= margin) break;
      REQUIRE(k < 63);
    }
  }
}

}  // namespace spd::test
