#pragma once
// The validity convention of every options and configuration struct of spd_app, the one
// libgwot's options follow (docs/conventions.md, "Options, results, status"):
//   bool is_valid(std::string* why = nullptr) const;  false, with the first problem in *why
//   void validate() const;                            throws std::invalid_argument with it
// A struct finds its first problem in a private `std::string first_problem() const` (empty when
// valid; the message names the field or key) and defines the two through these functions.
#include <stdexcept>
#include <string>

namespace spd {

inline bool valid_unless(const std::string& problem, std::string* why) {
  if (problem.empty()) return true;
  if (why) *why = problem;
  return false;
}

inline void throw_if_problem(const std::string& problem) {
  if (!problem.empty()) throw std::invalid_argument(problem);
}

}  // namespace spd
