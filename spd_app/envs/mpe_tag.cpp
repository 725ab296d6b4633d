#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include "envs/mpe_tag.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "envs/generator.hpp"

namespace spd::envs {

MpeWorld make_simple_tag_world(int num_predators, int num_prey, int num_landmarks) {
  MpeWorld world;
  for (int i = 0; i < num_predators + num_prey; ++i) {
    const bool predator = i < num_predators;
    EntityProps p;
    p.size = predator ? tag::kPredatorSize : tag::kPreySize;
    p.accel = predator ? tag::kPredatorAccel : tag::kPreyAccel;
    p.max_speed = predator ? tag::kPredatorMaxSpeed : tag::kPreyMaxSpeed;
    p.movable = true;
    p.collide = true;
    world.add_entity(p);
  }
  for (int i = 0; i < num_landmarks; ++i) {
    EntityProps p;
    p.size = tag::kLandmarkSize;
    p.movable = false;
    p.collide = true;
    world.add_entity(p);
  }
  return world;
}

bool tag_is_collision(const MpeWorld& world, int a, int b) {
  const Vec2 pa = world.pos(a);
  const Vec2 pb = world.pos(b);
  const double dx = pa.x - pb.x;
  const double dy = pa.y - pb.y;
  const double dist = std::sqrt(dx * dx + dy * dy);
  return dist < world.props(a).size + world.props(b).size;
}

double tag_bound_penalty(double x) {
  if (x < 0.9) return 0.0;
  if (x < 1.0) return (x - 0.9) * 10.0;
  return std::min(std::exp(2.0 * x - 2.0), 10.0);
}

void tag_rewards(const MpeWorld& world, int num_predators, int num_agents, std::span<double> out) {
  int total_catches = 0;
  for (int g = num_predators; g < num_agents; ++g) {
    int caught_by = 0;
    for (int a = 0; a < num_predators; ++a) caught_by += tag_is_collision(world, a, g) ? 1 : 0;
    total_catches += caught_by;
    // Upstream starts from 0 and subtracts 10 per catch, then the x and the y boundary
    // penalty; starting from +0.0 keeps an uncaught prey's reward +0, not -0.
    double r = 0.0;
    r -= tag::kCatchReward * caught_by;
    r -= tag_bound_penalty(std::abs(world.pos(g).x));
    r -= tag_bound_penalty(std::abs(world.pos(g).y));
    out[static_cast<std::size_t>(g)] = r;
  }
  // Every predator gets the whole team's catches, not only its own.
  const double predator_reward = tag::kCatchReward * total_catches;
  for (int a = 0; a < num_predators; ++a) out[static_cast<std::size_t>(a)] = predator_reward;
}

int tag_obs_dim(int num_predators, int num_agents, int num_landmarks, int agent,
                bool observe_velocities) {
  int dim = 4 + 2 * num_landmarks + 2 * (num_agents - 1);
  if (observe_velocities) {
    const int num_prey = num_agents - num_predators;
    dim += 2 * (agent < num_predators ? num_prey : num_prey - 1);
  }
  return dim;
}

void tag_observation(const MpeWorld& world, int num_predators, int num_agents, int agent,
                     bool observe_velocities, std::span<float> out) {
  std::size_t k = 0;
  const auto put = [&](double v) { out[k++] = static_cast<float>(v); };
  const Vec2 self = world.pos(agent);
  put(world.vel(agent).x);
  put(world.vel(agent).y);
  put(self.x);
  put(self.y);
  for (int l = num_agents; l < world.size(); ++l) {
    put(world.pos(l).x - self.x);
    put(world.pos(l).y - self.y);
  }
  for (int o = 0; o < num_agents; ++o) {
    if (o == agent) continue;
    put(world.pos(o).x - self.x);
    put(world.pos(o).y - self.y);
  }
  if (observe_velocities) {
    for (int o = num_predators; o < num_agents; ++o) {
      if (o == agent) continue;
      put(world.vel(o).x);
      put(world.vel(o).y);
    }
  }
}

int tag_flee_action(const MpeWorld& world, int num_predators, int prey) {
  const Vec2 p = world.pos(prey);
  int nearest = -1;
  double nearest_d2 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < num_predators; ++a) {
    const double dx = p.x - world.pos(a).x;
    const double dy = p.y - world.pos(a).y;
    const double d2 = dx * dx + dy * dy;
    if (d2 < nearest_d2) {
      nearest_d2 = d2;
      nearest = a;
    }
  }
  if (nearest < 0) return 0;
  const Vec2 away{p.x - world.pos(nearest).x, p.y - world.pos(nearest).y};
  int best = 0;
  double best_gain = 0.0;
  for (int action = 1; action < kNumMoveActions; ++action) {
    const Vec2 d = action_direction(action);
    const double gain = d.x * away.x + d.y * away.y;
    if (gain > best_gain) {
      best_gain = gain;
      best = action;
    }
  }
  return best;
}

