#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include "envs/football_env.hpp"

#include <algorithm>
#include <stdexcept>

#include "envs/generator.hpp"

namespace spd::envs {

using football::Vec2;
using football::Vec3;

namespace {

const FootballConfig& validated(const FootballConfig& config) {
  config.validate();
  return config;
}

// Scenario coordinates -> internal metres (2.1): left players (55 x, -84.96 y), ball
// (54.4 x, -83.6 y).
constexpr double kFormationX = 55.0;
constexpr double kFormationY = -84.96;

float ox(double x) { return static_cast<float>(x / football::kObsScaleX); }
float oy(double y) { return static_cast<float>(-y / football::kObsScaleY); }
// "direction": metres per 100 ms step in the observation frame.
float dx(double vx) { return static_cast<float>(vx * 0.1 / football::kObsScaleX); }
float dy(double vy) { return static_cast<float>(-vy * 0.1 / football::kObsScaleY); }

}  // namespace

const char* football_end_name(FootballEnd end) {
  switch (end) {
    case FootballEnd::None: return "none";
    case FootballEnd::GoalFor: return "goal_for";
    case FootballEnd::GoalAgainst: return "goal_against";
    case FootballEnd::OutOfPlay: return "out_of_play";
    case FootballEnd::Foul: return "foul";
    case FootballEnd::PossessionChange: return "possession_change";
    case FootballEnd::HalfCourt: return "half_court";
    case FootballEnd::GameDuration: return "game_duration";
    case FootballEnd::TimeLimit: return "time_limit";
  }
  return "unknown";
}

FootballLayout football_start_layout(bool full_court) {
  FootballLayout l;
  const double cm[3][2] = {{0.6, 0.0}, {0.7, 0.2}, {0.7, -0.2}};
  const double cm_full[3][2] = {{0.2, 0.0}, {-0.5, 0.2}, {-0.5, -0.2}};
  l.players[0] = {-1.0 * kFormationX, 0.0};
  for (int k = 0; k < 3; ++k) {
    const double* c = full_court ? cm_full[k] : cm[k];
    l.players[static_cast<std::size_t>(k + 1)] = {c[0] * kFormationX, c[1] * kFormationY};
  }
  // Right team: GK (-1, 0) and CB (-0.75, 0) in its mirrored frame.
  l.players[football::kRightKeeper] = {kFormationX, 0.0};
  l.players[football::kRightCentreBack] = {0.75 * kFormationX, 0.0};
  const double bx = full_court ? 0.0 : 0.62;
  l.ball = {bx * football::kObsScaleX, 0.0, football::kBallRadius};
  return l;
}

FootballEnv::FootballEnv(const FootballConfig& config, std::uint64_t seed)
    : config_(validated(config)), scenario_(football_scenario(config.map_style)) {
  spec_.n_agents = kFootballAgents;
  spec_.n_actions = kFootballActions;
  spec_.obs_dim = kFootballObsDim;
  spec_.state_dim = kFootballStateDim;
  spec_.episode_limit = config_.episode_limit;
  spec_.reports_wins = true;
  this->seed(seed);
  reset();
}

void FootballEnv::seed(std::uint64_t seed) { rng_.seed(seed); }

void FootballEnv::reset() {
  FootballLayout l = football_start_layout(scenario_.full_court);
  const double r = scenario_.random_init;
  if (r > 0.0) {
    // SPD's random init: a box offset per CM in scenario units, x then y per player.
    for (int k = 1; k <= 3; ++k) {
      const double ox_ = uniform(rng_, -r, r);
      const double oy_ = uniform(rng_, -0.42 * r, 0.42 * r);
      Vec2& p = l.players[static_cast<std::size_t>(k)];
      p.x += ox_ * kFormationX;
      p.y += oy_ * kFormationY;
    }
  }
  start(l);
}

void FootballEnv::reset_to(const FootballLayout& layout) { start(layout); }

void FootballEnv::start(const FootballLayout& layout) {
  football::MatchSettings s;
  s.left_difficulty = config_.left_difficulty;
  s.right_difficulty = config_.right_difficulty;
  match_.reset(layout.players, layout.ball, s, layout.ball_vel);
  steps_ = 0;
  end_ = FootballEnd::None;
  last_owner_team_ = -1;
}

StepResult FootballEnv::step(std::span<const int> actions) {
  if (actions.size() != static_cast<std::size_t>(kFootballAgents)) {
    std::string m = "FootballEnv::step: expected 3 actions, got ";
    m.append(std::to_string(actions.size()));
    throw std::invalid_argument(m);
  }
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (actions[i] < 0 || actions[i] >= kFootballActions) {
      std::string m = "FootballEnv::step: action ";
      m.append(std::to_string(actions[i])).append(" of agent ").append(std::to_string(i));
      m.append(" is outside [0, 19)");
      throw std::invalid_argument(m);
    }
  }
  if (done()) {
    std::string m = "FootballEnv::step: the episode ended (";
    m.append(football_end_name(end_)).append(") after ").append(std::to_string(steps_));
    m.append(" steps; call reset()");
    throw std::logic_error(m);
  }
  const int goals_before = match_.goals(0) - match_.goals(1);
  for (int k = 0; k < kFootballAgents; ++k) {
    match_.apply_action(controlled_player(k), actions[static_cast<std::size_t>(k)]);
  }
  match_.run_frames(football::kFramesPerStep, rng_);
  ++steps_;
  const int diff = match_.goals(0) - match_.goals(1) - goals_before;
  // GRF's done (3.3) and the wrapper's (docs/football.md, "Episodes, termination and reward"),
  // first reason wins.
  const int owner = match_.owner_team();
  const int mode = static_cast<int>(match_.game_mode());
  if (diff > 0) {
    end_ = FootballEnd::GoalFor;
  } else if (diff < 0) {
    end_ = FootballEnd::GoalAgainst;
  } else if (mode != 0) {
    // Play stops for good in this model (no restarts), so any non-Normal mode ends it.
    const auto why = match_.stop_reason();
    end_ = why == football::StopReason::FreeKick || why == football::StopReason::Penalty
               ? FootballEnd::Foul
               : FootballEnd::OutOfPlay;
  } else if (scenario_.end_on_possession_change && owner != -1 && last_owner_team_ != -1 &&
             owner != last_owner_team_) {
    end_ = FootballEnd::PossessionChange;
  } else if (scenario_.half_court_rule &&
             (match_.ball().pos.x < 0.0 || match_.player(1).pos.x < 0.0 ||
              match_.player(2).pos.x < 0.0 || match_.player(3).pos.x < 0.0)) {
    end_ = FootballEnd::HalfCourt;
  } else if (steps_ >= config_.game_duration + 1) {
    end_ = FootballEnd::GameDuration;
  } else if (steps_ >= config_.episode_limit) {
    end_ = FootballEnd::TimeLimit;
  }
  if (owner != -1) last_owner_team_ = owner;
  StepResult r;
  r.terminated = done();
  r.time_limit = end_ == FootballEnd::TimeLimit;
  r.won = diff > 0;
  if (diff > 0) r.reward = static_cast<float>(config_.win_reward * scenario_.win_reward_scale);
  else if (r.terminated) r.reward = static_cast<float>(config_.end_reward);
  return r;
}

