#pragma once
// A stack of Linear layers with ReLU between them (none after the last): torch's
// nn.Sequential(Linear, ReLU, Linear, ...), or a bare Linear when there is one layer. The
// hypernetworks of the QPLEX mixer (nn/duplex_mixer.hpp) are built from it.
#include <random>
#include <string>
#include <vector>

#include "nn/layers.hpp"

namespace spd::nn {

class Mlp {
 public:
  Mlp() = default;
  // widths: input, hidden..., output (at least two entries). Parameters are named like the
  // state_dict of torch's Sequential: name + ".0", ".2", ... (name alone for a single layer).
  Mlp(const std::vector<int>& widths, const std::string& name);
  void reset_parameters(std::mt19937_64& rng);
  int in_features() const;
  int out_features() const;

  struct Cache {
    std::vector<Matrix> hidden;  // each hidden layer's output after its ReLU
  };
  // x: N x in -> y: N x out (y must not be x's storage).
  void forward(const ConstMatrixRef& x, Matrix& y, Cache& cache) const;
  // Accumulates every layer's gradients from dy (N x out), given the forward's x and cache;
  // writes dx when not null.
  void backward(const ConstMatrixRef& x, const Cache& cache, const ConstMatrixRef& dy, Matrix* dx);
  ParameterList parameters();

  std::vector<Linear> layers;

 private:
  std::vector<Matrix> dhidden_;  // backward's buffers, reused between calls
};

}  // namespace spd::nn
