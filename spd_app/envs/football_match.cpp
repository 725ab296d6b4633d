#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include "envs/football_match.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "envs/generator.hpp"

namespace spd::envs::football {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNoDoubleTouch = 0.6;  // s: no reach right after one's own touch (10.2)
constexpr double kFootReach = 0.8;      // m: ball centre to body for a first touch / trap
constexpr double kTrapMaxZ = 1.8;       // m: chest/head traps of high balls
constexpr double kPassStrike = 0.15;    // s into the pass animation (after the gauge's 100 ms)
constexpr double kShotStrike = 0.20;    // s into the shot animation
constexpr double kKickFollow = 0.15;    // s of animation after the strike
constexpr double kTackleLen = 0.45;
constexpr double kSlideLen = 0.6;
constexpr double kDownLen = 0.75;

double sign(double v) { return v < 0 ? -1.0 : 1.0; }

}  // namespace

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
    ai_keeper(i, rng);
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

// ---------------------------------------------------------------------------------------------
// Whole-body actions: kicks (9), tackles (11.1), slides (11.2).

void Match::start_kick(int i, int kind, double gauge_ms, Vec2 stick) {
  Player& p = players_[static_cast<std::size_t>(i)];
  const std::size_t si = static_cast<std::size_t>(i);
  p.anim = Anim::Kick;
  p.anim_t = 0.0;
  const double strike = kind == kShot ? kShotStrike : kPassStrike;
  p.anim_len = strike + kKickFollow;
  kick_strike_at_[si] = strike;
  kick_kind_[si] = kind;
  kick_gauge_[si] = gauge_ms;
  kick_stick_[si] = stick;
  kick_struck_[si] = false;
  // He slows to the animation's exit speed (7.8) and keeps his heading.
  const double v = norm(p.vel);
  p.want_dir = v > 0.3 ? unit(p.vel) : p.facing;
  p.want_speed = v > 6.0 ? 5.0 : (v > 1.8 ? 3.0 : 0.3);
}

void Match::start_slide(int i, Vec2 dir) {
  Player& p = players_[static_cast<std::size_t>(i)];
  p.anim = Anim::Slide;
  p.anim_t = 0.0;
  p.anim_len = kSlideLen;
  p.anim_dir = unit(dir, p.facing);
  p.anim_touched = false;
  p.facing = p.anim_dir;
  p.vel = p.anim_dir * std::max(norm(p.vel), 6.0);
  if (holder_ == i) holder_ = -1;
}

void Match::try_tackle_start(int i) {
  // 11.1: automatic when the other team has the ball, the tackler is in front of it (duel
  // likeliness >= 0.2) and the ball is within tackle range.
  Player& p = players_[static_cast<std::size_t>(i)];
  if (p.anim != Anim::None || holder_ < 0 || hands_ || team_of(holder_) == p.team) return;
  if (time_ - p.last_touch < kNoDoubleTouch) return;
  const Player& carrier = player(holder_);
  const Vec2 ball = xy(ball_.pos);
  // Started only if the ball will be within reach at the contact time (~0.15 s ahead).
  const Vec2 rel_then = ball + (xy(ball_.vel) - p.vel) * 0.15;
  if (dist(p.pos, rel_then) > 1.25 || dist(p.pos, ball) > 1.9) return;
  const double duel = 1.0 - (0.5 * dot(unit(carrier.pos - p.pos), unit(ball - carrier.pos, carrier.facing)) + 0.5);
  if (duel < 0.2) return;
  p.anim = Anim::Tackle;
  p.anim_t = 0.0;
  p.anim_len = kTackleLen;
  p.anim_touched = false;
  p.facing = unit(ball - p.pos, p.facing);
  p.want_dir = p.facing;
  p.want_speed = std::min(norm(p.vel), kDribbleSpeed);
}

