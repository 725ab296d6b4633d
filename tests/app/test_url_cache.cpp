// Row FIFOs and per-skill caches: FIFO order, the recent and uniform target batches,
// checkpoints; the url layer's random draws.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "url/graph_cache.hpp"
#include "url/row_fifo.hpp"
#include "url/sampling.hpp"

using namespace spd::url;

namespace {

std::vector<float> row_of(float v, int width) { return std::vector<float>(static_cast<std::size_t>(width), v); }

}  // namespace

TEST_CASE("url: RowFifo keeps the newest rows oldest-first and drops the oldest when full") {
  RowFifo f(2, 3);
  CHECK(f.size() == 0);
  for (int i = 0; i < 5; ++i) f.push(row_of(float(i), 2), 10 + i);
  REQUIRE(f.size() == 3);
  for (int i = 0; i < 3; ++i) {
    CHECK(f.row(i)[0] == float(i + 2));
    CHECK(f.row(i)[1] == float(i + 2));
    CHECK(f.label(i) == 12 + i);
  }
  CHECK_THROWS_AS(f.row(3), std::out_of_range);
  CHECK_THROWS_AS(f.push(row_of(1, 3)), std::invalid_argument);
  std::vector<float> out;
  const std::vector<int> idx = {2, 0};
  f.gather(idx, out);
  CHECK(out == std::vector<float>{4, 4, 2, 2});
  CHECK_THROWS_AS(RowFifo(0, 3), std::invalid_argument);
}

TEST_CASE("url: the recent target batch is the B newest graphs of the skill, in time order") {
  SkillCaches c(3, 4, 5);
  for (int i = 0; i < 7; ++i) c.push(1, row_of(float(i), 4));
  c.push(2, row_of(100, 4));
  CHECK(c.size(0) == 0);
  CHECK(c.size(1) == 5);
  CHECK(c.size(2) == 1);
  std::mt19937_64 rng(1);
  const auto before = rng;
  std::vector<float> out;
  c.target_batch(1, 3, TargetSampling::Recent, rng, out);
  REQUIRE(out.size() == 12);
  CHECK(out[0] == 4.0f);
  CHECK(out[4] == 5.0f);
  CHECK(out[8] == 6.0f);
  CHECK(rng == before);  // Recent draws nothing
  CHECK_THROWS_AS(c.target_batch(2, 2, TargetSampling::Recent, rng, out), std::invalid_argument);
  CHECK_THROWS_AS(c.push(3, row_of(0, 4)), std::out_of_range);
}

TEST_CASE("url: the uniform target batch draws distinct cached graphs, every one equally often") {
  SkillCaches c(2, 1, 10);
  for (int i = 0; i < 10; ++i) c.push(0, row_of(float(i), 1));
  std::mt19937_64 rng(7);
  std::vector<int> hits(10, 0);
  const int rounds = 4000;
  for (int r = 0; r < rounds; ++r) {
    std::vector<float> out;
    c.target_batch(0, 4, TargetSampling::Uniform, rng, out);
    REQUIRE(out.size() == 4);
    const std::set<float> distinct(out.begin(), out.end());
    CHECK(distinct.size() == 4);
    for (const float v : out) ++hits[static_cast<std::size_t>(v)];
  }
  // Each graph is in a batch with probability 0.4: 1600 expected, sd ~31.
  for (const int h : hits) CHECK(std::abs(h - 1600) < 160);

  std::mt19937_64 a(3), b(3);
  std::vector<float> oa, ob;
  c.target_batch(0, 6, TargetSampling::Uniform, a, oa);
  c.target_batch(0, 6, TargetSampling::Uniform, b, ob);
  CHECK(oa == ob);
}

TEST_CASE("url: caches survive a save/load round trip and reject bad streams by name") {
  SkillCaches c(2, 3, 4);
  for (int i = 0; i < 6; ++i) c.push(i % 2, row_of(float(i), 3));
  std::stringstream s;
  c.save(s);
  const std::string bytes = s.str();

  SkillCaches d(2, 3, 4);
  d.push(0, row_of(-1, 3));
  std::istringstream in(bytes);
  d.load(in);
  for (int z = 0; z < 2; ++z) {
    REQUIRE(d.size(z) == c.size(z));
    for (int i = 0; i < c.size(z); ++i) {
      const auto x = c.cache(z).row(i), y = d.cache(z).row(i);
      CHECK(std::equal(x.begin(), x.end(), y.begin()));
    }
  }
  // The FIFO continues where it was: the next push drops the oldest row.
  c.push(0, row_of(50, 3));
  d.push(0, row_of(50, 3));
  CHECK(d.cache(0).row(0)[0] == c.cache(0).row(0)[0]);

  SkillCaches wrong_capacity(2, 3, 5);
  std::istringstream in2(bytes);
  CHECK_THROWS_WITH_AS(wrong_capacity.load(in2), doctest::Contains("capacity"), std::runtime_error);
  SkillCaches wrong_skills(3, 3, 4);
  std::istringstream in3(bytes);
  CHECK_THROWS_WITH_AS(wrong_skills.load(in3), doctest::Contains("skills"), std::runtime_error);

  SkillCaches e(2, 3, 4);
  e.push(1, row_of(9, 3));
  std::istringstream cut(bytes.substr(0, bytes.size() - 5));
  CHECK_THROWS_WITH_AS(e.load(cut), doctest::Contains("truncated"), std::runtime_error);
  CHECK(e.size(1) == 1);  // unchanged by the failed load
  CHECK(e.size(0) == 0);
  std::istringstream garbage("not a cache at all, just some text");
  CHECK_THROWS_AS(e.load(garbage), std::runtime_error);
}

TEST_CASE("url: random draws are in range, unbiased, and fixed by the seed") {
  std::mt19937_64 rng(11);
  std::vector<int> hits(3, 0);
  for (int i = 0; i < 30000; ++i) ++hits[uniform_index(rng, 3)];
  for (const int h : hits) CHECK(std::abs(h - 10000) < 400);
  double mean = 0, sq = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = standard_normal(rng);
    mean += x;
    sq += x * x;
  }
  CHECK(std::abs(mean / 20000) < 0.03);
  CHECK(std::abs(sq / 20000 - 1.0) < 0.05);
  const auto s = sample_without_replacement(rng, 5, 5);
  CHECK(std::set<int>(s.begin(), s.end()).size() == 5);
  CHECK_THROWS_AS(sample_without_replacement(rng, 3, 4), std::invalid_argument);
  std::mt19937_64 a(5), b(5);
  CHECK(sample_without_replacement(a, 100, 10) == sample_without_replacement(b, 100, 10));
}