std::array<double, 3> FootballEnv::ball_obs() const {
  const Vec3 b = match_.ball().pos;
  return {b.x / football::kObsScaleX, -b.y / football::kObsScaleY, b.z};
}

std::array<double, 2> FootballEnv::player_obs(int i) const {
  const Vec2 p = match_.player(i).pos;
  return {p.x / football::kObsScaleX, -p.y / football::kObsScaleY};
}

std::array<std::uint8_t, 10> FootballEnv::sticky_actions(int agent) const {
  if (agent < 0 || agent >= kFootballAgents) {
    std::string m = "FootballEnv::sticky_actions: agent must be in [0, 3) (got ";
    m.append(std::to_string(agent)).append(")");
    throw std::invalid_argument(m);
  }
  const football::Controller& c = match_.controller(controlled_player(agent));
  std::array<std::uint8_t, 10> f{};
  if (c.direction >= 1 && c.direction <= 8) f[static_cast<std::size_t>(c.direction - 1)] = 1;
  f[8] = c.sprint ? 1 : 0;
  f[9] = c.dribble ? 1 : 0;
  return f;
}

int FootballEnv::ball_owned_player() const {
  const int o = match_.owner_player();
  return o < 0 ? -1 : match_.player(o).index;
}

void FootballEnv::fill_obs(int agent, std::span<float> o) const {
  // docs/football.md, "Observation and state".
  const int ego = controlled_player(agent);
  const Vec2 e = match_.player(ego).pos;
  const float ex = ox(e.x), ey = oy(e.y);
  o[0] = ex;
  o[1] = ey;
  fill_frame(o, 2, ex, ey, ego);
}

