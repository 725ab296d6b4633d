#pragma once
// The environments' random generator, a std::mt19937_64: the one draw they make from it besides
// raw output, and the codec of its state (MultiAgentEnv::rng_state / set_rng_state, written into
// checkpoints).
#include <random>
#include <string>

namespace spd::envs {

// lo + (hi - lo) * u, u from the top 53 bits of one output: numpy's random() construction.
// std::uniform_real_distribution is left to the library and would make start states differ
// between standard libraries.
double uniform(std::mt19937_64& rng, double lo, double hi);

// The state in the standard's text form, and its strict reading (std::invalid_argument
// "<who>: ..." for text that is not exactly one generator state). Checkpoints hold this text, so
// it must not change.
std::string generator_text(const std::mt19937_64& rng);
std::mt19937_64 parse_generator_text(const std::string& text, const char* who);

}  // namespace spd::envs
