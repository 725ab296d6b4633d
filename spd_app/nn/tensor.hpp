#pragma once
// Matrices and parameters of spd_app's networks. Rows are samples, columns features (the
// PyTorch layout: a Linear weight is out x in and y = x W^T + b), float32, row-major.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace spd::nn {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatrixRef = Eigen::Ref<Matrix>;
using ConstMatrixRef = Eigen::Ref<const Matrix>;

// A trainable tensor and its gradient (same shape). Backward passes accumulate into grad.
struct Parameter {
  std::string name;
  Matrix value;
  Matrix grad;
  void zero_grad() { grad.setZero(value.rows(), value.cols()); }
};

using ParameterList = std::vector<Parameter*>;

}  // namespace spd::nn