void Match::animate(int i, std::mt19937_64& rng) {
  Player& p = players_[static_cast<std::size_t>(i)];
  const std::size_t si = static_cast<std::size_t>(i);
  if (p.anim == Anim::None) return;
  p.anim_t += kFrameSeconds;
  switch (p.anim) {
    case Anim::Kick:
      if (!kick_struck_[si] && p.anim_t >= kick_strike_at_[si]) {
        kick_struck_[si] = true;
        if (holder_ == i) strike(i, rng);
      }
      break;
    case Anim::Tackle: {
      // Contact window 0.09-0.24 s; reach ~1.1-1.25 m from the body, in front of it.
      if (!p.anim_touched && p.anim_t >= 0.09 && p.anim_t <= 0.24 && holder_ >= 0 && !hands_ &&
          team_of(holder_) != p.team) {
        const Vec2 to_ball = xy(ball_.pos) - p.pos;
        const double reach = 0.9 + 0.6 * p.stat(p.stats.standing_tackle) * uniform(rng, 0.5, 1.0);
        if (ball_.pos.z < 0.5 && norm(to_ball) <= reach && dot(to_ball, p.facing) > -0.3) {
          p.anim_touched = true;
          const Vec2 away = unit(to_ball, p.facing);
          const Vec3 v{0.5 * ball_.vel.x + 4.0 * away.x, 0.5 * ball_.vel.y + 4.0 * away.y,
                       uniform(rng, 0.5, 1.5)};
          release_ball(i, v, false);
        }
      }
      break;
    }
    case Anim::Slide: {
      // Speed fades over the slide; contact with the ball or the carrier's legs.
      const double frac = std::max(0.0, 1.0 - p.anim_t / p.anim_len);
      p.want_dir = p.anim_dir;
      p.want_speed = 0.0;
      p.vel = p.anim_dir * (6.0 * frac);
      const Vec2 foot = p.pos + p.anim_dir * 0.7;
      if (!p.anim_touched && ball_.pos.z < 0.5 && dist(xy(ball_.pos), foot) <= 0.8 &&
          !(hands_ && holder_ >= 0)) {
        p.anim_touched = true;
        const Vec3 in = ball_.vel;
        const Vec3 v{6.0 * p.anim_dir.x - 0.28 * in.x, 6.0 * p.anim_dir.y - 0.28 * in.y,
                     6.0 - 0.28 * in.z};
        release_ball(i, v, false);
      } else if (!p.anim_touched && holder_ >= 0 && team_of(holder_) != p.team &&
                 p.anim_t > 0.1 && dist(player(holder_).pos, foot) < 0.75) {
        // Leg contact before the ball: a foul when it comes from behind or from the side
        // (severity > 1 of 11.4 simplified to the angle to the victim's facing).
        const Player& v = player(holder_);
        if (dot(p.anim_dir, v.facing) > -0.3) {
          const bool box = std::abs(v.pos.y) < 20.09 &&
                           std::abs(v.pos.x - (v.team == 0 ? kPitchHalfW : -kPitchHalfW)) < 16.44;
          stop_play(box ? StopReason::Penalty : StopReason::FreeKick);
          return;
        }
      }
      if (p.anim_t >= p.anim_len) {
        p.anim = Anim::Down;
        p.anim_t = 0.0;
        p.anim_len = kDownLen;
        p.vel = {};
      }
      return;
    }
    case Anim::Down:
      p.want_speed = 0.0;
      p.vel = {};
      break;
    case Anim::None: break;
  }
  if (p.anim_t >= p.anim_len) p.anim = Anim::None;
}

void Match::release_ball(int toucher, Vec3 vel, bool intentional) {
  holder_ = -1;
  hands_ = false;
  ball_.vel = vel;
  last_toucher_ = toucher;
  last_touch_intentional_ = intentional;
  last_touch_time_ = time_;
  team_touch_time_[static_cast<std::size_t>(team_of(toucher))] = time_;
  players_[static_cast<std::size_t>(toucher)].last_touch = time_;
}

