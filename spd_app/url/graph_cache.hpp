#pragma once
// The per-skill caches (lambda^{pi_k} of the paper, the reference's Cache, one per skill) of
// fixed-size rows: SPD keeps the step's graph (nodes x nodes floats), WURL its feature
// (nodes x 2 floats). Each cache is a FIFO of capacity cache_size; the target batch of a skill
// is what a segment of another skill is compared with.
#include <iosfwd>
#include <random>
#include <span>
#include <vector>

#include "url/row_fifo.hpp"
#include "url/url_config.hpp"

namespace spd::url {

class SkillCaches {
 public:
  SkillCaches(int skills, int row_size, int capacity);

  void push(int skill, std::span<const float> row);
  int size(int skill) const;
  int skills() const { return static_cast<int>(caches_.size()); }
  int row_size() const { return row_size_; }
  const RowFifo& cache(int skill) const;

  // Appends `count` rows of `skill` to out (row-major):
  //   Recent:  the `count` newest, oldest first (the reference's Cache.dump(count)), so a
  //            target batch that is one whole episode keeps its time order;
  //   Uniform: `count` distinct rows drawn uniformly, in draw order (uses rng).
  // Requires count <= size(skill).
  void target_batch(int skill, int count, TargetSampling sampling, std::mt19937_64& rng,
                    std::vector<float>& out) const;

  // Binary, every skill's cache; load() requires the same skills, row size and capacity.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  void check_skill(int skill, const char* where) const;
  int row_size_;
  std::vector<RowFifo> caches_;
};

// SPD's graph caches: rows of nodes x nodes floats.
inline SkillCaches make_graph_caches(int skills, int nodes, int capacity) {
  return SkillCaches(skills, nodes * nodes, capacity);
}

}  // namespace spd::url
