#pragma once
// The PettingZoo 1.17 MPE particle world (pettingzoo/mpe/_mpe_utils/core.py `World`) in double
// precision: point entities with a size, discrete-action forces, softplus contact forces over all
// entity pairs, damping, semi-implicit Euler with the velocity clamped before the position update.
// Fixed-capacity storage so a step never allocates. See docs/mpe.md.
#include <array>
#include <cstdint>
#include <span>

namespace spd::envs {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Vec2&, const Vec2&) = default;
};

// One entity's fixed properties (PettingZoo's Entity/Agent attributes).
struct EntityProps {
  double size = 0.05;
  // Force per unit action, PettingZoo's `accel` (its _set_action falls back to 5 when None).
  double accel = 5.0;
  // <= 0 means no speed limit (PettingZoo's max_speed None).
  double max_speed = 0.0;
  bool movable = false;
  bool collide = true;
};

// core.py World.__init__ constants; mass is Entity.initial_mass (density is unused upstream).
struct WorldConstants {
  double dt = 0.1;
  double damping = 0.25;
  double contact_force = 1e2;
  double contact_margin = 1e-3;
  double mass = 1.0;
};

inline constexpr int kNumMoveActions = 5;  // 0 no-op, 1 -x, 2 +x, 3 -y, 4 +y

// Unit direction of a discrete action (simple_env.py _set_action); {0,0} for 0.
// Precondition: 0 <= action < kNumMoveActions.
Vec2 action_direction(int action);

// np.logaddexp(0, x) with numpy's branch structure, so results match to the last bit.
double logaddexp0(double x);

class MpeWorld {
 public:
  // Room for the largest configuration spd_app builds (MpeTagConfig::validate bounds it).
  static constexpr int kMaxEntities = 32;

  explicit MpeWorld(WorldConstants constants = {}) : constants_(constants) {}

  // Appends an entity (agents first, then landmarks, by convention of the scenarios) and
  // returns its index. Throws std::length_error when the world is full.
  int add_entity(const EntityProps& props, Vec2 pos = {}, Vec2 vel = {});

  int size() const { return n_; }
  const WorldConstants& constants() const { return constants_; }
  const EntityProps& props(int i) const { return props_[static_cast<std::size_t>(i)]; }
  Vec2 pos(int i) const { return pos_[static_cast<std::size_t>(i)]; }
  Vec2 vel(int i) const { return vel_[static_cast<std::size_t>(i)]; }
  void set_pos(int i, Vec2 p) { pos_[static_cast<std::size_t>(i)] = p; }
  void set_vel(int i, Vec2 v) { vel_[static_cast<std::size_t>(i)] = v; }
  // Injects a full state; both spans must hold size() entries (std::invalid_argument otherwise).
  void set_state(std::span<const Vec2> pos, std::span<const Vec2> vel);

  // The action force of entity i for the next step: action_direction(action) * accel.
  // Only movable entities feel it. Throws std::invalid_argument for an action outside [0, 5).
  void set_action(int i, int action);
  // Clears every action force to zero (the no-op).
  void clear_actions();

  // core.py World.step: action forces, contact forces over all pairs a < b, integration.
  // Action forces persist until changed (PettingZoo sets every agent's action each step anyway).
  void step();

  // The contact force on a from b (PettingZoo's get_collision_force, force_a), ignoring the
  // movable flags. Coincident entities (d == 0) get no force: PettingZoo divides by d and
  // returns NaN there, which would poison the whole world state.
  Vec2 contact_force(int a, int b) const;
  // Total force applied in the last step() (action + contact); zero for immovable entities.
  Vec2 last_force(int i) const { return force_[static_cast<std::size_t>(i)]; }

 private:
  WorldConstants constants_;
  int n_ = 0;
  std::array<EntityProps, kMaxEntities> props_{};
  std::array<Vec2, kMaxEntities> pos_{};
  std::array<Vec2, kMaxEntities> vel_{};
  std::array<Vec2, kMaxEntities> u_{};
  std::array<Vec2, kMaxEntities> force_{};
};

}  // namespace spd::envs
