#include "nn/duplex_mixer.hpp"

#include <stdexcept>
#include <string>

#include "nn/detail.hpp"

namespace spd::nn {

namespace {

constexpr float kFloor = 1e-10f;  // pymarl2's "+ 1e-10" after both abs()

std::vector<int> head_widths(int in, int out, const DuplexMixerShape& sh) {
  std::vector<int> w{in};
  for (int l = 1; l < sh.adv_layers; ++l) w.push_back(sh.adv_embed);
  w.push_back(out);
  return w;
}

void sigmoid_inplace(Matrix& x) { x.array() = 1.0f / (1.0f + (-x.array()).exp()); }

}  // namespace

DuplexMixer::DuplexMixer(const DuplexMixerShape& sh) : shape_(sh) {
  if (sh.n_agents <= 0 || sh.state_dim <= 0 || sh.n_actions <= 0 || sh.hypernet_embed <= 0 || sh.kernels <= 0 ||
      sh.adv_embed <= 0)
    throw std::invalid_argument("DuplexMixer: agents, state, actions, widths and kernels must be > 0");
  if (sh.adv_layers < 1 || sh.adv_layers > 3)
    throw std::invalid_argument("DuplexMixer: adv_layers must be 1, 2 or 3 (pymarl2's adv_hypernet_layers), not " +
                                std::to_string(sh.adv_layers));
  const int n = sh.n_agents, S = sh.state_dim, SA = sh.state_dim + sh.n_agents * sh.n_actions;
  hyper_w_final = Mlp({S, sh.hypernet_embed, n}, "mixer.hyper_w_final");
  v = Mlp({S, sh.hypernet_embed, n}, "mixer.V");
  const std::string si = "mixer.si_weight.";
  for (int k = 0; k < sh.kernels; ++k)
    key_extractors.emplace_back(head_widths(S, 1, sh), si + "key_extractors." + std::to_string(k));
  for (int k = 0; k < sh.kernels; ++k)
    agents_extractors.emplace_back(head_widths(S, n, sh), si + "agents_extractors." + std::to_string(k));
  for (int k = 0; k < sh.kernels; ++k)
    action_extractors.emplace_back(head_widths(SA, n, sh), si + "action_extractors." + std::to_string(k));
}

void DuplexMixer::reset_parameters(std::mt19937_64& rng) {
  hyper_w_final.reset_parameters(rng);
  v.reset_parameters(rng);
  for (auto* group : {&key_extractors, &agents_extractors, &action_extractors})
    for (Mlp& m : *group) m.reset_parameters(rng);
}

void DuplexMixer::forward(const ConstMatrixRef& q, const ConstMatrixRef& s, const ConstMatrixRef& actions,
                          const ConstMatrixRef& max_q, Matrix& q_tot, Cache* cache) const {
  const DuplexMixerShape& sh = shape_;
  const Eigen::Index N = q.rows(), n = sh.n_agents;
  detail::check_shape("DuplexMixer::forward", "q", q.rows(), q.cols(), N, n);
  detail::check_shape("DuplexMixer::forward", "s", s.rows(), s.cols(), N, sh.state_dim);
  detail::check_shape("DuplexMixer::forward", "actions", actions.rows(), actions.cols(), N,
                      Eigen::Index(sh.n_agents) * sh.n_actions);
  detail::check_shape("DuplexMixer::forward", "max_q", max_q.rows(), max_q.cols(), N, n);
  // Target-network evaluations pass no cache; a per-thread one keeps them allocation-free.
  thread_local Cache local;
  Cache& c = cache != nullptr ? *cache : local;
  c.q = q;
  c.s = s;
  c.sa.resize(N, s.cols() + actions.cols());
  c.sa.leftCols(s.cols()) = s;
  c.sa.rightCols(actions.cols()) = actions;
  hyper_w_final.forward(s, c.w_raw, c.w_cache);
  v.forward(s, c.v, c.v_cache);
  const auto w = c.w_raw.array().abs() + kFloor;
  c.adv.array() = w * (q.array() - max_q.array());
  c.lambda.setZero(N, n);
  c.heads.resize(std::size_t(sh.kernels));
  for (std::size_t k = 0; k < c.heads.size(); ++k) {
    Head& h = c.heads[k];
    key_extractors[k].forward(s, h.key, h.key_cache);
    agents_extractors[k].forward(s, h.agents, h.agents_cache);
    action_extractors[k].forward(c.sa, h.action, h.action_cache);
    sigmoid_inplace(h.agents);  // kept after the sigmoid: backward needs only sigma
    sigmoid_inplace(h.action);
    c.lambda.array() += (h.agents.array() * h.action.array()).colwise() * (h.key.col(0).array().abs() + kFloor);
  }
  q_tot.resize(N, 1);
  q_tot.col(0) = (w * q.array() + c.v.array() + c.adv.array() * (c.lambda.array() - 1.0f)).rowwise().sum().matrix();
}

void DuplexMixer::backward(const Cache& c, const ConstMatrixRef& dq_tot, Matrix* dq) {
  const Eigen::Index N = c.s.rows(), n = shape_.n_agents;
  if (c.q.rows() != N || c.q.cols() != n || c.w_raw.rows() != N || c.lambda.rows() != N ||
      c.heads.size() != std::size_t(shape_.kernels))
    throw std::invalid_argument("DuplexMixer::backward: cache does not come from a forward of this mixer");
  detail::check_shape("DuplexMixer::backward", "dq_tot", dq_tot.rows(), dq_tot.cols(), N, 1);
  const auto g = dq_tot.col(0).array();

  // The first sum: d/dQ_i = w_i, d/dv_i = 1, d/dw_i = Q_i, and |x| has gradient sign(x)
  // (0 at 0, torch's abs backward).
  if (dq != nullptr) {
    dq->resize(N, n);
    dq->array() = (c.w_raw.array().abs() + kFloor).colwise() * g;
  }
  dw_.resize(N, n);
  dw_.array() = (c.q.array() * c.w_raw.array().sign()).colwise() * g;
  hyper_w_final.backward(c.s, c.w_cache, dw_, nullptr);
  dv_.resize(N, n);
  dv_.array().colwise() = g;
  v.backward(c.s, c.v_cache, dv_, nullptr);

  // The advantage term, A constant: d/dlambda_i = A_i.
  dlambda_.resize(N, n);
  dlambda_.array() = c.adv.array().colwise() * g;
  for (std::size_t k = 0; k < c.heads.size(); ++k) {
    const Head& h = c.heads[k];
    const auto key = h.key.col(0).array();
    const auto both = h.agents.array() * h.action.array();
    dkey_.resize(N, 1);
    dkey_.col(0).array() = (dlambda_.array() * both).rowwise().sum() * key.sign();
    key_extractors[k].backward(c.s, h.key_cache, dkey_, nullptr);
    const auto scaled = dlambda_.array().colwise() * (key.abs() + kFloor);
    dagents_.resize(N, n);
    dagents_.array() = scaled * h.action.array() * h.agents.array() * (1.0f - h.agents.array());
    agents_extractors[k].backward(c.s, h.agents_cache, dagents_, nullptr);
    daction_.resize(N, n);
    daction_.array() = scaled * h.agents.array() * h.action.array() * (1.0f - h.action.array());
    action_extractors[k].backward(c.sa, h.action_cache, daction_, nullptr);
  }
}

ParameterList DuplexMixer::parameters() {
  ParameterList out;
  const auto add = [&out](Mlp& m) {
    for (Parameter* p : m.parameters()) out.push_back(p);
  };
  add(hyper_w_final);
  add(v);
  for (auto* group : {&key_extractors, &agents_extractors, &action_extractors})
    for (Mlp& m : *group) add(m);
  return out;
}

}  // namespace spd::nn
