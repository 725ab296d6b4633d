#include "marl/agent_network.hpp"

namespace spd::marl {

AgentInputLayout agent_input_layout(const envs::EnvSpec& spec, const QmixConfig& config) {
  return AgentInputLayout{spec.obs_dim, spec.n_actions, spec.n_agents, config.obs_last_action, config.obs_agent_id};
}

void build_agent_inputs(const AgentInputLayout& L, const float* obs, const std::int32_t* last_actions, int batch,
                        nn::Matrix& out, Eigen::Index row_offset) {
  const int n = L.n_agents;
  for (int b = 0; b < batch; ++b) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Index r = row_offset + Eigen::Index(b) * n + i;
      float* row = out.row(r).data();
      const float* o = obs + (std::size_t(b) * n + i) * L.obs_dim;
      std::copy(o, o + L.obs_dim, row);
      int c = L.obs_dim;
      if (L.last_action) {
        std::fill(row + c, row + c + L.n_actions, 0.0f);
        if (last_actions) row[c + last_actions[std::size_t(b) * n + i]] = 1.0f;
        c += L.n_actions;
      }
      if (L.agent_id) {
        std::fill(row + c, row + c + n, 0.0f);
        row[c + i] = 1.0f;
      }
    }
  }
}

void build_agent_inputs(const AgentInputLayout& L, const Batch& batch, nn::Matrix& out) {
  const int rows_per_step = batch.B * batch.n_agents;
  out.resize(Eigen::Index(batch.T + 1) * rows_per_step, L.size());
  for (int t = 0; t <= batch.T; ++t) {
    const float* obs = batch.obs.data() + std::size_t(t) * rows_per_step * batch.obs_dim;
    const std::int32_t* last = t > 0 ? batch.actions.data() + std::size_t(t - 1) * rows_per_step : nullptr;
    build_agent_inputs(L, obs, last, batch.B, out, Eigen::Index(t) * rows_per_step);
  }
}

RnnAgent::RnnAgent(int input_dim, int hidden_dim, int n_actions)
    : fc1(input_dim, hidden_dim, "agent.fc1"),
      rnn(hidden_dim, hidden_dim, "agent.rnn"),
      fc2(hidden_dim, n_actions, "agent.fc2") {}

void RnnAgent::reset_parameters(std::mt19937_64& rng) {
  fc1.reset_parameters(rng);
  rnn.reset_parameters(rng);
  fc2.reset_parameters(rng);
}

nn::ParameterList RnnAgent::parameters() {
  nn::ParameterList p;
  for (nn::Parameter* q : fc1.parameters()) p.push_back(q);
  for (nn::Parameter* q : rnn.parameters()) p.push_back(q);
  for (nn::Parameter* q : fc2.parameters()) p.push_back(q);
  return p;
}

void RnnAgent::step(const nn::ConstMatrixRef& inputs, nn::Matrix& hidden, nn::Matrix& q) const {
  nn::Matrix a1;
  fc1.forward(inputs, a1);
  nn::relu_inplace(a1);
  rnn.step(a1, hidden, hidden);
  fc2.forward(hidden, q);
}

void RnnAgent::forward_sequence(const nn::ConstMatrixRef& inputs, int steps, int N, nn::Matrix& q_all,
                                Cache& cache) const {
  fc1.forward(inputs, cache.a1);
  nn::relu_inplace(cache.a1);
  rnn.forward_sequence(cache.a1, steps, N, nn::Matrix(), cache.gru);
  fc2.forward(nn::GRUCell::outputs(cache.gru), q_all);
}

void RnnAgent::backward_sequence(const nn::ConstMatrixRef& inputs, Cache& cache, const nn::ConstMatrixRef& dq_all) {
  fc2.backward(nn::GRUCell::outputs(cache.gru), dq_all, &cache.dh);
  rnn.backward_sequence(cache.a1, cache.gru, cache.dh, &cache.da1);
  nn::relu_backward_inplace(cache.a1, cache.da1);
  fc1.backward(inputs, cache.da1, nullptr);
}

}  // namespace spd::marl
