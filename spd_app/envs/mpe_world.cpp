#include "envs/fp_contract_off.hpp"  // first: floating-point results must not depend on -march

#include "envs/mpe_world.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace spd::envs {

Vec2 action_direction(int action) {
  switch (action) {
    case 1: return {-1.0, 0.0};
    case 2: return {1.0, 0.0};
    case 3: return {0.0, -1.0};
    case 4: return {0.0, 1.0};
    default: return {0.0, 0.0};
  }
}

double logaddexp0(double x) {
  // numpy's npy_logaddexp(0, x): the equal-arguments branch and the sign of (0 - x) select
  // which argument is factored out; reproducing them keeps results identical to the last bit.
  constexpr double kLn2 = 0.693147180559945309417232121458176568;
  if (x == 0.0) return kLn2;
  const double tmp = 0.0 - x;
  if (tmp > 0.0) return 0.0 + std::log1p(std::exp(-tmp));
  if (tmp <= 0.0) return x + std::log1p(std::exp(tmp));
  return tmp;  // NaN propagates as upstream
}

int MpeWorld::add_entity(const EntityProps& props, Vec2 pos, Vec2 vel) {
  if (n_ >= kMaxEntities) {
    throw std::length_error("MpeWorld::add_entity: the world holds at most " +
                            std::to_string(kMaxEntities) + " entities");
  }
  const auto i = static_cast<std::size_t>(n_);
  props_[i] = props;
  pos_[i] = pos;
  vel_[i] = vel;
  u_[i] = {};
  force_[i] = {};
  return n_++;
}

void MpeWorld::set_state(std::span<const Vec2> pos, std::span<const Vec2> vel) {
  if (pos.size() != static_cast<std::size_t>(n_) || vel.size() != static_cast<std::size_t>(n_)) {
    throw std::invalid_argument("MpeWorld::set_state: expected " + std::to_string(n_) +
                                " positions and velocities, got " + std::to_string(pos.size()) +
                                " and " + std::to_string(vel.size()));
  }
  for (std::size_t i = 0; i < pos.size(); ++i) {
    pos_[i] = pos[i];
    vel_[i] = vel[i];
  }
}

void MpeWorld::set_action(int i, int action) {
  if (action < 0 || action >= kNumMoveActions) {
    throw std::invalid_argument("MpeWorld::set_action: action " + std::to_string(action) +
                                " of entity " + std::to_string(i) + " is outside [0, 5)");
  }
  const auto k = static_cast<std::size_t>(i);
  const Vec2 d = action_direction(action);
  // Upstream builds u in {-1, 0, 1} and multiplies by the sensitivity; same products here.
  u_[k] = {d.x * props_[k].accel, d.y * props_[k].accel};
}

void MpeWorld::clear_actions() {
  for (std::size_t i = 0; i < static_cast<std::size_t>(n_); ++i) u_[i] = {};
}

Vec2 MpeWorld::contact_force(int a, int b) const {
  const auto ia = static_cast<std::size_t>(a);
  const auto ib = static_cast<std::size_t>(b);
  const double dx = pos_[ia].x - pos_[ib].x;
  const double dy = pos_[ia].y - pos_[ib].y;
  const double dist = std::sqrt(dx * dx + dy * dy);
  if (dist == 0.0) return {};
  const double dist_min = props_[ia].size + props_[ib].size;
  const double k = constants_.contact_margin;
  const double penetration = logaddexp0(-(dist - dist_min) / k) * k;
  // Same operation order as `contact_force * delta_pos / dist * penetration`.
  const double c = constants_.contact_force;
  return {c * dx / dist * penetration, c * dy / dist * penetration};
}

void MpeWorld::step() {
  const auto n = static_cast<std::size_t>(n_);
  for (std::size_t i = 0; i < n; ++i) {
    force_[i] = props_[i].movable ? u_[i] : Vec2{};
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (!props_[a].collide) continue;
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!props_[b].collide) continue;
      // A pair of immovable entities exerts nothing on either; skipping it changes no bit.
      if (!props_[a].movable && !props_[b].movable) continue;
      const Vec2 f = contact_force(static_cast<int>(a), static_cast<int>(b));
      if (props_[a].movable) {
        force_[a].x = f.x + force_[a].x;
        force_[a].y = f.y + force_[a].y;
      }
      if (props_[b].movable) {
        force_[b].x = -f.x + force_[b].x;
        force_[b].y = -f.y + force_[b].y;
      }
    }
  }
  const double keep = 1.0 - constants_.damping;
  const double dt = constants_.dt;
  const double mass = constants_.mass;
  for (std::size_t i = 0; i < n; ++i) {
    if (!props_[i].movable) continue;
    Vec2 v{vel_[i].x * keep, vel_[i].y * keep};
    v.x += force_[i].x / mass * dt;
    v.y += force_[i].y / mass * dt;
    const double max_speed = props_[i].max_speed;
    if (max_speed > 0.0) {
      const double speed = std::sqrt(v.x * v.x + v.y * v.y);
      if (speed > max_speed) {
        v.x = v.x / speed * max_speed;
        v.y = v.y / speed * max_speed;
      }
    }
    vel_[i] = v;
    pos_[i].x += v.x * dt;
    pos_[i].y += v.y * dt;
  }
}

}  // namespace spd::envs
