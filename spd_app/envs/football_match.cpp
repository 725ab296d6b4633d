// Football engine, part 3a: a match's setup, the agents' controllers (5.2-5.5) and the frame
// loop with its ball prediction and times to the ball (1.5, 10.3); the kicks, tackles and slides
// are in football_kicks.cpp, the ball contacts, goals and out of play in football_contact.cpp.
#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include "envs/football_match.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace spd::envs::football {

Vec2 action_direction(int action) {
  constexpr double d = 0.70710678118654752;
  switch (action) {
    case kLeft: return {-1, 0};
    case kTopLeft: return {-d, d};
    case kTop: return {0, 1};
    case kTopRight: return {d, d};
    case kRight: return {1, 0};
    case kBottomRight: return {d, -d};
    case kBottom: return {0, -1};
    case kBottomLeft: return {-d, -d};
    default: return {0, 0};
  }
}

void Match::reset(const std::array<Vec2, kNumPlayers>& pos, Vec3 ball, const MatchSettings& settings,
                  Vec3 ball_vel) {
  settings_ = settings;
  for (int i = 0; i < kNumPlayers; ++i) {
    Player& p = players_[static_cast<std::size_t>(i)];
    p = Player{};
    p.team = team_of(i);
    p.index = i < kNumLeft ? i : i - kNumLeft;
    p.pos = pos[static_cast<std::size_t>(i)];
    p.stats = base_stats(p.index);
    const double diff = p.team == 0 ? settings.left_difficulty : settings.right_difficulty;
    p.stat_scale = 0.3 + 0.7 * diff;
    // Facing the ball (humanoidbase.cpp ResetPosition); the goal direction if on top of it.
    p.facing = unit(xy(ball) - p.pos, {p.team == 0 ? 1.0 : -1.0, 0.0});
    p.want_dir = p.facing;
  }
  ctl_ = {};
  ball_.pos = ball;
  ball_.vel = ball_vel;
  time_ = 0.0;
  frame_ = 0;
  mode_ = GameMode::Normal;
  stop_ = StopReason::None;
  score_ = {0, 0};
  holder_ = -1;
  hands_ = false;
  last_toucher_ = -1;
  last_touch_intentional_ = false;
  last_touch_time_ = -1e9;
  team_touch_time_ = {-1e9, -1e9};
  owner_ = -1;
  designated_ = -1;
  last_receiver_ = -1;
  last_shot_time_ = -1e9;
  keeper_alert_ = {-1.0, -1.0};
  marked_ = -1;
  marked_time_ = -1e9;
  kick_kind_ = {};
  kick_struck_ = {};
  update_prediction();
  update_time_to_ball();
}

bool Match::has_possession(int i) const {
  const Player& p = player(i);
  if (holder_ == i) return true;
  if (p.anim == Anim::Kick && kick_struck_[static_cast<std::size_t>(i)]) return false;
  if (ball_.pos.z > 0.5) return false;
  const Vec2 c = p.pos + p.vel * 0.05 + p.facing * 0.1;
  if (dist(xy(ball_.pos), c) > 1.0) return false;
  const Vec3 rel{ball_.vel.x - p.vel.x, ball_.vel.y - p.vel.y, ball_.vel.z};
  return norm(rel) <= 6.0;
}

bool Match::in_own_box(int i) const {
  const Player& p = player(i);
  const double gx = p.team == 0 ? -kPitchHalfW : kPitchHalfW;
  return std::abs(p.pos.x - gx) <= 16.5 && std::abs(p.pos.y) <= 20.16;
}

// ---------------------------------------------------------------------------------------------
// Controllers (5.2-5.5).