int Match::choose_receiver(int kicker, Vec2 u, double input_power) const {
  // 9.1 (AI_GetPass): team-mates including the keeper scored by distance to the manual target
  // and angle to the stick; the lowest score wins, ties to the lower index.
  const Player& k = player(kicker);
  const Vec2 p = k.pos + unit(k.vel, k.facing) * 0.2;
  const Vec2 manual = p + u * std::clamp(60.0 * input_power, 1.0, 100.0);
  int best = -1;
  double best_score = std::numeric_limits<double>::infinity();
  const int lo = k.team == 0 ? 0 : kNumLeft;
  const int hi = k.team == 0 ? kNumLeft : kNumPlayers;
  for (int j = lo; j < hi; ++j) {
    if (j == kicker) continue;
    const Player& m = player(j);
    const double d = dist(m.pos, p);
    const Vec2 q = m.pos + m.vel * (0.7 * std::pow(std::min(1.0, 0.3 + 0.05 * d), 0.7));
    const double score = 0.8 * std::pow(std::min(dist(q, manual), 70.0) / 70.0, 0.8) +
                         angle_between(unit(q - p, u), u) / kPi;
    if (score < best_score) {
      best_score = score;
      best = j;
    }
  }
  return best;
}

void Match::strike(int i, std::mt19937_64& rng) {
  if (kick_kind_[static_cast<std::size_t>(i)] == kShot) strike_shot(i, rng);
  else strike_pass(i, rng);
}

void Match::strike_pass(int i, std::mt19937_64& rng) {
  const std::size_t si = static_cast<std::size_t>(i);
  const Player& k = player(i);
  const int kind = kick_kind_[si];
  const double gf = std::clamp((kick_gauge_[si] - 60.0) / 940.0, 0.0, 1.0);
  const double input_power = std::pow(gf, kind == kShortPass ? 0.7 : (kind == kLongPass ? 0.65 : 0.55));
  const Vec2 stick = kick_stick_[si];
  const Vec2 u = norm(stick) > 0.5 ? stick : k.facing;
  const int r = choose_receiver(i, u, input_power);
  last_receiver_ = r;
  const Vec2 p = k.pos + unit(k.vel, k.facing) * 0.2;
  Vec2 d = u * 10.0;
  if (r >= 0) {
    const Player& m = player(r);
    const double dd = dist(m.pos, p);
    d = m.pos + m.vel * (0.7 * std::pow(std::min(1.0, 0.3 + 0.05 * dd), 0.7)) - p;
  }
  const double attack = k.team == 0 ? 1.0 : -1.0;
  if (kind == kLongPass) d.x += 0.2 * norm(d) * attack;  // long passes lead towards goal
  const double D = std::min(norm(d), 60.0);
  const bool high = kind == kHighPass;
  // 9.2: power and elevation, launch 36 (P + 0.3) capped at 30 / 42 m/s (+ half the ball's speed).
  const double P = (high ? 1.15 : 1.8) * std::pow(D / 60.0, 1.4);
  const double elev = high ? 0.45 - 0.15 * D / 60.0 : 0.11;
  const double ball_speed = norm(ball_.vel);
  double speed = std::min(36.0 * (P + 0.3), (high ? 42.0 : 30.0) + 0.5 * ball_speed);
  // 9.3: noise grows with speed, a recent opponent touch and a weaker control skill.
  const bool contested = time_ - team_touch_time_[static_cast<std::size_t>(1 - k.team)] < 1.0;
  const double rr = 0.03 + 0.08 * std::pow(norm(k.vel) / 8.0, 2.0) + (contested ? 0.1 : 0.0) +
                    0.1 * (1.0 - k.stat(k.stats.ball_control));
  Vec2 h = unit(d, u);
  h = rotate(h, uniform(rng, -1.0, 1.0) * 0.5 * kPi * std::min(rr, 0.5));
  speed *= 1.0 - 0.3 * std::min(rr, 1.0) * uniform(rng, 0.0, 1.0);
  const double n = std::sqrt(1.0 + elev * elev);
  release_ball(i, {h.x * speed / n, h.y * speed / n, elev * speed / n}, true);
}

