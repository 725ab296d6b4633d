// Football engine, part 4: GRF's built-in AI (docs/football.md, "What is modelled" §12) for the
// keepers, the right centre-back, uncontrolled left players and any AI player that has the ball.
// These are Match members (declared in football_match.hpp) so they share its bookkeeping; they
// only set a player's wanted motion or start one of his actions.
#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "envs/football_match.hpp"
#include "envs/generator.hpp"

namespace spd::envs::football {

void Match::run_to(int i, Vec2 target, double speed) {
  Player& p = players_[static_cast<std::size_t>(i)];
  const Vec2 d = target - p.pos;
  if (norm(d) < 0.05) {
    p.want_speed = 0.0;
    p.want_dir = p.facing;
    return;
  }
  p.want_dir = unit(d);
  p.want_speed = snap_speed(speed, p.stats.max_speed);
}

void Match::ai_keeper(int i) {
  const Player& p = player(i);
  const std::size_t side = static_cast<std::size_t>(p.team);
  const double s = p.team == 0 ? -1.0 : 1.0;  // the x sign of his own goal
  const double gx = s * kPitchHalfW;
  const Vec2 goal{gx, 0.0};
  const Vec2 ball = xy(ball_.pos);
  // Shot incoming (12.3): a free ball last kicked by an opponent heading for this goal: its
  // straight line crosses within the panic margin, the prediction gets beyond the line within
  // 3 s, and it is within 32 m.
  bool incoming = false;
  Vec2 save_point = goal;
  if (holder_ < 0 && last_toucher_ >= 0 && team_of(last_toucher_) != p.team &&
      ball_.vel.x * s > 1.0 && dist(ball, goal) < 32.0) {
    const double t_cross = (gx - ball_.pos.x) / ball_.vel.x;
    const double y_cross = ball_.pos.y + ball_.vel.y * t_cross;
    if (std::abs(y_cross) < kGoalHalfWidth * 1.19) {
      for (std::size_t k = 0; k < pred_.size(); ++k) {
        if (pred_[k].x * s >= kPitchHalfW - 0.4) {
          incoming = true;
          save_point = {gx - 0.4 * s, pred_[k].y};
          break;
        }
      }
    }
  }
  if (incoming) {
    // Reaction = round(80 - 40 reaction) + 100 (1 - difficulty) ms after this decision.
    if (keeper_alert_[side] < 0.0) {
      const double diff = p.team == 0 ? settings_.left_difficulty : settings_.right_difficulty;
      const double reaction = (std::round(80.0 - 40.0 * p.stat(p.stats.reaction)) + 100.0 * (1.0 - diff)) / 1000.0;
      keeper_alert_[side] = time_ + reaction;
    }
    run_to(i, save_point, p.stats.max_speed);
    return;
  }
  keeper_alert_[side] = -1.0;
  // First to a loose ball: he runs for it like an outfielder.
  if (holder_ < 0 && designated_ == i) {
    const Vec2 t = ttb_point_[static_cast<std::size_t>(i)];
    run_to(i, t, std::min(kSprintSpeed, std::max(2.6 * dist(t, p.pos), kWalkSpeed)));
    return;
  }
  // Ball in the other half: stand 10 m off the goal.
  if (ball.x * s < 0.0) {
    const Vec2 t{gx - 10.0 * s, 0.0};
    run_to(i, t, std::min(kSprintSpeed, 2.6 * dist(t, p.pos)));
    return;
  }
  // Positioning on the bisector of the angle source -> posts (12.3). The source is the ball
  // 0.6 s (+ 0.2 of his time-to-ball) ahead, or while an opponent has the ball a mix of the
  // carrier and the ball; bias 1 (rush out to 0.5 m short of it) when the defender is beaten.
  const double look = 0.6 + 0.2 * ttb_[static_cast<std::size_t>(i)];
  const int k = std::clamp(static_cast<int>(look / (kPredStride * kFrameSeconds)) - 1, 0, kPredCount - 1);
  Vec2 src = holder_ >= 0 ? ball : xy(pred_[static_cast<std::size_t>(k)]);
  double bias = 0.0;
  if (holder_ >= 0 && team_of(holder_) != p.team) {
    const Player& c = player(holder_);
    const Vec2 carrier = c.pos + c.vel * 0.32;
    src = carrier * 0.4 + ball * 0.6;
    const double d = dist(carrier, goal);
    const Vec2 shoot = carrier + unit(goal - carrier) * std::max(0.0, d - 20.0 * std::min(d / 40.0, 1.0));
    const int cb = p.team == 1 ? kRightCentreBack : -1;
    const bool beaten = cb < 0 || dist(player(cb).pos, shoot) > dist(carrier, shoot) + 1.0;
    if (beaten) {
      bias = 1.0;
      // ... reduced by 70 % when another attacker is closer to goal and unmarked.
      const int lo = c.team == 0 ? 1 : kNumLeft;
      const int hi = c.team == 0 ? kNumLeft : kNumPlayers;
      for (int j = lo; j < hi; ++j) {
        if (j == holder_) continue;
        const Player& o = player(j);
        const bool unmarked = cb < 0 || dist(player(cb).pos, o.pos) > 3.0;
        if (dist(o.pos, goal) < d && unmarked) bias = 0.3;
      }
    }
  }
  const Vec2 p1{gx, kGoalHalfWidth}, p2{gx, -kGoalHalfWidth};
  const Vec2 b = unit(unit(p1 - src) + unit(p2 - src), {s, 0.0});
  const double line_x = gx - 0.7 * s;
  Vec2 anchor{line_x, std::clamp(src.y, -kGoalHalfWidth, kGoalHalfWidth)};
  if ((line_x - src.x) * s > 0.0 && std::abs(b.x) > 1e-6) {
    const double t = (line_x - src.x) / b.x;
    anchor = {line_x, std::clamp(src.y + b.y * t, -kGoalHalfWidth, kGoalHalfWidth)};
  }
  const double L = dist(anchor, src);
  const Vec2 target = anchor + unit(src - anchor, {-s, 0.0}) * std::min(L, std::max(0.7, (L - 0.5) * bias));
  run_to(i, target, std::min(kSprintSpeed, 2.6 * dist(target, p.pos)));
}

void Match::ai_centre_back(int i, std::mt19937_64& rng) {
  const Player& p = player(i);
  const double s = p.team == 0 ? -1.0 : 1.0;  // the x sign of his own goal
  const Vec2 goal{s * kPitchHalfW, 0.0};
  const Vec2 ball = xy(ball_.pos);
  const int lo = p.team == 0 ? kNumLeft : 1;  // attackers he can mark (never the keeper)
  const int hi = p.team == 0 ? kNumPlayers : kNumLeft;
  // A loose ball he is first to: go for it (first touch/trap happen in touches()).
  if (holder_ < 0 && designated_ == i) {
    const Vec2 t = ttb_point_[static_cast<std::size_t>(i)];
    run_to(i, t, std::max(2.6 * dist(t, p.pos), kWalkSpeed));
    return;
  }
  // His own keeper holds the ball: hold a position in front of him.
  if (holder_ >= 0 && team_of(holder_) == p.team) {
    run_to(i, {s * 35.0, 0.0}, 2.6 * dist({s * 35.0, 0.0}, p.pos));
    return;
  }
  // The attacker treated as carrier: the holder, or the attacker first to the loose ball.
  int carrier = holder_ >= 0 && team_of(holder_) != p.team && player(holder_).index != 0 ? holder_ : -1;
  if (carrier < 0) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = lo; j < hi; ++j) {
      if (ttb_[static_cast<std::size_t>(j)] < best) {
        best = ttb_[static_cast<std::size_t>(j)];
        carrier = j;
      }
    }
  }
  // Marking (12.4): the attacker closest to 0.8 (goal - 2 m) + 0.2 ball, 5.5 m bonus for the
  // carrier, re-evaluated every 400 ms.
  if (marked_ < 0 || time_ - marked_time_ >= 0.4 - 1e-9) {
    const Vec2 danger = Vec2{s * (kPitchHalfW - 2.0), 0.0} * 0.8 + ball * 0.2;
    double best = std::numeric_limits<double>::infinity();
    for (int j = lo; j < hi; ++j) {
      const double d = dist(player(j).pos, danger) - (j == carrier ? 5.5 : 0.0);
      if (d < best) {
        best = d;
        marked_ = j;
      }
    }
    marked_time_ = time_;
  }
  const Player& a = player(marked_);
  const Vec2 apos = a.pos + a.vel * 0.5;
  const double d = dist(apos, goal);
  const Vec2 u = unit(goal - apos, {s, 0.0});
  Vec2 target;
  if (marked_ == carrier && holder_ == carrier) {
    // Close to goal he goes onto the carrier goal-side; farther out he waits on the line at the
    // carrier's shooting point, 4 m nearer to it than the carrier.
    if (d <= 28.0) {
      target = apos + u * std::clamp(d - 24.0, 0.4, 4.0);
    } else {
      const Vec2 shoot = apos + u * (d - 24.0);
      target = apos + u * std::min(4.0, dist(apos, shoot));
    }
  } else {
    const Vec2 shoot = apos + u * std::max(0.4, d - (marked_ == carrier ? 24.0 : 8.0));
    target = apos + u * std::min(4.0, dist(apos, shoot));
  }
  // Offside-trap line (12.4): never deeper than the deepest of 15 m, the ball (+ a lead
  // shrinking near goal), the ball at +0.7 s and the carrier + 4 m, measured from halfway.
  {
    const double bu = ball.x * s;
    double trap = std::max(15.0, bu + 25.0 * (1.0 - std::clamp((bu + 10.0) / 59.0, 0.0, 1.0)));
    const int k = std::clamp(static_cast<int>(0.7 / (kPredStride * kFrameSeconds)) - 1, 0, kPredCount - 1);
    trap = std::max(trap, pred_[static_cast<std::size_t>(k)].x * s);
    if (carrier >= 0) {
      const Player& c = player(carrier);
      trap = std::max(trap, (c.pos.x + 0.15 * c.vel.x) * s + 4.0);
    }
    if (target.x * s > trap) target.x = trap * s;
  }
  run_to(i, target, 2.6 * dist(target, p.pos));
  // AI sliding (11.2): in front of the carrier, the ball loose from his feet (sprint dribble),
  // the ball at +200 ms 0.7-1.6 m away; a coin per decision stands in for GRF's other gates.
  if (holder_ >= 0 && team_of(holder_) != p.team && p.anim == Anim::None &&
      time_ - p.last_touch >= 0.6) {
    const Player& c = player(holder_);
    const Vec2 b200 = ball + xy(ball_.vel) * 0.2;
    const double duel = 1.0 - (0.5 * dot(unit(c.pos - p.pos), unit(ball - c.pos, c.facing)) + 0.5);
    const double db = dist(b200, p.pos);
    if (duel >= 0.7 && db >= 0.7 && db <= 1.6 && dist(ball, c.pos) >= 0.9 &&
        uniform(rng, 0.0, 1.0) < 0.3) {
      start_slide(i, unit(b200 - p.pos, p.facing));
    }
  }
}