void Match::apply_action(int player, int action) {
  if (player < 0 || player >= kNumLeft) return;
  Controller& c = ctl_[static_cast<std::size_t>(player)];
  const bool pass_or_shot = action >= kLongPass && action <= kShot;
  // The button held so far: released (any other action) executes it; still pressed grows
  // the gauge by this step's 10 frames and executes once it passes 500 ms.
  if (c.held != 0) {
    if (action == c.held) {
      c.gauge_ms = std::min(c.gauge_ms + 100.0, 1000.0);
      if (c.gauge_ms > 500.0) {
        c.request = c.held;
        c.request_gauge_ms = c.gauge_ms;
        c.request_time = time_;
        c.held = 0;
      }
      return;
    }
    c.request = c.held;
    c.request_gauge_ms = c.gauge_ms;
    c.request_time = time_;
    c.held = 0;
  }
  if (action >= kLeft && action <= kBottomLeft) c.direction = action;
  else if (action == kReleaseDirection) c.direction = 0;
  else if (action == kSprint) c.sprint = true;
  else if (action == kReleaseSprint) c.sprint = false;
  else if (action == kDribble) c.dribble = true;
  else if (action == kReleaseDribble) c.dribble = false;
  else if (pass_or_shot) {
    // Acceptance (5.5): the designated possession player, or possessionAmount >= 0.85.
    const std::size_t i = static_cast<std::size_t>(player);
    double opp_best = std::numeric_limits<double>::infinity();
    for (int j = kNumLeft; j < kNumPlayers; ++j) opp_best = std::min(opp_best, ttb_[static_cast<std::size_t>(j)]);
    const double amount = (opp_best + 0.2) / (ttb_[i] + 0.2);
    if (holder_ == player || designated_ == player || amount >= 0.85) {
      // A short pass press cancels a pending shot or high pass.
      if (action == kShortPass && (c.request == kShot || c.request == kHighPass)) c.request = 0;
      c.held = action;
      c.gauge_ms = 100.0;  // seen pressed for this step's 10 frames
    }
  } else if (action == kSliding) {
    const Player& p = players_[static_cast<std::size_t>(player)];
    double opp_best = std::numeric_limits<double>::infinity();
    for (int j = kNumLeft; j < kNumPlayers; ++j) opp_best = std::min(opp_best, ttb_[static_cast<std::size_t>(j)]);
    const double amount = (opp_best + 0.2) / (ttb_[static_cast<std::size_t>(player)] + 0.2);
    if (holder_ != player && designated_ != player && amount < 1.15 && p.anim == Anim::None) {
      const Vec2 dir = c.direction ? action_direction(c.direction) : p.facing;
      start_slide(player, dir);
    }
  }
}

void Match::handle_requests(int i) {
  Controller& c = ctl_[static_cast<std::size_t>(i)];
  if (c.request == 0) return;
  Player& p = players_[static_cast<std::size_t>(i)];
  // Waits up to 2 s for the player to reach the ball; a tackle cancels it.
  if (time_ - c.request_time > 2.0 || p.anim == Anim::Tackle || p.anim == Anim::Slide ||
      p.anim == Anim::Down) {
    c.request = 0;
    return;
  }
  if (holder_ == i && p.anim == Anim::None) {
    const Vec2 stick = c.direction ? action_direction(c.direction) : Vec2{};
    start_kick(i, c.request, c.request_gauge_ms, stick);
    c.request = 0;
  }
}

void Match::agent_decide(int i) {
  Player& p = players_[static_cast<std::size_t>(i)];
  const Controller& c = ctl_[static_cast<std::size_t>(i)];
  // Magnet (7.6): the match-designated player without the ball runs to it automatically.
  const bool cooling = time_ - p.last_touch < kNoDoubleTouch;
  if (holder_ < 0 && designated_ == i && !cooling) {
    const Vec2 target = ttb_point_[static_cast<std::size_t>(i)];
    const double d = dist(target, p.pos);
    const double t = std::max(ttb_[static_cast<std::size_t>(i)], 0.05);
    // The speed needed to be there in time, at least a walk when far, sprint if needed.
    double speed = std::max(d / t * 1.15, std::min(2.6 * d, kWalkSpeed));
    if (c.sprint) speed = p.stats.max_speed;
    p.want_dir = unit(target - p.pos, p.facing);
    p.want_speed = snap_speed(speed, p.stats.max_speed);
    return;
  }
  if (c.direction == 0) {
    p.want_speed = 0.0;
    p.want_dir = p.facing;
    return;
  }
  Vec2 dir = action_direction(c.direction);
  // Stick components pointing further off the pitch are dropped outside the lines (5.3).
  if (std::abs(p.pos.x) > kPitchHalfW && dir.x * p.pos.x > 0) dir.x = 0;
  if (std::abs(p.pos.y) > kPitchHalfH && dir.y * p.pos.y > 0) dir.y = 0;
  if (norm(dir) < 1e-9) {
    p.want_speed = 0.0;
    return;
  }
  p.want_dir = unit(dir);
  p.want_speed = c.sprint ? kSprintSpeed : (c.dribble ? kDribbleSpeed : kWalkSpeed);
}

// ---------------------------------------------------------------------------------------------
// Frame loop (1.5).

void Match::run_frames(int frames, std::mt19937_64& rng) {
  for (int f = 0; f < frames && !stopped(); ++f) frame(rng);
}

void Match::frame(std::mt19937_64& rng) {
  const Vec3 prev = ball_.pos;
  // Decisions every 50 ms on the current state and the ball's 3 s prediction (7.5, 12.1).
  if (frame_ % 5 == 0) {
    update_prediction();
    update_time_to_ball();
    for (int i = 0; i < kNumPlayers; ++i) decide(i, rng);
  }
  for (int i = 0; i < kNumLeft; ++i) {
    if (agent_controlled(i)) handle_requests(i);
  }
  for (int i = 0; i < kNumPlayers; ++i) animate(i, rng);
  for (int i = 0; i < kNumPlayers; ++i) move_player(players_[static_cast<std::size_t>(i)], time_);
  if (holder_ >= 0) {
    carry_ball();
  } else {
    ball_frame(ball_);
    ball_woodwork(ball_);
  }
  touches(rng);
  collisions();
  update_owner();
  time_ += kFrameSeconds;
  ++frame_;
  check_goal_and_out(prev);
}

