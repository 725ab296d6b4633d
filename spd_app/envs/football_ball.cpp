#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include "envs/football_ball.hpp"

#include <algorithm>

namespace spd::envs::football {

void ball_frame(BallState& b) {
  const double dt = kFrameSeconds;
  b.vel.z -= kGravity * dt;
  // Air drag on the 3-D speed, direction kept.
  const double speed = norm(b.vel);
  if (speed > 0.0) {
    const double s = std::max(speed - kAirDrag * speed * speed * dt, 0.0) / speed;
    b.vel.x *= s;
    b.vel.y *= s;
    b.vel.z *= s;
  }
  if (b.pos.z <= kBallRadius + 1e-9 && b.vel.z < 0.0) {
    double vz = std::max(kBounce * std::abs(b.vel.z) - kBounceLoss, 0.0);
    if (vz < 0.05) vz = 0.0;
    b.vel.z = vz;
    b.pos.z = kBallRadius;
  }
  const double bottom = b.pos.z - kBallRadius;
  if (bottom < kGrassHeight) {
    const double g = bottom <= 0.0 ? 1.0 : std::pow(1.0 - bottom / kGrassHeight, 0.7);
    const double vh = std::sqrt(b.vel.x * b.vel.x + b.vel.y * b.vel.y);
    if (vh > 0.0) {
      const double dec = (kRollFrictionQuad * g * vh * vh + kRollFrictionLin * g) * dt;
      const double s = std::max(vh - dec, 0.0) / vh;
      b.vel.x *= s;
      b.vel.y *= s;
    }
  }
  b.pos.x += b.vel.x * dt;
  b.pos.y += b.vel.y * dt;
  b.pos.z += b.vel.z * dt;
  // Ground contact inside the frame: bounce now rather than a frame later from below ground.
  if (b.pos.z < kBallRadius) {
    b.pos.z = kBallRadius;
    if (b.vel.z < 0.0) {
      const double vz = std::max(kBounce * std::abs(b.vel.z) - kBounceLoss, 0.0);
      b.vel.z = vz < 0.05 ? 0.0 : vz;
    }
  }
}

namespace {

// Reflects the ball off a contact normal n (unit) as GRF does: direction incoming + 1.1 n,
// 80 % of the speed, pushed out to the contact distance `contact` from `centre`.
void bounce_off(BallState& b, Vec3 n, Vec3 centre, double contact) {
  const double speed = norm(b.vel);
  Vec3 d{b.vel.x / std::max(speed, 1e-9) + 1.1 * n.x, b.vel.y / std::max(speed, 1e-9) + 1.1 * n.y,
         b.vel.z / std::max(speed, 1e-9) + 1.1 * n.z};
  const double dn = std::max(norm(d), 1e-9);
  const double s = 0.8 * speed / dn;
  b.vel = {d.x * s, d.y * s, d.z * s};
  b.pos = {centre.x + n.x * contact, centre.y + n.y * contact, centre.z + n.z * contact};
}

}  // namespace

bool ball_woodwork(BallState& b) {
  const double contact = kBallRadius + kPostRadius;
  for (const double gx : {kPitchHalfW, -kPitchHalfW}) {
    if (std::abs(b.pos.x - gx) > contact) continue;
    // Posts: vertical cylinders at (gx, +-3.7) up to the bar.
    for (const double py : {kGoalHalfWidth, -kGoalHalfWidth}) {
      const double dx = b.pos.x - gx, dy = b.pos.y - py;
      const double d = std::sqrt(dx * dx + dy * dy);
      if (d < contact && b.pos.z < kGoalHeight + kPostRadius && (b.vel.x * dx + b.vel.y * dy) < 0) {
        const Vec3 n{dx / std::max(d, 1e-9), dy / std::max(d, 1e-9), 0.0};
        bounce_off(b, n, {gx, py, b.pos.z}, contact);
        return true;
      }
    }
    // Crossbar: horizontal cylinder at z = 2.5 between the posts.
    if (std::abs(b.pos.y) < kGoalHalfWidth) {
      const double dx = b.pos.x - gx, dz = b.pos.z - kGoalHeight;
      const double d = std::sqrt(dx * dx + dz * dz);
      if (d < contact && (b.vel.x * dx + b.vel.z * dz) < 0) {
        const Vec3 n{dx / std::max(d, 1e-9), 0.0, dz / std::max(d, 1e-9)};
        bounce_off(b, n, {gx, b.pos.y, kGoalHeight}, contact);
        return true;
      }
    }
  }
  return false;
}

void predict_ball(const BallState& b, int stride, int count, std::vector<Vec3>& out) {
  out.resize(static_cast<std::size_t>(count));
  BallState s = b;
  for (int k = 0; k < count; ++k) {
    // A ball at rest on the ground stays there: fill the rest without integrating.
    if (s.vel.x == 0.0 && s.vel.y == 0.0 && s.vel.z == 0.0 && s.pos.z <= kBallRadius) {
      std::fill(out.begin() + k, out.end(), s.pos);
      return;
    }
    for (int f = 0; f < stride; ++f) ball_frame(s);
    out[static_cast<std::size_t>(k)] = s.pos;
  }
}

}  // namespace spd::envs::football
