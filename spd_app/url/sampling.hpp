#pragma once
// Random draws of the url layer built from raw mt19937_64 output, so that a seed gives the same
// rewards on every standard library (the <random> distributions' algorithms are left to the
// implementation).
#include <cstdint>
#include <random>
#include <vector>

namespace spd::url {

// Uniform in [0, n) for n >= 1, unbiased (rejection of the incomplete top range).
std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n);
// Uniform in [0, 1) with 53 random bits.
double uniform01(std::mt19937_64& rng);
// N(0, 1) by Box-Muller (one value per call; the second one is not kept, so the stream
// position depends only on the number of calls).
double standard_normal(std::mt19937_64& rng);
// `count` distinct indices of [0, n), uniformly without replacement, in draw order (a partial
// Fisher-Yates shuffle). Requires count <= n.
std::vector<int> sample_without_replacement(std::mt19937_64& rng, int n, int count);

}  // namespace spd::url
