#pragma once
// Episodes as the pymarl episode runner stores them, the episode replay buffer, and the
// step-major training batch the learner consumes.
//
// An episode of length L (transitions) keeps L+1 observations/states/availabilities (the last is
// the state the episode ended in) and L+1 actions (the runner also picks an action in the final
// state, which TD(lambda) never uses but double Q's argmax needs the state for), L rewards and
// L stored terminal flags. "filled" is 1 for steps 0..L.
#include <cstdint>
#include <iosfwd>
#include <random>
#include <vector>

#include "envs/env.hpp"

namespace spd::marl {

struct Episode {
  envs::EnvSpec spec;
  int length = 0;                  // transitions recorded
  std::vector<float> obs;          // (limit+1) * n_agents * obs_dim
  std::vector<float> state;        // (limit+1) * state_dim
  std::vector<std::uint8_t> avail; // (limit+1) * n_agents * n_actions
  std::vector<std::int32_t> actions; // (limit+1) * n_agents
  std::vector<float> reward;       // limit
  std::vector<std::uint8_t> terminated;  // limit: the stored terminal flag (learning target)
  float episode_return = 0.0f;     // sum of the environment's rewards (for logging)
  bool won = false;                // the last step reported the task's success (not stored)

  explicit Episode(const envs::EnvSpec& s = {});
  void clear();                    // length 0, data zeroed (padding must read as zeros)
  int limit() const { return spec.episode_limit; }
  float* obs_at(int t) { return obs.data() + std::size_t(t) * spec.n_agents * spec.obs_dim; }
  float* state_at(int t) { return state.data() + std::size_t(t) * spec.state_dim; }
  std::uint8_t* avail_at(int t) { return avail.data() + std::size_t(t) * spec.n_agents * spec.n_actions; }
  std::int32_t* actions_at(int t) { return actions.data() + std::size_t(t) * spec.n_agents; }
  const float* obs_at(int t) const { return obs.data() + std::size_t(t) * spec.n_agents * spec.obs_dim; }
  const float* state_at(int t) const { return state.data() + std::size_t(t) * spec.state_dim; }
  const std::uint8_t* avail_at(int t) const { return avail.data() + std::size_t(t) * spec.n_agents * spec.n_actions; }
  const std::int32_t* actions_at(int t) const { return actions.data() + std::size_t(t) * spec.n_agents; }
};

// A batch of B episodes truncated to the longest one (T transitions, T+1 states), laid out
// step-major so that the agent network's rows for step t are contiguous: row (t*B + b)*n + i.
struct Batch {
  int B = 0, T = 0, n_agents = 0, n_actions = 0, obs_dim = 0, state_dim = 0;
  std::vector<float> obs;            // (T+1)*B*n x obs_dim
  std::vector<float> state;          // (T+1)*B x state_dim
  std::vector<std::uint8_t> avail;   // (T+1)*B*n x n_actions
  std::vector<std::int32_t> actions; // (T+1)*B*n
  std::vector<float> reward;         // T*B   (index t*B + b)
  std::vector<float> terminated;     // T*B
  std::vector<float> mask;           // T*B: filled[t] * (1 - terminated[t-1])
};

void gather_batch(const std::vector<const Episode*>& episodes, Batch& out);

// FIFO buffer of whole episodes (pymarl's ReplayBuffer): inserting into a full buffer replaces
// the oldest; sampling draws distinct episodes uniformly.
class ReplayBuffer {
 public:
  ReplayBuffer(const envs::EnvSpec& spec, int capacity);
  void insert(const Episode& episode);
  int size() const { return static_cast<int>(episodes_.size()); }
  int capacity() const { return capacity_; }
  bool can_sample(int batch_size) const { return size() >= batch_size; }
  // batch_size distinct episodes uniformly at random (as torch's randperm-based sampling).
  void sample(int batch_size, std::mt19937_64& rng, Batch& out) const;
  const Episode& at(int i) const { return episodes_[static_cast<std::size_t>(i)]; }
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  envs::EnvSpec spec_;
  int capacity_;
  std::size_t next_ = 0;  // slot the next insertion overwrites once full
  std::vector<Episode> episodes_;
};

}  // namespace spd::marl