void FootballEnv::fill_frame(std::span<float> out, std::size_t k, float rx, float ry, int skip) const {
  for (int j = 0; j < football::kNumLeft; ++j) {
    if (j == skip) continue;
    out[k++] = ox(match_.player(j).pos.x) - rx;
    out[k++] = oy(match_.player(j).pos.y) - ry;
  }
  for (int j = 0; j < football::kNumLeft; ++j) {
    out[k++] = dx(match_.player(j).vel.x);
    out[k++] = dy(match_.player(j).vel.y);
  }
  for (int j = football::kNumLeft; j < football::kNumPlayers; ++j) {
    out[k++] = ox(match_.player(j).pos.x) - rx;
    out[k++] = oy(match_.player(j).pos.y) - ry;
  }
  for (int j = football::kNumLeft; j < football::kNumPlayers; ++j) {
    out[k++] = dx(match_.player(j).vel.x);
    out[k++] = dy(match_.player(j).vel.y);
  }
  const football::BallState& b = match_.ball();
  out[k++] = ox(b.pos.x) - rx;
  out[k++] = oy(b.pos.y) - ry;
  out[k++] = static_cast<float>(b.pos.z);
  out[k++] = dx(b.vel.x);
  out[k++] = dy(b.vel.y);
  out[k++] = static_cast<float>(b.vel.z * 0.1);
  const int owner = match_.owner_team();
  out[k++] = owner == -1 ? 1.0f : 0.0f;
  out[k++] = owner == 0 ? 1.0f : 0.0f;
  out[k++] = owner == 1 ? 1.0f : 0.0f;
  for (int j = 0; j < football::kNumLeft; ++j) out[k++] = (j >= 1 && j <= 3) ? 1.0f : 0.0f;
}

void FootballEnv::observations(std::span<float> out) const {
  const std::size_t need = static_cast<std::size_t>(kFootballAgents * kFootballObsDim);
  if (out.size() < need) {
    std::string m = "FootballEnv::observations: output holds ";
    m.append(std::to_string(out.size())).append(" floats, need ").append(std::to_string(need));
    throw std::invalid_argument(m);
  }
  for (int a = 0; a < kFootballAgents; ++a) {
    fill_obs(a, out.subspan(static_cast<std::size_t>(a * kFootballObsDim), kFootballObsDim));
  }
}

void FootballEnv::state(std::span<float> out) const {
  if (out.size() < static_cast<std::size_t>(kFootballStateDim)) {
    std::string m = "FootballEnv::state: output holds ";
    m.append(std::to_string(out.size())).append(" floats, need 37");
    throw std::invalid_argument(m);
  }
  // The observation's layout seen from the origin (x - 0 is x to the bit), all left players.
  fill_frame(out, 0, 0.0f, 0.0f, -1);
}

void FootballEnv::avail_actions(std::span<std::uint8_t> out) const {
  const std::size_t n = static_cast<std::size_t>(kFootballAgents * kFootballActions);
  if (out.size() < n) throw std::invalid_argument("FootballEnv::avail_actions: output too small");
  std::fill(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n), std::uint8_t{1});
}

void FootballEnv::synergy_positions(std::span<const float> obs, std::span<float> out) const {
  const std::size_t need_in = static_cast<std::size_t>(kFootballAgents * kFootballObsDim);
  if (obs.size() < need_in || out.size() < 8) {
    throw std::invalid_argument("FootballEnv::synergy_positions: need 111 observation floats and room for 8");
  }
  for (std::size_t a = 0; a < static_cast<std::size_t>(kFootballAgents); ++a) {
    out[2 * a] = obs[a * kFootballObsDim];
    out[2 * a + 1] = obs[a * kFootballObsDim + 1];
  }
  out[6] = obs[0] + obs[24];
  out[7] = obs[1] + obs[25];
}

std::string FootballEnv::rng_state() const { return generator_text(rng_); }

void FootballEnv::set_rng_state(const std::string& state) {
  rng_ = parse_generator_text(state, "FootballEnv::set_rng_state");
}

std::unique_ptr<MultiAgentEnv> make_football(const FootballConfig& config, std::uint64_t seed) {
  return std::make_unique<FootballEnv>(config, seed);
}

}  // namespace spd::envs
