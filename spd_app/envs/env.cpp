#include "envs/env.hpp"

#include <stdexcept>

namespace spd::envs {

void MultiAgentEnv::synergy_positions(std::span<const float> observations, std::span<float> out) const {
  (void)observations;
  (void)out;
  throw std::logic_error("this environment defines no synergy-graph nodes");
}

}  // namespace spd::envs
