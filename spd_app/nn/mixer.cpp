#include "nn/mixer.hpp"

#include <stdexcept>
#include <string>

#include "nn/detail.hpp"

namespace spd::nn {

QMixer::QMixer(int n_agents, int state_dim, int embed_dim, int hypernet_embed)
    : hyper_w1_a(state_dim, hypernet_embed, "mixer.hyper_w1.0"),
      hyper_w1_b(hypernet_embed, n_agents * embed_dim, "mixer.hyper_w1.2"),
      hyper_b1(state_dim, embed_dim, "mixer.hyper_b1"),
      hyper_w2_a(state_dim, hypernet_embed, "mixer.hyper_w2.0"),
      hyper_w2_b(hypernet_embed, embed_dim, "mixer.hyper_w2.2"),
      v_a(state_dim, embed_dim, "mixer.hyper_b2.0"),
      v_b(embed_dim, 1, "mixer.hyper_b2.2"),
      n_agents_(n_agents),
      embed_(embed_dim) {}

void QMixer::reset_parameters(std::mt19937_64& rng) {
  for (Linear* l : {&hyper_w1_a, &hyper_w1_b, &hyper_b1, &hyper_w2_a, &hyper_w2_b, &v_a, &v_b})
    l->reset_parameters(rng);
}

int QMixer::n_agents() const { return n_agents_; }
int QMixer::state_dim() const { return hyper_b1.in_features(); }

void QMixer::forward(const ConstMatrixRef& q, const ConstMatrixRef& s, Matrix& q_tot,
                     Cache* cache) const {
  const Eigen::Index N = q.rows(), E = embed_;
  detail::check_shape("QMixer::forward", "q", q.rows(), q.cols(), N, n_agents_);
  detail::check_shape("QMixer::forward", "s", s.rows(), s.cols(), N, state_dim());
  // Target-network evaluations pass no cache; a per-thread one keeps them allocation-free.
  thread_local Cache local;
  Cache& c = cache != nullptr ? *cache : local;
  c.q = q;
  c.s = s;
  hyper_w1_a.forward(s, c.a1);
  relu_inplace(c.a1);
  hyper_w1_b.forward(c.a1, c.w1_raw);
  hyper_b1.forward(s, c.b1);
  hyper_w2_a.forward(s, c.a2);
  relu_inplace(c.a2);
  hyper_w2_b.forward(c.a2, c.w2_raw);
  v_a.forward(s, c.v1);
  relu_inplace(c.v1);
  v_b.forward(c.v1, q_tot);  // V(s), the b2 term
  // q W1 for each sample: W1 is row-major n x E inside a row of w1_raw (torch's view).
  c.pre = c.b1;
  for (int i = 0; i < n_agents_; ++i)
    c.pre.array() += c.w1_raw.middleCols(i * E, E).array().abs().colwise() * c.q.col(i).array();
  elu(c.pre, c.hidden);
  q_tot.col(0).array() += (c.hidden.array() * c.w2_raw.array().abs()).rowwise().sum();
}

void QMixer::backward(const Cache& c, const ConstMatrixRef& dq_tot, Matrix* dq) {
  const Eigen::Index N = c.s.rows(), E = embed_;
  if (c.q.rows() != N || c.q.cols() != n_agents_ || c.pre.rows() != N || c.w1_raw.rows() != N)
    throw std::invalid_argument("QMixer::backward: cache does not come from a forward of this mixer");
  detail::check_shape("QMixer::backward", "dq_tot", dq_tot.rows(), dq_tot.cols(), N, 1);
  const auto g = dq_tot.col(0).array();

  // V(s)
  v_b.backward(c.v1, dq_tot, &dv1_);
  relu_backward_inplace(c.v1, dv1_);
  v_a.backward(c.s, dv1_, nullptr);

  // W2 = |w2_raw|; d|x|/dx = sign(x) with sign(0) = 0 (torch's abs backward).
  dhidden_.resize(N, E);
  dhidden_.array() = c.w2_raw.array().abs().colwise() * g;
  dw2_.resize(N, E);
  dw2_.array() = (c.hidden.array() * c.w2_raw.array().sign()).colwise() * g;
  hyper_w2_b.backward(c.a2, dw2_, &da2_);
  relu_backward_inplace(c.a2, da2_);
  hyper_w2_a.backward(c.s, da2_, nullptr);

  // dhidden becomes dL/dpre = dL/db1.
  elu_backward_inplace(c.pre, c.hidden, dhidden_);
  hyper_b1.backward(c.s, dhidden_, nullptr);

  dw1_.resize(N, n_agents_ * E);
  if (dq != nullptr) dq->resize(N, n_agents_);
  for (int i = 0; i < n_agents_; ++i) {
    const auto w = c.w1_raw.middleCols(i * E, E).array();
    dw1_.middleCols(i * E, E).array() = (dhidden_.array() * w.sign()).colwise() * c.q.col(i).array();
    if (dq != nullptr) dq->col(i) = (dhidden_.array() * w.abs()).rowwise().sum().matrix();
  }
  hyper_w1_b.backward(c.a1, dw1_, &da1_);
  relu_backward_inplace(c.a1, da1_);
  hyper_w1_a.backward(c.s, da1_, nullptr);
}

ParameterList QMixer::parameters() {
  ParameterList out;
  for (Linear* l : {&hyper_w1_a, &hyper_w1_b, &hyper_b1, &hyper_w2_a, &hyper_w2_b, &v_a, &v_b})
    for (Parameter* p : l->parameters()) out.push_back(p);
  return out;
}

}  // namespace spd::nn
