#include "envs/env.hpp"

#include <sstream>
#include <stdexcept>

namespace spd::envs {

void MultiAgentEnv::synergy_positions(std::span<const float> observations, std::span<float> out) const {
  (void)observations;
  (void)out;
  throw std::logic_error("this environment defines no synergy-graph nodes");
}

std::string generator_text(const std::mt19937_64& rng) {
  std::ostringstream os;
  os << rng;
  return os.str();
}

std::mt19937_64 parse_generator_text(const std::string& text, const char* who) {
  std::istringstream is(text);
  std::mt19937_64 restored;
  is >> restored;
  if (is.fail()) throw std::invalid_argument(std::string(who) + ": not a std::mt19937_64 state");
  is >> std::ws;
  if (!is.eof()) throw std::invalid_argument(std::string(who) + ": trailing text after the generator state");
  return restored;
}

}  // namespace spd::envs
