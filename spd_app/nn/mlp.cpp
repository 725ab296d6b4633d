#include "nn/mlp.hpp"

#include <stdexcept>

namespace spd::nn {

Mlp::Mlp(const std::vector<int>& widths, const std::string& name) {
  if (widths.size() < 2) throw std::invalid_argument("Mlp '" + name + "': needs an input and an output width");
  const std::size_t n = widths.size() - 1;
  for (std::size_t j = 0; j < n; ++j)
    layers.emplace_back(widths[j], widths[j + 1], n == 1 ? name : name + "." + std::to_string(2 * j));
}

void Mlp::reset_parameters(std::mt19937_64& rng) {
  for (Linear& l : layers) l.reset_parameters(rng);
}

int Mlp::in_features() const { return layers.empty() ? 0 : layers.front().in_features(); }
int Mlp::out_features() const { return layers.empty() ? 0 : layers.back().out_features(); }

void Mlp::forward(const ConstMatrixRef& x, Matrix& y, Cache& cache) const {
  if (layers.empty()) throw std::logic_error("Mlp::forward: the network has no layers");
  const std::size_t n = layers.size();
  cache.hidden.resize(n - 1);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    layers[j].forward(j == 0 ? x : ConstMatrixRef(cache.hidden[j - 1]), cache.hidden[j]);
    relu_inplace(cache.hidden[j]);
  }
  layers[n - 1].forward(n == 1 ? x : ConstMatrixRef(cache.hidden[n - 2]), y);
}

void Mlp::backward(const ConstMatrixRef& x, const Cache& cache, const ConstMatrixRef& dy, Matrix* dx) {
  const std::size_t n = layers.size();
  if (n == 0 || cache.hidden.size() != n - 1)
    throw std::invalid_argument("Mlp::backward: cache does not come from a forward of this network");
  dhidden_.resize(n - 1);
  for (std::size_t j = n; j-- > 0;) {
    const ConstMatrixRef in = j == 0 ? x : ConstMatrixRef(cache.hidden[j - 1]);
    const ConstMatrixRef d = j + 1 == n ? dy : ConstMatrixRef(dhidden_[j]);
    Matrix* d_in = j == 0 ? dx : &dhidden_[j - 1];
    layers[j].backward(in, d, d_in);
    if (j > 0) relu_backward_inplace(cache.hidden[j - 1], dhidden_[j - 1]);
  }
}

ParameterList Mlp::parameters() {
  ParameterList out;
  for (Linear& l : layers)
    for (Parameter* p : l.parameters()) out.push_back(p);
  return out;
}

}  // namespace spd::nn
