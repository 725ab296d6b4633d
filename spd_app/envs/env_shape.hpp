#pragma once
// An environment's shape: whether two are interchangeable for one team's networks (the same
// agents, observations, state and actions; episode length and win reporting may differ), and
// the checked spec of an environment a trainer is given.
#include <memory>
#include <stdexcept>
#include <string>

#include "envs/env.hpp"

namespace spd::envs {

inline bool same_shape(const EnvSpec& a, const EnvSpec& b) {
  return a.n_agents == b.n_agents && a.obs_dim == b.obs_dim && a.state_dim == b.state_dim && a.n_actions == b.n_actions;
}

// env's spec; throws std::invalid_argument "<owner>: no environment" when env is null (the
// trainers' constructors check their arguments this way).
inline const EnvSpec& spec_of(const std::unique_ptr<MultiAgentEnv>& env, const char* owner) {
  if (!env) throw std::invalid_argument(std::string(owner) + ": no environment");
  return env->spec();
}

// "4 agents, obs 16, state 28, 5 actions", for messages about a mismatch.
inline std::string shape_text(const EnvSpec& s) {
  return std::to_string(s.n_agents) + " agents, obs " + std::to_string(s.obs_dim) + ", state " +
         std::to_string(s.state_dim) + ", " + std::to_string(s.n_actions) + " actions";
}

}  // namespace spd::envs
