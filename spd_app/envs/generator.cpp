#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include "envs/generator.hpp"

#include <sstream>
#include <stdexcept>

namespace spd::envs {

double uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1p-53;
  return lo + (hi - lo) * u;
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
