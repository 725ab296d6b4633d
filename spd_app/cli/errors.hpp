#pragma once
// The one error type that main turns into exit status 2: the user asked for something that
// cannot be done as asked (bad option, bad configuration, a run directory that would be
// overwritten). Everything else that escapes a subcommand is a runtime failure (status 1).
#include <stdexcept>

namespace spd::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace spd::cli
