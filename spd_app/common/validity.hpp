#pragma once
// The validity convention of every options and configuration struct of spd_app, the one
// libgwot's options follow (docs/conventions.md, "Options, results, status"):
//   bool is_valid(std::string* why = nullptr) const;  false, with the first problem in *why
//   void validate() const;                            throws std::invalid_argument with it
// A struct derives from Validated<itself> and finds its first problem in a private
//   friend Validated;  std::string first_problem() const;  // empty when valid; names the field
#include <stdexcept>
#include <string>

namespace spd {

template <class Derived>
struct Validated {
  bool is_valid(std::string* why = nullptr) const {
    const std::string problem = static_cast<const Derived&>(*this).first_problem();
    if (problem.empty()) return true;
    if (why) *why = problem;
    return false;
  }
  void validate() const {
    if (std::string why; !is_valid(&why)) throw std::invalid_argument(why);
  }
};

}  // namespace spd
