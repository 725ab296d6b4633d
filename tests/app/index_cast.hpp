#pragma once
// The index conversion the tests use where a vector is indexed by an int.
#include <cstddef>

namespace spd::test {

// A function call, unlike std::size_t(n), cannot turn a declaration into a vexing parse.
constexpr std::size_t sz(long long i) { return static_cast<std::size_t>(i); }

}  // namespace spd::test