void Match::ai_support(int i) {
  // Uncontrolled left field players (only when fewer than 3 agents, not used by FootballEnv):
  // go to a loose ball they are first to, else keep level with the ball, spread in y.
  const Player& p = player(i);
  if (holder_ < 0 && designated_ == i) {
    const Vec2 t = ttb_point_[static_cast<std::size_t>(i)];
    run_to(i, t, std::max(2.6 * dist(t, p.pos), kWalkSpeed));
    return;
  }
  const double lane = (p.index - 2) * 17.0;
  const Vec2 t{std::min(ball_.pos.x + 5.0, 45.0), lane};
  run_to(i, t, 2.6 * dist(t, p.pos));
}

void Match::ai_with_ball(int i) {
  // An AI player with the ball (12.5, rare here): keepers hold it briefly and pass; an outfield
  // player dribbles towards the other goal and shoots from about 18 m.
  Player& p = players_[static_cast<std::size_t>(i)];
  const double attack = p.team == 0 ? 1.0 : -1.0;
  if (p.keeper()) {
    p.want_speed = 0.0;
    const double wait = p.team == 0 ? 0.6 : 1.0;
    if (time_ - hold_since_ >= wait) {
      // Face the field, then a short pass to the best team-mate (9.1 with no stick).
      p.facing = {attack, 0.0};
      hands_ = false;
      start_kick(i, kShortPass, 100.0, {});
    }
    return;
  }
  const Vec2 goal{attack * kPitchHalfW, 0.0};
  if (dist(p.pos, goal) < 18.0) {
    start_kick(i, kShot, 100.0, {});
    return;
  }
  run_to(i, goal, kWalkSpeed);
}

}  // namespace spd::envs::football
