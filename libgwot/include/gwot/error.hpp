// Exceptions thrown by libgwot for invalid input or invalid options.
//
// Numerical outcomes (non-convergence, overflow, infeasibility) are not exceptions: they are
// reported in the Status of a result. Exceptions are reserved for calls that cannot be given
// a meaning: NaN entries, negative weights, mismatched shapes, invalid options.
#pragma once

#include <stdexcept>
#include <string>

namespace gwot {

/// Raised when an argument or an option is invalid. The message names the argument and the
/// problem, e.g. "sinkhorn: argument 'M' has a NaN entry at (3, 7)".
class invalid_argument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace gwot