namespace {

const MpeTagConfig& validated(const MpeTagConfig& config) {
  config.validate();
  return config;
}

}  // namespace

MpeTagEnv::MpeTagEnv(const MpeTagConfig& config, std::uint64_t seed)
    : config_(validated(config)),
      world_(make_simple_tag_world(config.num_predators, config.num_prey, config.num_landmarks)),
      num_agents_(config.num_predators + config.num_prey) {
  const bool prey_in_team =
      config_.prey_control == PreyControl::Learner || config_.prey_keeps_learner_slot;
  spec_.n_agents = config_.num_predators + (prey_in_team ? config_.num_prey : 0);
  spec_.n_actions = kNumMoveActions;
  spec_.episode_limit = config_.episode_limit;
  for (int i = 0; i < spec_.n_agents; ++i) {
    const int d = world_obs_dim(i);
    spec_.obs_dim = std::max(spec_.obs_dim, d);
    spec_.state_dim += d;
  }
  this->seed(seed);
  reset();
}

void MpeTagEnv::seed(std::uint64_t seed) { rng_.seed(seed); }

int MpeTagEnv::uniform_action() {
  // 2^64 - 1 is a multiple of 5, so rejecting only the top value leaves r % 5 exactly uniform.
  std::uint64_t r = 0;
  do {
    r = rng_();
  } while (r == std::numeric_limits<std::uint64_t>::max());
  return static_cast<int>(r % static_cast<std::uint64_t>(kNumMoveActions));
}

void MpeTagEnv::reset() {
  // Draw order of simple_tag.py reset_world: agents (x, y each), then landmarks.
  for (int i = 0; i < num_agents_; ++i) {
    const double x = uniform(rng_, -1.0, 1.0);
    const double y = uniform(rng_, -1.0, 1.0);
    world_.set_pos(i, {x, y});
    world_.set_vel(i, {});
  }
  for (int l = num_agents_; l < world_.size(); ++l) {
    const double x = uniform(rng_, -0.9, 0.9);
    const double y = uniform(rng_, -0.9, 0.9);
    world_.set_pos(l, {x, y});
    world_.set_vel(l, {});
  }
  world_.clear_actions();
  steps_ = 0;
  rewards_.fill(0.0);
  world_actions_.fill(0);
}

void MpeTagEnv::reset_to(std::span<const Vec2> agent_pos, std::span<const Vec2> agent_vel,
                         std::span<const Vec2> landmark_pos) {
  const auto na = static_cast<std::size_t>(num_agents_);
  const auto nl = static_cast<std::size_t>(config_.num_landmarks);
  if (agent_pos.size() != na || agent_vel.size() != na || landmark_pos.size() != nl) {
    throw std::invalid_argument(
        "MpeTagEnv::reset_to: expected " + std::to_string(na) + " agent positions and velocities and " +
        std::to_string(nl) + " landmark positions, got " + std::to_string(agent_pos.size()) + ", " +
        std::to_string(agent_vel.size()) + " and " + std::to_string(landmark_pos.size()));
  }
  for (std::size_t i = 0; i < na; ++i) {
    world_.set_pos(static_cast<int>(i), agent_pos[i]);
    world_.set_vel(static_cast<int>(i), agent_vel[i]);
  }
  for (std::size_t l = 0; l < nl; ++l) {
    world_.set_pos(static_cast<int>(na + l), landmark_pos[l]);
    world_.set_vel(static_cast<int>(na + l), {});
  }
  world_.clear_actions();
  steps_ = 0;
  rewards_.fill(0.0);
  world_actions_.fill(0);
}

namespace {

void check_actions(std::span<const int> actions, int expected, const char* who) {
  if (actions.size() != static_cast<std::size_t>(expected)) {
    throw std::invalid_argument(std::string(who) + ": expected " + std::to_string(expected) +
                                " actions, got " + std::to_string(actions.size()));
  }
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (actions[i] < 0 || actions[i] >= kNumMoveActions) {
      throw std::invalid_argument(std::string(who) + ": action " + std::to_string(actions[i]) +
                                  " of agent " + std::to_string(i) + " is outside [0, 5)");
    }
  }
}

}  // namespace

StepResult MpeTagEnv::step(std::span<const int> actions) {
  check_actions(actions, spec_.n_agents, "MpeTagEnv::step");
  for (int i = 0; i < config_.num_predators; ++i) {
    world_actions_[static_cast<std::size_t>(i)] = actions[static_cast<std::size_t>(i)];
  }
  for (int g = config_.num_predators; g < num_agents_; ++g) {
    int a = 0;
    switch (config_.prey_control) {
      case PreyControl::Learner: a = actions[static_cast<std::size_t>(g)]; break;
      case PreyControl::Random: a = uniform_action(); break;
      // From the state before the step, as a policy that observes and then acts.
      case PreyControl::Scripted: a = tag_flee_action(world_, config_.num_predators, g); break;
    }
    world_actions_[static_cast<std::size_t>(g)] = a;
  }
  return advance();
}

