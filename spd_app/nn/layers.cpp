#include "nn/layers.hpp"

#include <cmath>
#include <stdexcept>

#include "nn/detail.hpp"

namespace spd::nn {

Linear::Linear(int in_features, int out_features, const std::string& name) {
  if (in_features <= 0 || out_features <= 0)
    throw std::invalid_argument("Linear '" + name + "': in_features and out_features must be > 0");
  detail::init_parameter(weight, name + ".weight", out_features, in_features);
  detail::init_parameter(bias, name + ".bias", 1, out_features);
}

void Linear::reset_parameters(std::mt19937_64& rng) {
  const float bound = 1.0f / std::sqrt(static_cast<float>(in_features()));
  detail::fill_uniform(weight.value, bound, rng);
  detail::fill_uniform(bias.value, bound, rng);
}

int Linear::in_features() const { return static_cast<int>(weight.value.cols()); }
int Linear::out_features() const { return static_cast<int>(weight.value.rows()); }

void Linear::forward(const ConstMatrixRef& x, Matrix& y) const {
  detail::check_shape("Linear::forward", "x", x.rows(), x.cols(), x.rows(), in_features());
  y.resize(x.rows(), out_features());
  // Eigen's GEMM zero-fills its destination before accumulating; starting from the broadcast
  // bias instead saves a separate pass over y.
  y.rowwise() = bias.value.row(0);
  y.noalias() += x * weight.value.transpose();
}

void Linear::backward(const ConstMatrixRef& x, const ConstMatrixRef& dy, Matrix* dx) {
  detail::check_shape("Linear::backward", "x", x.rows(), x.cols(), x.rows(), in_features());
  detail::check_shape("Linear::backward", "dy", dy.rows(), dy.cols(), x.rows(), out_features());
  detail::ensure_grad(weight);
  detail::ensure_grad(bias);
  weight.grad.noalias() += dy.transpose() * x;
  detail::add_column_sums(dy, bias.grad.data());
  if (dx != nullptr) dx->noalias() = dy * weight.value;
}

ParameterList Linear::parameters() { return {&weight, &bias}; }

void relu_inplace(MatrixRef x) { x = x.cwiseMax(0.0f); }

void relu_backward_inplace(const ConstMatrixRef& y, MatrixRef dy) {
  detail::check_shape("relu_backward_inplace", "dy", dy.rows(), dy.cols(), y.rows(), y.cols());
  dy.array() = (y.array() > 0.0f).select(dy.array(), 0.0f);
}

void elu(const ConstMatrixRef& x, Matrix& y, float alpha) {
  y.resize(x.rows(), x.cols());
  // expm1 keeps the relative accuracy of small negative inputs, as torch's kernel does.
  y.array() = (x.array() > 0.0f).select(x.array(), alpha * x.array().expm1());
}

void elu_backward_inplace(const ConstMatrixRef& x, const ConstMatrixRef& y, MatrixRef dy,
                          float alpha) {
  detail::check_shape("elu_backward_inplace", "y", y.rows(), y.cols(), x.rows(), x.cols());
  detail::check_shape("elu_backward_inplace", "dy", dy.rows(), dy.cols(), x.rows(), x.cols());
  dy.array() *= (x.array() > 0.0f).select(1.0f, y.array() + alpha);
}

}  // namespace spd::nn
