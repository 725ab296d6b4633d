#include "url/graph_cache.hpp"

#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

#include "marl/binary_io.hpp"
#include "url/sampling.hpp"

namespace spd::url {

namespace bin = spd::marl::bin;

SkillCaches::SkillCaches(int skills, int row_size, int capacity) : row_size_(row_size) {
  if (skills < 1) throw std::invalid_argument("SkillCaches: skills must be >= 1");
  caches_.reserve(static_cast<std::size_t>(skills));
  for (int z = 0; z < skills; ++z) caches_.emplace_back(row_size, capacity);
}

void SkillCaches::check_skill(int skill, const char* where) const {
  if (skill < 0 || skill >= skills())
    throw std::out_of_range(std::string(where) + ": skill " + std::to_string(skill) + " outside [0, " +
                            std::to_string(skills()) + ")");
}

void SkillCaches::push(int skill, std::span<const float> row) {
  check_skill(skill, "SkillCaches::push");
  caches_[static_cast<std::size_t>(skill)].push(row);
}

int SkillCaches::size(int skill) const {
  check_skill(skill, "SkillCaches::size");
  return caches_[static_cast<std::size_t>(skill)].size();
}

const RowFifo& SkillCaches::cache(int skill) const {
  check_skill(skill, "SkillCaches::cache");
  return caches_[static_cast<std::size_t>(skill)];
}

void SkillCaches::target_batch(int skill, int count, TargetSampling sampling, std::mt19937_64& rng,
                               std::vector<float>& out) const {
  const RowFifo& c = cache(skill);
  if (count < 0 || count > c.size())
    throw std::invalid_argument("SkillCaches::target_batch: " + std::to_string(count) + " rows asked of skill " +
                                std::to_string(skill) + ", which has " + std::to_string(c.size()));
  std::vector<int> idx;
  if (sampling == TargetSampling::Recent) {
    idx.resize(static_cast<std::size_t>(count));
    std::iota(idx.begin(), idx.end(), c.size() - count);
  } else {
    idx = sample_without_replacement(rng, c.size(), count);
  }
  c.gather(idx, out);
}

void SkillCaches::save(std::ostream& out) const {
  bin::write_tag(out, "spd.url.skill_caches.v1");
  bin::write<std::int32_t>(out, skills());
  for (const auto& c : caches_) c.save(out);
}

void SkillCaches::load(std::istream& in) {
  bin::expect_tag(in, "spd.url.skill_caches.v1");
  const auto z = bin::read<std::int32_t>(in, "the number of skill caches");
  if (z != skills())
    throw std::runtime_error("cache checkpoint: " + std::to_string(z) + " skills in the stream but " +
                             std::to_string(skills()) + " here");
  // All or nothing: a failure in skill k must not leave skills < k replaced.
  std::vector<RowFifo> loaded = caches_;
  for (auto& c : loaded) c.load(in);
  caches_ = std::move(loaded);
}

}  // namespace spd::url
