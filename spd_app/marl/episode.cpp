#include "marl/episode.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "marl/binary_io.hpp"

namespace spd::marl {

Episode::Episode(const envs::EnvSpec& s) : spec(s) {
  const std::size_t steps = std::size_t(s.episode_limit) + 1;
  obs.assign(steps * s.n_agents * s.obs_dim, 0.0f);
  state.assign(steps * s.state_dim, 0.0f);
  avail.assign(steps * s.n_agents * s.n_actions, 0);
  actions.assign(steps * s.n_agents, 0);
  reward.assign(std::size_t(s.episode_limit), 0.0f);
  terminated.assign(std::size_t(s.episode_limit), 0);
}

void Episode::clear() {
  length = 0;
  episode_return = 0.0f;
  won = false;
  std::fill(obs.begin(), obs.end(), 0.0f);
  std::fill(state.begin(), state.end(), 0.0f);
  std::fill(avail.begin(), avail.end(), std::uint8_t{0});
  std::fill(actions.begin(), actions.end(), 0);
  std::fill(reward.begin(), reward.end(), 0.0f);
  std::fill(terminated.begin(), terminated.end(), std::uint8_t{0});
}

void gather_batch(const std::vector<const Episode*>& episodes, Batch& out) {
  if (episodes.empty()) throw std::invalid_argument("gather_batch: no episodes");
  const envs::EnvSpec& s = episodes.front()->spec;
  const int B = static_cast<int>(episodes.size());
  int T = 0;
  for (const Episode* e : episodes) T = std::max(T, e->length);
  if (T == 0) throw std::invalid_argument("gather_batch: every episode is empty");
  const int n = s.n_agents, A = s.n_actions, O = s.obs_dim, S = s.state_dim;
  out.B = B; out.T = T; out.n_agents = n; out.n_actions = A; out.obs_dim = O; out.state_dim = S;
  const std::size_t states = std::size_t(T + 1) * B;
  out.obs.assign(states * n * O, 0.0f);
  out.state.assign(states * S, 0.0f);
  out.avail.assign(states * n * A, 0);
  out.actions.assign(states * n, 0);
  out.reward.assign(std::size_t(T) * B, 0.0f);
  out.terminated.assign(std::size_t(T) * B, 0.0f);
  out.mask.assign(std::size_t(T) * B, 0.0f);
  for (int b = 0; b < B; ++b) {
    const Episode& e = *episodes[std::size_t(b)];
    if (e.spec.n_agents != n || e.spec.obs_dim != O || e.spec.state_dim != S || e.spec.n_actions != A)
      throw std::invalid_argument("gather_batch: episodes of different shapes");
    // Steps past an episode's end stay zero, as in pymarl's zero-padded episode batch.
    for (int t = 0; t <= e.length; ++t) {
      const std::size_t row = std::size_t(t) * B + b;
      std::memcpy(&out.obs[row * n * O], e.obs_at(t), sizeof(float) * n * O);
      std::memcpy(&out.state[row * S], e.state_at(t), sizeof(float) * S);
      std::memcpy(&out.avail[row * n * A], e.avail_at(t), std::size_t(n) * A);
      std::memcpy(&out.actions[row * n], e.actions_at(t), sizeof(std::int32_t) * n);
    }
    for (int t = 0; t < T; ++t) {
      const std::size_t k = std::size_t(t) * B + b;
      const bool filled = t <= e.length;
      if (t < e.length) {
        out.reward[k] = e.reward[std::size_t(t)];
        out.terminated[k] = e.terminated[std::size_t(t)];
      }
      const float prev_term = t > 0 && t - 1 < e.length ? float(e.terminated[std::size_t(t - 1)]) : 0.0f;
      out.mask[k] = filled ? 1.0f - prev_term : 0.0f;
    }
  }
}

ReplayBuffer::ReplayBuffer(const envs::EnvSpec& spec, int capacity) : spec_(spec), capacity_(capacity) {
  if (capacity < 1) throw std::invalid_argument("ReplayBuffer: capacity must be >= 1 episode");
}

void ReplayBuffer::insert(const Episode& episode) {
  if (static_cast<int>(episodes_.size()) < capacity_) {
    episodes_.push_back(episode);
  } else {
    episodes_[next_] = episode;
    next_ = (next_ + 1) % std::size_t(capacity_);
  }
}

void ReplayBuffer::sample(int batch_size, std::mt19937_64& rng, Batch& out) const {
  if (!can_sample(batch_size))
    throw std::logic_error("ReplayBuffer::sample: " + std::to_string(size()) + " episodes stored, " +
                           std::to_string(batch_size) + " requested");
  // Partial Fisher-Yates: the first batch_size entries of a uniform random permutation.
  std::vector<int> idx(episodes_.size());
  std::iota(idx.begin(), idx.end(), 0);
  for (int i = 0; i < batch_size; ++i) {
    std::uniform_int_distribution<int> pick(i, static_cast<int>(idx.size()) - 1);
    std::swap(idx[std::size_t(i)], idx[std::size_t(pick(rng))]);
  }
  std::vector<const Episode*> chosen;
  chosen.reserve(std::size_t(batch_size));
  for (int i = 0; i < batch_size; ++i) chosen.push_back(&episodes_[std::size_t(idx[std::size_t(i)])]);
  gather_batch(chosen, out);
}

namespace {
void write_spec(std::ostream& out, const envs::EnvSpec& s) {
  for (int v : {s.n_agents, s.n_actions, s.obs_dim, s.state_dim, s.episode_limit}) bin::write<std::int32_t>(out, v);
}
envs::EnvSpec read_spec(std::istream& in) {
  envs::EnvSpec s;
  s.n_agents = bin::read<std::int32_t>(in, "spec");
  s.n_actions = bin::read<std::int32_t>(in, "spec");
  s.obs_dim = bin::read<std::int32_t>(in, "spec");
  s.state_dim = bin::read<std::int32_t>(in, "spec");
  s.episode_limit = bin::read<std::int32_t>(in, "spec");
  return s;
}
bool same(const envs::EnvSpec& a, const envs::EnvSpec& b) {
  return a.n_agents == b.n_agents && a.n_actions == b.n_actions && a.obs_dim == b.obs_dim &&
         a.state_dim == b.state_dim && a.episode_limit == b.episode_limit;
}
}  // namespace

void ReplayBuffer::save(std::ostream& out) const {
  bin::write_tag(out, "spd.replay_buffer.v1");
  write_spec(out, spec_);
  bin::write<std::int64_t>(out, capacity_);
  bin::write<std::uint64_t>(out, next_);
  bin::write<std::uint64_t>(out, episodes_.size());
  for (const Episode& e : episodes_) {
    bin::write<std::int32_t>(out, e.length);
    bin::write<float>(out, e.episode_return);
    bin::write_vector(out, e.obs);
    bin::write_vector(out, e.state);
    bin::write_vector(out, e.avail);
    bin::write_vector(out, e.actions);
    bin::write_vector(out, e.reward);
    bin::write_vector(out, e.terminated);
  }
}

void ReplayBuffer::load(std::istream& in) {
  bin::expect_tag(in, "spd.replay_buffer.v1");
  const envs::EnvSpec s = read_spec(in);
  if (!same(s, spec_)) throw std::runtime_error("replay buffer checkpoint was written for another environment shape");
  const auto cap = bin::read<std::int64_t>(in, "buffer capacity");
  if (cap != capacity_) throw std::runtime_error("replay buffer checkpoint has capacity " + std::to_string(cap) +
                                                 ", the configuration " + std::to_string(capacity_));
  const auto next = bin::read<std::uint64_t>(in, "buffer position");
  const auto count = bin::read<std::uint64_t>(in, "buffer size");
  if (count > std::uint64_t(capacity_) || next >= std::uint64_t(capacity_))
    throw std::runtime_error("replay buffer checkpoint is corrupt (size/position out of range)");
  std::vector<Episode> eps;
  eps.reserve(count);
  const Episode shape(spec_);
  for (std::uint64_t k = 0; k < count; ++k) {
    Episode e(spec_);
    e.length = bin::read<std::int32_t>(in, "episode length");
    e.episode_return = bin::read<float>(in, "episode return");
    e.obs = bin::read_vector<float>(in, "episode obs");
    e.state = bin::read_vector<float>(in, "episode state");
    e.avail = bin::read_vector<std::uint8_t>(in, "episode avail");
    e.actions = bin::read_vector<std::int32_t>(in, "episode actions");
    e.reward = bin::read_vector<float>(in, "episode reward");
    e.terminated = bin::read_vector<std::uint8_t>(in, "episode terminated");
    if (e.length < 0 || e.length > spec_.episode_limit || e.obs.size() != shape.obs.size() ||
        e.state.size() != shape.state.size() || e.avail.size() != shape.avail.size() ||
        e.actions.size() != shape.actions.size() || e.reward.size() != shape.reward.size() ||
        e.terminated.size() != shape.terminated.size())
      throw std::runtime_error("replay buffer checkpoint is corrupt (episode " + std::to_string(k) + ")");
    eps.push_back(std::move(e));
  }
  episodes_ = std::move(eps);
  next_ = next;
}

}  // namespace spd::marl
