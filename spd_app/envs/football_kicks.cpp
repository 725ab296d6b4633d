// Football engine, part 3b: the whole-body actions of Match (football_match.hpp): kicks with
// their gauge, strike and receiver choice (9), tackles (11.1), slides (11.2), the animations
// that carry them out, and the ball's release.
#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include <algorithm>
#include <cmath>
#include <limits>

#include "envs/football_match.hpp"
#include "envs/generator.hpp"

namespace spd::envs::football {

namespace {

constexpr double kPassStrike = 0.15;    // s into the pass animation (after the gauge's 100 ms)
constexpr double kShotStrike = 0.20;    // s into the shot animation
constexpr double kKickFollow = 0.15;    // s of animation after the strike
constexpr double kTackleLen = 0.45;
constexpr double kSlideLen = 0.6;
constexpr double kDownLen = 0.75;

double sign(double v) { return v < 0 ? -1.0 : 1.0; }

}  // namespace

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

void Match::take_ball(int i, bool hands) {
  Player& p = players_[static_cast<std::size_t>(i)];
  holder_ = i;
  hands_ = hands;
  hold_since_ = time_;
  last_toucher_ = i;
  last_touch_intentional_ = false;
  last_touch_time_ = time_;
  team_touch_time_[static_cast<std::size_t>(p.team)] = time_;
  p.last_touch = time_;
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

}  // namespace spd::envs::football
