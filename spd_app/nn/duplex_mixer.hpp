#pragma once
// The QPLEX mixing network (Wang, Ren, Liu, Yu, Zhang: "QPLEX: Duplex Dueling Multi-Agent
// Q-Learning", ICLR 2021) as pymarl2 runs it (its DMAQer with DMAQ_SI_Weight and the settings of
// its qplex.yaml: weighted head, "minus one", attention over the joint action; docs/qmix.md):
//   w_i = |W(s)_i| + 1e-10,  v_i = V(s)_i                 W, V: Linear-ReLU-Linear, S -> n
//   Q_i' = w_i Q_i + v_i,    A_i = w_i (Q_i - max_a Q_i)  (the transformed utility and advantage)
//   lambda_i(s, u) = sum_k (|key_k(s)| + 1e-10) sigmoid(agents_k(s))_i sigmoid(action_k(s, u))_i
//   Q_tot = sum_i Q_i' + sum_i A_i (lambda_i - 1)
// over K heads; key_k: S -> 1, agents_k: S -> n, action_k: (S + n A) -> n, each an MLP with
// `adv_layers` layers of width adv_embed. As in pymarl2, A_i enters as a constant (its
// gradient is stopped): the advantage term trains only the attention weights lambda, and the
// agents' Q and W, V learn through the first sum.
#include <random>
#include <vector>

#include "nn/mlp.hpp"

namespace spd::nn {

struct DuplexMixerShape {
  int n_agents = 0, state_dim = 0, n_actions = 0;
  int hypernet_embed = 64;   // width of W and V (pymarl2: hypernet_embed)
  int kernels = 4;           // K, attention heads (num_kernel)
  int adv_layers = 2;        // layers of each head's networks, 1-3 (adv_hypernet_layers)
  int adv_embed = 64;        // their hidden width (adv_hypernet_embed)
};

class DuplexMixer {
 public:
  DuplexMixer() = default;
  // Parameters are zero until reset_parameters; they are named after pymarl2's state_dict
  // ("mixer.hyper_w_final.0.weight", "mixer.V.2.bias", "mixer.si_weight.key_extractors.0.0.weight", ...)
  // and listed in its order. Throws std::invalid_argument on a shape out of range.
  explicit DuplexMixer(const DuplexMixerShape& shape);
  void reset_parameters(std::mt19937_64& rng);
  const DuplexMixerShape& shape() const { return shape_; }

  struct Head {
    Matrix key, agents, action;                      // the three networks' outputs
    Mlp::Cache key_cache, agents_cache, action_cache;
  };
  struct Cache {
    Matrix q, s, sa, w_raw, v, adv, lambda;  // sa = [s, one-hot joint action]
    Mlp::Cache w_cache, v_cache;
    std::vector<Head> heads;
  };
  // q: N x n (each agent's Q of its action in u), s: N x S, actions: N x n*A (u one-hot, agent
  // after agent), max_q: N x n (each agent's greedy Q) -> q_tot: N x 1.
  void forward(const ConstMatrixRef& q, const ConstMatrixRef& s, const ConstMatrixRef& actions,
               const ConstMatrixRef& max_q, Matrix& q_tot, Cache* cache = nullptr) const;
  // Accumulates parameter gradients from dq_tot (N x 1); writes dq (N x n) when not null.
  void backward(const Cache& cache, const ConstMatrixRef& dq_tot, Matrix* dq);
  ParameterList parameters();

  Mlp hyper_w_final, v;
  std::vector<Mlp> key_extractors, agents_extractors, action_extractors;

 private:
  DuplexMixerShape shape_;
  Matrix dw_, dv_, dlambda_, dkey_, dagents_, daction_;  // backward's buffers
};

}  // namespace spd::nn