void Match::strike_shot(int i, std::mt19937_64& rng) {
  const std::size_t si = static_cast<std::size_t>(i);
  const Player& k = player(i);
  const double attack = k.team == 0 ? 1.0 : -1.0;
  const Vec2 goal{attack * kPitchHalfW, 0.0};
  const Vec2 o = k.pos + k.vel * 0.12;
  const Vec2 stick = kick_stick_[si];
  const Vec2 u = norm(stick) > 0.5 ? stick : k.facing;
  // 9.5: aim along the goal line by the stick's angle from the goal direction.
  const Vec2 g = unit(goal - o);
  const double a = std::atan2(g.x * u.y - g.y * u.x, dot(g, u));
  double s = std::clamp(a / (kPi / 2.0), -1.0, 1.0);
  s = sign(s) * std::pow(std::abs(s), 0.7);
  const Vec2 aim{goal.x, 3.33 * s};
  const Vec2 shot_dir = unit(aim - xy(ball_.pos), g);
  // 9.6: power.
  const double gf = std::clamp((kick_gauge_[si] - 60.0) / 940.0, 0.0, 1.0);
  const double dp = std::clamp(std::pow(gf, 0.6), 0.01, 1.0);
  const double v = norm(k.vel);
  double dir_f = 0.5;
  if (v > 0.5) {
    const double ang = angle_between(unit(k.vel), shot_dir);
    dir_f = std::clamp(1.0 - std::abs(ang - 0.2 * kPi) / (0.8 * kPi), 0.0, 1.0);
  }
  const double power_factor = (0.7 + 0.3 * std::pow(dir_f, 0.8)) * (0.7 + 0.3 * std::pow(std::min(v / 8.0, 1.0), 0.3));
  double speed = std::min(45.0 * (0.7 + 0.3 * std::sqrt(dp)) * power_factor,
                          32.0 + 13.0 * k.stat(k.stats.shot_power));
  // 9.7: accuracy, best case as aimed at 0.05 elevation, worst case pulled towards the kicking
  // movement with a random vector, high and weak; mixed by U^(0.7 shot skill).
  const double e_speed = 1.0 - 0.25 * std::min(std::abs(v - 3.5) / 4.5, 1.0);
  const double e_angle = 1.0 - 0.3 * angle_between(k.facing, shot_dir) / kPi;
  const double e_power = 1.0 - 0.2 * std::clamp((speed - 30.0) / 15.0, 0.0, 1.0);
  const double diff = std::clamp(1.0 - 0.9 * e_speed * e_angle * e_power, 0.0, 1.0);
  const Vec2 move = v > 0.5 ? unit(k.vel) : k.facing;
  Vec2 worst = unit(shot_dir + (move - shot_dir) * (0.8 * diff), shot_dir);
  double rx = 0, ry = 0, rz = 0;
  {
    // Uniform in the ball of radius 0.5 diff.
    const double z = uniform(rng, -1.0, 1.0), th = uniform(rng, 0.0, 2.0 * kPi);
    const double rad = 0.5 * diff * std::cbrt(uniform(rng, 0.0, 1.0));
    const double q = std::sqrt(1.0 - z * z);
    rx = rad * q * std::cos(th);
    ry = rad * q * std::sin(th);
    rz = rad * z;
  }
  worst = unit(worst + Vec2{rx, ry}, worst);
  const double worst_elev = std::max(0.0, 0.7 * std::pow(diff, 0.7) * uniform(rng, 0.5, 1.0) + rz);
  const double worst_speed = speed * (1.0 - 0.5 * std::pow(diff, 0.7));
  const double w = std::pow(uniform(rng, 0.0, 1.0), 0.7 * k.stat(k.stats.shot));
  const Vec2 h = unit(shot_dir * (1.0 - w) + worst * w, shot_dir);
  const double elev = 0.05 * (1.0 - w) + worst_elev * w;
  speed = speed * (1.0 - w) + worst_speed * w;
  const double n = std::sqrt(1.0 + elev * elev);
  last_shot_time_ = time_;
  last_receiver_ = -1;
  release_ball(i, {h.x * speed / n, h.y * speed / n, elev * speed / n}, true);
}

// ---------------------------------------------------------------------------------------------
// Ball contact.