StepResult MpeTagEnv::step_world(std::span<const int> world_actions) {
  check_actions(world_actions, num_agents_, "MpeTagEnv::step_world");
  std::copy(world_actions.begin(), world_actions.end(), world_actions_.begin());
  return advance();
}

StepResult MpeTagEnv::advance() {
  if (steps_ >= config_.episode_limit) {
    throw std::logic_error("MpeTagEnv: the episode ended after " + std::to_string(steps_) +
                           " steps; call reset()");
  }
  for (int i = 0; i < num_agents_; ++i) world_.set_action(i, world_actions_[static_cast<std::size_t>(i)]);
  world_.step();
  tag_rewards(world_, config_.num_predators, num_agents_, rewards_);
  ++steps_;
  StepResult r;
  r.reward = static_cast<float>(rewards_[0]);
  r.terminated = steps_ >= config_.episode_limit;
  r.time_limit = r.terminated;
  return r;
}

int MpeTagEnv::world_obs_dim(int agent) const {
  return tag_obs_dim(config_.num_predators, num_agents_, config_.num_landmarks, agent,
                     config_.observe_velocities);
}

void MpeTagEnv::world_observation(int agent, std::span<float> out) const {
  if (agent < 0 || agent >= num_agents_ ||
      out.size() < static_cast<std::size_t>(world_obs_dim(agent))) {
    throw std::invalid_argument("MpeTagEnv::world_observation: bad agent or output size");
  }
  tag_observation(world_, config_.num_predators, num_agents_, agent, config_.observe_velocities,
                  out);
}

void MpeTagEnv::observations(std::span<float> out) const {
  const auto dim = static_cast<std::size_t>(spec_.obs_dim);
  if (out.size() < dim * static_cast<std::size_t>(spec_.n_agents)) {
    throw std::invalid_argument("MpeTagEnv::observations: output holds " +
                                std::to_string(out.size()) + " floats, need " +
                                std::to_string(dim * static_cast<std::size_t>(spec_.n_agents)));
  }
  for (int i = 0; i < spec_.n_agents; ++i) {
    const auto row = out.subspan(static_cast<std::size_t>(i) * dim, dim);
    const auto d = static_cast<std::size_t>(world_obs_dim(i));
    tag_observation(world_, config_.num_predators, num_agents_, i, config_.observe_velocities, row);
    std::fill(row.begin() + static_cast<std::ptrdiff_t>(d), row.end(), 0.0f);
  }
}

void MpeTagEnv::state(std::span<float> out) const {
  if (out.size() < static_cast<std::size_t>(spec_.state_dim)) {
    throw std::invalid_argument("MpeTagEnv::state: output holds " + std::to_string(out.size()) +
                                " floats, need " + std::to_string(spec_.state_dim));
  }
  std::size_t k = 0;
  for (int i = 0; i < spec_.n_agents; ++i) {
    const auto d = static_cast<std::size_t>(world_obs_dim(i));
    tag_observation(world_, config_.num_predators, num_agents_, i, config_.observe_velocities,
                    out.subspan(k, d));
    k += d;
  }
}

void MpeTagEnv::avail_actions(std::span<std::uint8_t> out) const {
  const auto n = static_cast<std::size_t>(spec_.n_agents * spec_.n_actions);
  if (out.size() < n) throw std::invalid_argument("MpeTagEnv::avail_actions: output too small");
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n), std::uint8_t{1});
}

void MpeTagEnv::synergy_positions(std::span<const float> observations, std::span<float> out) const {
  const EnvSpec& s = spec();
  if (observations.size() < std::size_t(s.n_agents) * s.obs_dim || out.size() < std::size_t(s.n_agents) * 2)
    throw std::invalid_argument("MpeTagEnv::synergy_positions: observations or output too small");
  for (int i = 0; i < s.n_agents; ++i) {
    out[std::size_t(i) * 2] = observations[std::size_t(i) * s.obs_dim + 2];
    out[std::size_t(i) * 2 + 1] = observations[std::size_t(i) * s.obs_dim + 3];
  }
}

std::string MpeTagEnv::rng_state() const { return generator_text(rng_); }

void MpeTagEnv::set_rng_state(const std::string& state) {
  rng_ = parse_generator_text(state, "MpeTagEnv::set_rng_state");
}

std::unique_ptr<MultiAgentEnv> make_mpe_tag(const MpeTagConfig& config, std::uint64_t seed) {
  return std::make_unique<MpeTagEnv>(config, seed);
}

}  // namespace spd::envs