void Match::decide(int i, std::mt19937_64& rng) {
  Player& p = players_[static_cast<std::size_t>(i)];
  if (p.anim != Anim::None) return;  // whole-body actions own the locomotion
  if (holder_ == i && !agent_controlled(i)) {
    ai_with_ball(i);
    return;
  }
  if (agent_controlled(i)) {
    agent_decide(i);
  } else if (p.keeper()) {
    ai_keeper(i);
  } else if (p.team == 1) {
    ai_centre_back(i, rng);
  } else {
    ai_support(i);
  }
  try_tackle_start(i);  // automatic for agents and AI alike (5.6), keepers included
}

void Match::update_prediction() {
  if (holder_ < 0) {
    predict_ball(ball_, kPredStride, kPredCount, pred_);
    return;
  }
  // A carried ball goes where its carrier goes: extrapolate it linearly (cheaper than the
  // physics prediction, which would have it roll away from his feet).
  pred_.resize(static_cast<std::size_t>(kPredCount));
  for (int k = 0; k < kPredCount; ++k) {
    const double t = (k + 1) * kPredStride * kFrameSeconds;
    pred_[static_cast<std::size_t>(k)] = {ball_.pos.x + ball_.vel.x * t, ball_.pos.y + ball_.vel.y * t, ball_.pos.z};
  }
}

void Match::update_time_to_ball() {
  // 10.3 simplified: earliest predicted ball position (z < 1.5 m) the player can reach running
  // at 0.94 of his maximum after a reaction/turn allowance; a held ball counts at its position.
  for (int i = 0; i < kNumPlayers; ++i) {
    const Player& p = player(i);
    const std::size_t si = static_cast<std::size_t>(i);
    if (holder_ == i) {
      ttb_[si] = 0.0;
      ttb_point_[si] = xy(ball_.pos);
      continue;
    }
    const double vrun = 0.94 * p.stats.max_speed;
    const double cool = std::max(0.0, kNoDoubleTouch - (time_ - p.last_touch));
    const double busy = p.anim == Anim::None ? 0.0 : std::max(0.0, p.anim_len - p.anim_t);
    const auto need = [&](Vec2 target) {
      const Vec2 d = target - p.pos;
      const double len = norm(d);
      const double v = norm(p.vel);
      const double cosang = v > 0.3 && len > 1e-6 ? dot(p.vel, d) / (v * len) : 1.0;
      return std::max(0.0, len - 0.5) / vrun + 0.15 + 0.25 * (1.0 - cosang) * v / p.stats.max_speed;
    };
    double best = std::numeric_limits<double>::infinity();
    Vec2 point = xy(ball_.pos);
    if (holder_ >= 0) {
      best = need(xy(ball_.pos)) + busy;
    } else {
      const double now_need = need(xy(ball_.pos));
      if (ball_.pos.z < 1.5 && now_need <= 0.15 + 1e-9 && cool <= 0.0 && busy <= 0.0) best = 0.0;
      for (int k = 0; k < kPredCount && best > 0.0; ++k) {
        const double t = (k + 1) * kPredStride * kFrameSeconds;
        const Vec3 b = pred_[static_cast<std::size_t>(k)];
        if (b.z >= 1.5 || t < cool || t < busy) continue;
        if (need(xy(b)) <= t) {
          best = t;
          point = xy(b);
          break;
        }
      }
      if (!std::isfinite(best)) {
        point = xy(pred_.back());
        best = std::max(3.0, need(point));
      }
    }
    ttb_[si] = best;
    ttb_point_[si] = point;
  }
  // Match-designated player with GRF's hysteresis ((cand + 10 ms)/(cur + 10 ms) < 0.85); a
  // ball holder is designated.
  int cand = 0;
  for (int i = 1; i < kNumPlayers; ++i) {
    if (ttb_[static_cast<std::size_t>(i)] < ttb_[static_cast<std::size_t>(cand)]) cand = i;
  }
  if (holder_ >= 0) designated_ = holder_;
  else if (designated_ < 0) designated_ = cand;
  else if ((ttb_[static_cast<std::size_t>(cand)] + 0.01) / (ttb_[static_cast<std::size_t>(designated_)] + 0.01) < 0.85) {
    designated_ = cand;
  }
}

}  // namespace spd::envs::football