void Match::carry_ball() {
  // Dribbling is modelled as a ball kept in front of the feet (9.4's control point): 0.34 +
  // 0.08 v m ahead, reached at <= 4 m/s relative speed, so a sprinting carrier's ball is farther
  // out and easier to tackle. A keeper holds it at chest height.
  const Player& p = player(holder_);
  const Vec2 dir = norm(p.vel) > 0.3 ? unit(p.vel) : p.facing;
  Vec3 target;
  if (hands_) {
    target = {p.pos.x + dir.x * 0.3, p.pos.y + dir.y * 0.3, 1.0};
  } else {
    const double off = 0.34 + 0.08 * norm(p.vel);
    target = {p.pos.x + dir.x * off, p.pos.y + dir.y * off, kBallRadius};
  }
  const Vec3 old = ball_.pos;
  // Relative catch-up of at most 4 m/s horizontally and 3 m/s vertically per frame.
  Vec3 moved = old;
  const Vec2 carried = xy(old) + p.vel * kFrameSeconds;
  const Vec2 gap = xy(target) - carried;
  const double g = norm(gap);
  const double step = 4.0 * kFrameSeconds;
  const Vec2 nxy = g <= step ? xy(target) : carried + gap * (step / g);
  moved.x = nxy.x;
  moved.y = nxy.y;
  const double dz = target.z - old.z;
  moved.z = old.z + std::clamp(dz, -3.0 * kFrameSeconds, 3.0 * kFrameSeconds);
  ball_.vel = {(moved.x - old.x) / kFrameSeconds, (moved.y - old.y) / kFrameSeconds,
               (moved.z - old.z) / kFrameSeconds};
  ball_.pos = moved;
  if (hands_) return;
  // GRF's ball is free between dribble touches, so a dribble into an opponent's legs is a
  // body block (1.5 step 1, 11.3): the ball runs loose off him and counts as his touch.
  for (int j = 0; j < kNumPlayers; ++j) {
    const Player& o = player(j);
    if (o.team == p.team || o.anim == Anim::Down) continue;
    const Vec2 off = xy(ball_.pos) - o.pos;
    if (norm(off) < kBodyRadius + kBallRadius && ball_.pos.z < 0.5) {
      const Vec2 away = unit(off, unit(p.vel, p.facing));
      release_ball(j, {0.3 * p.vel.x + 2.5 * away.x, 0.3 * p.vel.y + 2.5 * away.y, 0.5}, false);
      return;
    }
  }
}

double Match::keeper_reach(int k) const {
  // 10.2 keeper contact points and times, counted from when he reacted to the shot: only his
  // body (0.45 m) for the first 90 ms, then the catch reach 0.9 m, growing with a dive to 2.5 m
  // between 0.17 and 0.36 s. Without a shot to react to, the standing catch reach.
  const double alert = keeper_alert_[static_cast<std::size_t>(team_of(k))];
  if (alert < 0.0) return 0.9;
  const double tau = time_ - alert;
  if (tau < 0.09) return 0.45;
  return 0.9 + 1.6 * std::clamp((tau - 0.17) / 0.19, 0.0, 1.0);
}

bool Match::player_can_touch(int i) const {
  const Player& p = player(i);
  if (p.anim == Anim::Down || p.anim == Anim::Slide || p.anim == Anim::Tackle) return false;
  if (p.anim == Anim::Kick) return false;
  return time_ - p.last_touch >= kNoDoubleTouch;
}

