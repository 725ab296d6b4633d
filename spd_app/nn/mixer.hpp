#pragma once
// The QMIX mixing network of pymarl2 (nmix.Mixer), monotone in each agent's Q:
//   W1 = |Lin(S->hyper)-ReLU-Lin(hyper->n*E)(s)|   b1 = Lin(S->E)(s)
//   W2 = |Lin(S->hyper)-ReLU-Lin(hyper->E)(s)|     b2 = Lin(S->E)-ReLU-Lin(E->1)(s)   (V(s))
//   Q_tot = ELU(q . W1 + b1) . W2 + b2
// All rows (samples) are processed with matrix products; the per-sample q . W1 contraction is
// an elementwise multiply-add over the agents.
#include <random>

#include "nn/layers.hpp"

namespace spd::nn {

class QMixer {
 public:
  QMixer() = default;
  // Parameters are zero until reset_parameters; they are named after pymarl2's state_dict
  // ("mixer.hyper_w1.0.weight", ..., "mixer.hyper_b2.2.bias" for V).
  QMixer(int n_agents, int state_dim, int embed_dim = 32, int hypernet_embed = 64);
  void reset_parameters(std::mt19937_64& rng);
  int n_agents() const;
  int state_dim() const;

  struct Cache {
    Matrix s, a1, w1_raw, b1, a2, w2_raw, v1, pre, hidden;  // what backward needs
    Matrix q;
  };
  // q: N x n_agents, s: N x state_dim -> q_tot: N x 1.
  void forward(const ConstMatrixRef& q, const ConstMatrixRef& s, Matrix& q_tot,
               Cache* cache = nullptr) const;
  // Accumulates parameter gradients from dq_tot (N x 1); writes dq (N x n_agents) when not null.
  void backward(const Cache& cache, const ConstMatrixRef& dq_tot, Matrix* dq);
  ParameterList parameters();

  Linear hyper_w1_a, hyper_w1_b, hyper_b1, hyper_w2_a, hyper_w2_b, v_a, v_b;

 private:
  int n_agents_ = 0, embed_ = 0;
  Matrix dhidden_, dw1_, dw2_, da1_, da2_, dv1_;  // backward's buffers, reused between calls
};

}  // namespace spd::nn
