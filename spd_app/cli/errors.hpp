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

// A UsageError that every process of an mpirun job found alike, before any of them started to
// work: rank 0 reports it and all exit with status 2 (instead of one aborting the others).
class AllRanksError : public UsageError {
 public:
  using UsageError::UsageError;
};

}  // namespace spd::cli
