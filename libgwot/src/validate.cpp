#include "validate.hpp"

#include <algorithm>
#include <cstdio>

namespace gwot::detail {

void throw_invalid(const char* function, const std::string& what) {
  throw gwot::invalid_argument(std::string(function) + ": " + what);
}

void throw_invalid_arg(const char* function, const char* arg, const std::string& problem) {
  throw gwot::invalid_argument(std::string(function) + ": argument '" + arg + "' " + problem);
}

std::string describe_index(Index i, Index j) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%lld, %lld)", static_cast<long long>(i), static_cast<long long>(j));
  return buf;
}

void require_equal_mass(const char* function, const char* arg_a, double sum_a, const char* arg_b,
                        double sum_b, double rel_tol) {
  const double scale = std::max(std::abs(sum_a), std::abs(sum_b));
  if (std::abs(sum_a - sum_b) > rel_tol * scale) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "arguments '%s' and '%s' have different total mass (%.17g vs %.17g, relative "
                  "difference %.3g > tolerance %.3g)",
                  arg_a, arg_b, sum_a, sum_b, std::abs(sum_a - sum_b) / scale, rel_tol);
    throw_invalid(function, buf);
  }
}

void require_size(const char* function, const char* arg, Index actual, Index expected,
                  const char* what) {
  if (actual != expected)
    throw_invalid_arg(function, arg,
                      "has size " + std::to_string(actual) + " but " + what + " is " +
                          std::to_string(expected));
}

}  // namespace gwot::detail
