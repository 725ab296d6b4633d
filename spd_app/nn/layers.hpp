#pragma once
// Linear layer, ReLU and ELU with batched forward and backward passes.
#include <random>

#include "nn/tensor.hpp"

namespace spd::nn {

// y = x W^T + b. PyTorch default initialisation: W and b ~ U(-1/sqrt(in), 1/sqrt(in)).
class Linear {
 public:
  Linear() = default;
  // Parameters are zero until reset_parameters; they are named name + ".weight" / ".bias".
  Linear(int in_features, int out_features, const std::string& name);
  void reset_parameters(std::mt19937_64& rng);
  int in_features() const;
  int out_features() const;
  // x: N x in -> y: N x out (y is resized; it must not be x's storage).
  void forward(const ConstMatrixRef& x, Matrix& y) const;
  // Accumulates dW += dy^T x, db += colsum(dy); writes dx = dy W when dx is not null.
  void backward(const ConstMatrixRef& x, const ConstMatrixRef& dy, Matrix* dx);
  ParameterList parameters();
  Parameter weight;  // out x in
  Parameter bias;    // 1 x out
};

void relu_inplace(MatrixRef x);
// dx = dy where the forward output y > 0, else 0 (in place on dy).
void relu_backward_inplace(const ConstMatrixRef& y, MatrixRef dy);
// ELU with alpha (PyTorch default 1): x > 0 ? x : alpha (exp(x) - 1).
void elu(const ConstMatrixRef& x, Matrix& y, float alpha = 1.0f);
// dy *= (x > 0 ? 1 : y + alpha), from the forward input x and output y.
void elu_backward_inplace(const ConstMatrixRef& x, const ConstMatrixRef& y, MatrixRef dy,
                          float alpha = 1.0f);

}  // namespace spd::nn
