#pragma once
// The agent network of pymarl2 (NRNNAgent), shared by all agents of a team:
//   x = ReLU(fc1([obs_i, onehot(last action_i), onehot(i)])); h' = GRUCell(x, h); Q_i = fc2(h').
// Inputs follow pymarl's BasicMAC._build_inputs; flags choose the last-action and agent-id parts.
#include <random>

#include "marl/episode.hpp"
#include "marl/qmix_config.hpp"
#include "nn/gru.hpp"
#include "nn/layers.hpp"

namespace spd::marl {

struct AgentInputLayout {
  int obs_dim = 0, n_actions = 0, n_agents = 0;
  bool last_action = true, agent_id = true;
  int size() const { return obs_dim + (last_action ? n_actions : 0) + (agent_id ? n_agents : 0); }
};

// The layout a team's networks use in spec's environment under config (obs_last_action,
// obs_agent_id): the one place that builds it, so learners, controllers and evaluation agree.
AgentInputLayout agent_input_layout(const envs::EnvSpec& spec, const QmixConfig& config);

// Rows for one step of `batch` teams: obs (batch*n x obs_dim, agent-minor), the previous actions
// (batch*n, or null at t = 0 for zeros), into out (batch*n x layout.size()).
void build_agent_inputs(const AgentInputLayout& layout, const float* obs, const std::int32_t* last_actions,
                        int batch, nn::Matrix& out, Eigen::Index row_offset = 0);

// All T+1 steps of a training batch, step-major (row (t*B + b)*n + i).
void build_agent_inputs(const AgentInputLayout& layout, const Batch& batch, nn::Matrix& out);

class RnnAgent {
 public:
  RnnAgent() = default;
  RnnAgent(int input_dim, int hidden_dim, int n_actions);
  void reset_parameters(std::mt19937_64& rng);
  nn::ParameterList parameters();
  int hidden_dim() const { return rnn.hidden_size(); }

  // One step for acting: inputs R x in, hidden R x H (updated in place) -> q R x A.
  void step(const nn::ConstMatrixRef& inputs, nn::Matrix& hidden, nn::Matrix& q) const;

  struct Cache {
    nn::Matrix a1;   // ReLU(fc1(x)), all steps; the GRU outputs stay in gru
    nn::GRUCell::Cache gru;
    nn::Matrix dh, da1;  // backward buffers, kept so that an update allocates nothing
  };
  // inputs: steps*N x in (step-major, N sequences); q_all: steps*N x A. Hidden starts at zero.
  void forward_sequence(const nn::ConstMatrixRef& inputs, int steps, int N, nn::Matrix& q_all, Cache& cache) const;
  // Accumulates every parameter gradient from dq_all (steps*N x A).
  void backward_sequence(const nn::ConstMatrixRef& inputs, Cache& cache, const nn::ConstMatrixRef& dq_all);

  nn::Linear fc1;
  nn::GRUCell rnn;
  nn::Linear fc2;
};

}  // namespace spd::marl