void Match::touches(std::mt19937_64& rng) {
  if (holder_ >= 0 || stopped()) return;
  // The closest player able to reach the free ball touches it (first touch, trap, block, save).
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  bool best_hands = false;
  for (int i = 0; i < kNumPlayers; ++i) {
    if (!player_can_touch(i)) continue;
    const Player& p = player(i);
    const double d = dist(xy(ball_.pos), p.pos);
    const bool teammate_kick = last_touch_intentional_ && last_toucher_ >= 0 &&
                               team_of(last_toucher_) == p.team;
    const bool hands = p.keeper() && in_own_box(i) && !teammate_kick;
    double reach = kFootReach, max_z = ball_.pos.z <= 0.5 ? 0.5 : kTrapMaxZ;
    if (ball_.pos.z > 0.5) reach = 0.6;
    if (hands) {
      reach = std::max(reach, keeper_reach(i));
      max_z = 2.4;
    }
    if (d <= reach && ball_.pos.z <= max_z && d < best_d) {
      best = i;
      best_d = d;
      best_hands = hands;
    }
  }
  if (best < 0) return;
  Player& p = players_[static_cast<std::size_t>(best)];
  const Vec3 rel{ball_.vel.x - p.vel.x, ball_.vel.y - p.vel.y, ball_.vel.z};
  const double rs = norm(rel);
  if (best_hands) {
    keeper_touch(best, rs, rng);
    return;
  }
  const bool opp_kick = last_toucher_ >= 0 && team_of(last_toucher_) != p.team;
  if (rs > 25.0) {
    // A block (11.3): redirected away from the body, speed <= 0.7 x incoming.
    const Vec2 away = unit(xy(ball_.pos) - p.pos, unit(xy(ball_.vel)) * -1.0);
    const Vec2 inc = unit(xy(ball_.vel));
    const Vec2 out = unit(inc * 0.3 + away + Vec2{uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5)}, away);
    const double s = norm(ball_.vel) * uniform(rng, 0.3, 0.7);
    release_ball(best, {out.x * s, out.y * s, uniform(rng, 0.0, 2.0)}, false);
    return;
  }
  // A hard or contested ball may bounce off (touch difficulty, 9.3 / 14.2).
  const double bad = std::clamp((rs - 12.0) / 30.0, 0.0, 0.5) * (1.2 - p.stat(p.stats.ball_control)) +
                     (opp_kick ? 0.05 : 0.0);
  if (uniform(rng, 0.0, 1.0) < bad) {
    const Vec2 inc = xy(ball_.vel);
    const Vec2 side = rotate(unit(inc), kPi / 2.0) * uniform(rng, -2.5, 2.5);
    release_ball(best, {0.35 * inc.x + side.x, 0.35 * inc.y + side.y, uniform(rng, 0.0, 1.0)}, false);
    return;
  }
  // Control: the ball is now at his feet.
  holder_ = best;
  hands_ = false;
  hold_since_ = time_;
  last_toucher_ = best;
  last_touch_intentional_ = false;
  last_touch_time_ = time_;
  team_touch_time_[static_cast<std::size_t>(p.team)] = time_;
  p.last_touch = time_;
}

void Match::keeper_touch(int k, double rel, std::mt19937_64& rng) {
  // 12.3: catch when (1 - min(rel, 40)/40)(1 - (1 - min(t / 0.912 s, 1))^0.6) >= 0.3, t the time
  // since the attacker's last touch; otherwise parry.
  Player& p = players_[static_cast<std::size_t>(k)];
  const double t = time_ - last_touch_time_;
  const double q = (1.0 - std::min(rel, 40.0) / 40.0) * (1.0 - std::pow(1.0 - std::min(t / 0.912, 1.0), 0.6));
  const bool own_touch = last_toucher_ >= 0 && team_of(last_toucher_) == p.team;
  if (q >= 0.3 || own_touch) {
    holder_ = k;
    hands_ = true;
    hold_since_ = time_;
    last_toucher_ = k;
    last_touch_intentional_ = false;
    last_touch_time_ = time_;
    team_touch_time_[static_cast<std::size_t>(p.team)] = time_;
    p.last_touch = time_;
    return;
  }
  const double out_x = p.team == 0 ? 1.0 : -1.0;  // away from his goal
  const Vec2 vb = xy(ball_.vel);
  const Vec2 side = rotate(Vec2{out_x, 0.0}, kPi / 2.0) * uniform(rng, -1.0, 1.0);
  const Vec2 dir = unit(vb * -0.1 + p.vel * 2.0 + Vec2{4.0 * out_x, 0.0} + side, {out_x, 0.0});
  const double s = 0.3 * norm(ball_.vel) + 2.5 * norm(p.vel);
  release_ball(k, {dir.x * s, dir.y * s, ball_.vel.z * 0.3 + 1.2}, false);
}

