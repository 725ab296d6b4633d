#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include "envs/football_player.hpp"

#include <algorithm>
#include <numbers>

namespace spd::envs::football {

PlayerStats base_stats(int team_index) {
  PlayerStats s;
  switch (team_index) {
    case 0: s = {7.72, 0.80, 0.94, 0.94, 1.00, 0.94, 0.51, 0.36, 0.51}; break;
    case 1: s = {7.83, 0.79, 0.79, 0.83, 0.79, 0.83, 0.64, 0.79, 0.74}; break;
    case 2: s = {7.75, 0.69, 0.69, 1.00, 0.92, 0.84, 0.47, 1.00, 0.69}; break;
    default: s = {7.78, 0.73, 0.66, 1.00, 1.00, 0.95, 0.36, 1.00, 0.58}; break;
  }
  return s;
}

double snap_speed(double speed, double max_speed) {
  if (speed < 1.8) return std::max(speed, 0.0);
  if (speed < 4.2) return kDribbleSpeed;
  if (speed < 6.0) return kWalkSpeed;
  return max_speed;
}

void move_player(Player& p, double now) {
  const double dt = kFrameSeconds;
  const double vmax = p.stats.max_speed;
  const double target = std::clamp(p.want_speed, 0.0, vmax);
  const double v = norm(p.vel);
  // Cap (i): |dv| per frame, reduced up to 40 % for ~1 s after a touch of the ball.
  const double since_touch = now - p.last_touch;
  const double touch_penalty = since_touch < 1.0 ? 0.4 * (1.0 - since_touch) : 0.0;
  const double cap_i = 0.3 * (1.2 - 0.4 * std::pow(std::min(v / 8.0, 1.0), 1.5)) * (1.0 - touch_penalty);

  Vec2 dir = v > 1e-6 ? unit(p.vel) : unit(p.want_dir, p.facing);
  double speed = v;
  const Vec2 want = unit(p.want_dir, dir);
  if (target > 1e-6 && v > 0.3) {
    // Turning limit (7.4): beyond it the player brakes by 3 excess / pi of his velocity.
    const double max_turn = std::numbers::pi * dt * (0.7 + 0.3 * p.stat(p.stats.agility)) * 1.5 /
                            (v / 8.0 + 0.01);
    const double cross = dir.x * want.y - dir.y * want.x;
    const double ang = std::atan2(cross, dot(dir, want));
    const double turn = std::clamp(ang, -max_turn, max_turn);
    dir = rotate(dir, turn);
    const double excess = std::abs(ang) - std::abs(turn);
    // ... but never faster than cap (i), so a reversal decelerates through idle (7.3, 7.4).
    if (excess > 0.0) {
      speed = std::max(speed * std::max(0.0, 1.0 - 3.0 * excess / std::numbers::pi), speed - cap_i);
    }
  } else if (target > 1e-6) {
    dir = want;  // from (nearly) rest a player can set off in any direction
  }
  if (target > speed) {
    double gain = cap_i;
    if (speed > 1.8) {
      const double acc = p.stat(p.stats.acceleration);
      const double frac = std::clamp((speed - 1.8) / std::max(vmax - 1.8, 1e-6), 0.0, 1.0);
      gain = std::min(gain, 11.0 * (0.7 + 0.3 * acc) * (1.0 - std::pow(frac, 1.8)) * dt);
    }
    speed = std::min(target, speed + gain);
  } else {
    speed = std::max(target, speed - 0.8 * cap_i);
  }
  p.vel = dir * speed;
  p.pos = p.pos + p.vel * dt;
  if (speed > 0.5) p.facing = dir;
  else if (target > 1e-6) p.facing = want;
}

}  // namespace spd::envs::football
