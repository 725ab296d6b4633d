// Football engine, part 3c: the ball's contacts in Match (football_match.hpp): the carried
// ball, first touches, traps, blocks and keeper saves (10.2, 11.3, 12.3), player collisions,
// the reported owner (4.2), and goals and out of play (13).
#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include <algorithm>
#include <cmath>
#include <limits>

#include "envs/football_match.hpp"
#include "envs/generator.hpp"

namespace spd::envs::football {

namespace {

constexpr double kFootReach = 0.8;      // m: ball centre to body for a first touch / trap
constexpr double kTrapMaxZ = 1.8;       // m: chest/head traps of high balls

}  // namespace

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
  take_ball(best, false);
}

void Match::keeper_touch(int k, double rel, std::mt19937_64& rng) {
  // 12.3: catch when (1 - min(rel, 40)/40)(1 - (1 - min(t / 0.912 s, 1))^0.6) >= 0.3, t the time
  // since the attacker's last touch; otherwise parry.
  Player& p = players_[static_cast<std::size_t>(k)];
  const double t = time_ - last_touch_time_;
  const double q = (1.0 - std::min(rel, 40.0) / 40.0) * (1.0 - std::pow(1.0 - std::min(t / 0.912, 1.0), 0.6));
  const bool own_touch = last_toucher_ >= 0 && team_of(last_toucher_) == p.team;
  if (q >= 0.3 || own_touch) {
    take_ball(k, true);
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
