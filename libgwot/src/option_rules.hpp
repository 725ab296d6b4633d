// The rules Options::is_valid() implementations are made of. Each returns true when the rule
// holds and otherwise stores the reason in *why (when given) and returns false, so an
// is_valid() is one && chain that stops at the first broken rule, and options that share a
// rule word it the same way ("tol must be finite and >= 0").
#pragma once

#include <cmath>
#include <string>
#include <utility>

namespace gwot::detail {

/// The "return false" of a rule or of an is_valid() check of its own.
inline bool invalid_option(std::string* why, std::string reason) {
  if (why) *why = std::move(reason);
  return false;
}

/// The reason with the meaning of a special value appended: "max_iter must be >= 0 (0 = no limit)".
inline std::string with_note(std::string reason, const char* note) {
  if (note && *note) reason += std::string(" (") + note + ")";
  return reason;
}

/// Counts and iteration limits.
inline bool option_at_least(std::string* why, const char* name, long long value, long long min,
                            const char* note = nullptr) {
  return value >= min ||
         invalid_option(why, with_note(std::string(name) + " must be >= " + std::to_string(min), note));
}

/// Tolerances and scales where 0 is allowed; NaN and infinity are not.
inline bool option_finite_nonnegative(std::string* why, const char* name, double value,
                                      const char* note = nullptr) {
  return (value >= 0 && std::isfinite(value)) ||
         invalid_option(why, with_note(std::string(name) + " must be finite and >= 0", note));
}

/// Step sizes and scales where 0 is meaningless.
inline bool option_finite_positive(std::string* why, const char* name, double value) {
  return (value > 0 && std::isfinite(value)) ||
         invalid_option(why, std::string(name) + " must be finite and > 0");
}

/// Options nested in options (GromovOptions::emd): the inner reason is given under the member's
/// name ("emd.max_iter must be >= 0 (0 = no limit)"), so the user sees which one to fix.
template <class Inner>
bool option_nested(std::string* why, const char* member, const Inner& inner) {
  std::string reason;
  return inner.is_valid(&reason) || invalid_option(why, std::string(member) + "." + reason);
}

}  // namespace gwot::detail
