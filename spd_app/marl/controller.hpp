#pragma once
// Acting: pymarl's BasicMAC with the epsilon-greedy action selector, for one team in one
// environment. Epsilon follows pymarl's linear DecayThenFlat schedule in environment steps.
#include <cstdint>
#include <random>

#include "marl/agent_network.hpp"

namespace spd::marl {

struct EpsilonSchedule {
  double start = 1.0, finish = 0.05;
  long long anneal_steps = 100000;
  // max(finish, start - (start - finish) * t / anneal) (or finish at once when anneal is 0).
  double at(long long t_env) const;
};

class Controller {
 public:
  Controller(const envs::EnvSpec& spec, const AgentInputLayout& layout, int hidden_dim);
  void begin_episode();  // hidden state zero, no last action
  // obs: n x obs_dim, avail: n x n_actions; writes n actions. With probability epsilon per
  // agent an action is drawn uniformly among the available ones, otherwise the greedy one
  // (ties to the lowest index, as torch.max); unavailable actions are never chosen.
  void select_actions(const RnnAgent& agent, const float* obs, const std::uint8_t* avail, double epsilon,
                      std::mt19937_64& rng, std::int32_t* actions);

 private:
  envs::EnvSpec spec_;
  AgentInputLayout layout_;
  nn::Matrix inputs_, hidden_, q_;
  std::vector<std::int32_t> last_;
  bool first_ = true;
};

}  // namespace spd::marl