void Match::collisions() {
  // 7.7 simplified: bodies of radius 0.36 m pushed apart, at most 0.08 m per frame.
  for (int i = 0; i < kNumPlayers; ++i) {
    for (int j = i + 1; j < kNumPlayers; ++j) {
      Player& a = players_[static_cast<std::size_t>(i)];
      Player& b = players_[static_cast<std::size_t>(j)];
      const Vec2 d = b.pos - a.pos;
      const double n = norm(d);
      if (n >= 2.0 * kBodyRadius) continue;
      const double overlap = std::min(2.0 * kBodyRadius - n, 0.08);
      const Vec2 u = unit(d, {0.0, 1.0});
      // The ball holder gets a small advantage (GRF: +0.4 of a +-1 bias scale).
      double share_a = 0.5;
      if (holder_ == i) share_a = 0.4;
      else if (holder_ == j) share_a = 0.6;
      a.pos = a.pos - u * (overlap * share_a);
      b.pos = b.pos + u * (overlap * (1.0 - share_a));
    }
  }
  // Nobody leaves the run-off area (+-60 x +-40 m, 1.1).
  for (Player& p : players_) {
    p.pos.x = std::clamp(p.pos.x, -kRunOffX, kRunOffX);
    p.pos.y = std::clamp(p.pos.y, -kRunOffY, kRunOffY);
  }
}

void Match::update_owner() {
  if (holder_ >= 0) {
    owner_ = holder_;
    return;
  }
  owner_ = last_toucher_ >= 0 && has_possession(last_toucher_) ? last_toucher_ : -1;
}

void Match::stop_play(StopReason why) {
  stop_ = why;
  switch (why) {
    case StopReason::GoalLeft:
    case StopReason::GoalRight: mode_ = GameMode::KickOff; break;
    case StopReason::GoalKick: mode_ = GameMode::GoalKick; break;
    case StopReason::Corner: mode_ = GameMode::Corner; break;
    case StopReason::ThrowIn: mode_ = GameMode::ThrowIn; break;
    case StopReason::FreeKick: mode_ = GameMode::FreeKick; break;
    case StopReason::Penalty: mode_ = GameMode::Penalty; break;
    case StopReason::None: break;
  }
}

void Match::check_goal_and_out(Vec3 prev) {
  if (stopped()) return;
  const Vec3 now = ball_.pos;
  for (const double side : {1.0, -1.0}) {
    const double plane = side * kGoalPlaneX;
    const bool crossed = (prev.x - plane) * side < 0.0 && (now.x - plane) * side >= 0.0;
    if (!crossed) continue;
    const double f = (plane - prev.x) / (now.x - prev.x);
    const double y = prev.y + f * (now.y - prev.y);
    const double z = prev.z + f * (now.z - prev.z);
    // 13.1: between the posts, under the bar, not through the side netting.
    const bool side_net = std::abs(prev.y) >= kGoalHalfWidth && std::abs(prev.x) > 54.83;
    if (std::abs(y) < kGoalHalfWidth && z <= kGoalHeight && !side_net) {
      const int team = side > 0 ? 0 : 1;  // the team attacking that goal
      ++score_[static_cast<std::size_t>(team)];
      holder_ = -1;
      stop_play(team == 0 ? StopReason::GoalLeft : StopReason::GoalRight);
      return;
    }
    // 13.2: a corner when the last toucher defends that end, else a goal kick.
    const int defender = side > 0 ? 1 : 0;
    const bool corner = last_toucher_ >= 0 && team_of(last_toucher_) == defender;
    holder_ = -1;
    stop_play(corner ? StopReason::Corner : StopReason::GoalKick);
    return;
  }
  if (std::abs(now.y) > kSideOutY) {
    holder_ = -1;
    stop_play(StopReason::ThrowIn);
  }
}

}  // namespace spd::envs::football
