#pragma once
// Helpers shared by the spd_nn sources (not part of the layer's API).
#include <algorithm>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "nn/tensor.hpp"

namespace spd::nn::detail {

// U(-bound, bound) from the top 24 bits of the generator: the same numbers on every standard
// library (std::uniform_real_distribution's algorithm is left to the implementation).
inline void fill_uniform(Matrix& m, float bound, std::mt19937_64& rng) {
  constexpr float kScale = 1.0f / 16777216.0f;  // 2^-24
  float* p = m.data();
  for (Eigen::Index k = 0; k < m.size(); ++k) {
    const float u = static_cast<float>(rng() >> 40) * kScale;
    p[k] = bound * (2.0f * u - 1.0f);
  }
}

inline void init_parameter(Parameter& p, const std::string& name, int rows, int cols) {
  p.name = name;
  p.value.setZero(rows, cols);
  p.grad.setZero(rows, cols);
}

// Backward passes accumulate; a gradient that was never sized (or was resized by hand) starts
// from zero instead of failing inside Eigen.
inline void ensure_grad(Parameter& p) {
  if (p.grad.rows() != p.value.rows() || p.grad.cols() != p.value.cols()) p.zero_grad();
}

// acc (a row of m.cols() floats) += the column sums of m. Blocks of rows are summed in float
// (vectorised along the contiguous rows) and the block sums added in double, so long columns
// (tens of thousands of rows) lose no more precision than a block of 256.
inline void add_column_sums(const ConstMatrixRef& m, float* acc) {
  constexpr Eigen::Index kBlock = 256;
  const auto cols = static_cast<std::size_t>(m.cols());
  std::vector<double> total(cols, 0.0);
  std::vector<float> part(cols);
  for (Eigen::Index r0 = 0; r0 < m.rows(); r0 += kBlock) {
    std::fill(part.begin(), part.end(), 0.0f);
    for (Eigen::Index r = r0; r < std::min(m.rows(), r0 + kBlock); ++r) {
      const float* row = m.data() + r * m.outerStride();
      for (std::size_t c = 0; c < cols; ++c) part[c] += row[c];
    }
    for (std::size_t c = 0; c < cols; ++c) total[c] += part[c];
  }
  for (std::size_t c = 0; c < cols; ++c) acc[c] += static_cast<float>(total[c]);
}

inline void check_shape(const char* where, const char* what, Eigen::Index rows, Eigen::Index cols,
                        Eigen::Index want_rows, Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols)
    throw std::invalid_argument(std::string(where) + ": " + what + " is " + std::to_string(rows) +
                                "x" + std::to_string(cols) + ", expected " +
                                std::to_string(want_rows) + "x" + std::to_string(want_cols));
}

}  // namespace spd::nn::detail
