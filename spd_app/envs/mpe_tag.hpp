#pragma once
// PettingZoo 1.17 simple_tag (predator-prey) as a MultiAgentEnv: predators (PettingZoo's
// adversaries) first in world order, then prey (good agents), then landmarks; observations,
// rewards and episode end as upstream, with SPD's variants selected by MpeTagConfig.
// See docs/mpe.md for the layouts and what differs from PettingZoo.
#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string>

#include "envs/env.hpp"
#include "envs/mpe_config.hpp"
#include "envs/mpe_world.hpp"

namespace spd::envs {

// simple_tag.py make_world constants.
namespace tag {
inline constexpr double kPredatorSize = 0.075;
inline constexpr double kPredatorAccel = 3.0;
inline constexpr double kPredatorMaxSpeed = 1.0;
inline constexpr double kPreySize = 0.05;
inline constexpr double kPreyAccel = 4.0;
inline constexpr double kPreyMaxSpeed = 1.3;
inline constexpr double kLandmarkSize = 0.2;
inline constexpr double kCatchReward = 10.0;
}  // namespace tag

// The simple_tag world: num_predators predators, num_prey prey, num_landmarks landmarks, all at
// the origin at rest. Throws std::length_error beyond MpeWorld::kMaxEntities.
MpeWorld make_simple_tag_world(int num_predators, int num_prey, int num_landmarks);

// simple_tag.py is_collision: distance strictly below the sum of sizes.
bool tag_is_collision(const MpeWorld& world, int a, int b);
// simple_tag.py agent_reward's bound(x), x = |coordinate|.
double tag_bound_penalty(double x);
// PettingZoo rewards of every agent of the world (agents are entities [0, num_agents), the
// first num_predators of them predators) into out[0, num_agents).
void tag_rewards(const MpeWorld& world, int num_predators, int num_agents, std::span<double> out);
// Length of world agent `agent`'s observation (simple_tag.py observation).
int tag_obs_dim(int num_predators, int num_agents, int num_landmarks, int agent,
                bool observe_velocities);
// simple_tag.py observation of `agent`, cast to float32, into out[0, tag_obs_dim(...)).
void tag_observation(const MpeWorld& world, int num_predators, int num_agents, int agent,
                     bool observe_velocities, std::span<float> out);
// The scripted prey: the move action (1..4) whose direction has the largest component along
// (prey - nearest predator), i.e. the one that increases that distance fastest; ties go to the
// lower action, nearest-predator ties to the lower index. 0 when it sits on the predator.
int tag_flee_action(const MpeWorld& world, int num_predators, int prey);

class MpeTagEnv final : public MultiAgentEnv {
 public:
  // Throws std::invalid_argument with validate()'s message. Draws a first start state.
  MpeTagEnv(const MpeTagConfig& config, std::uint64_t seed);

  const EnvSpec& spec() const override { return spec_; }
  void seed(std::uint64_t seed) override;
  void reset() override;
  // Throws std::invalid_argument for a wrong count or an action outside [0, 5), and
  // std::logic_error when the episode is over (call reset()).
  StepResult step(std::span<const int> actions) override;
  // Learner agents' observations, each zero-padded to spec().obs_dim when predator and prey
  // observations differ in length (simple_tag_v2 with velocities).
  void observations(std::span<float> out) const override;
  // PettingZoo's state(): the learner agents' unpadded observations back to back.
  void state(std::span<float> out) const override;
  void avail_actions(std::span<std::uint8_t> out) const override;
  // The learner agents are the synergy-graph nodes (SPD's MPE graphs: all 4 agents when the
  // prey is learner-controlled); a node's position is its observation's own position (floats
  // 2..3), as the reference reads obs[2:4].
  int synergy_nodes() const override { return spec().n_agents; }
  void synergy_positions(std::span<const float> observations, std::span<float> out) const override;
  std::string rng_state() const override;
  // Throws std::invalid_argument when the text is not a generator state.
  void set_rng_state(const std::string& state) override;

  const MpeTagConfig& config() const { return config_; }
  const MpeWorld& world() const { return world_; }
  int num_world_agents() const { return num_agents_; }  // predators + prey
  int steps() const { return steps_; }                   // steps since the last reset
  // PettingZoo rewards of every world agent (learner or not) from the last step; 0 after reset.
  std::span<const double> agent_rewards() const {
    return {rewards_.data(), static_cast<std::size_t>(num_agents_)};
  }
  // The actions the world executed in the last step (prey replaced by its policy), world order.
  std::span<const int> last_world_actions() const {
    return {world_actions_.data(), static_cast<std::size_t>(num_agents_)};
  }
  // Starts an episode from an explicit state (world order); velocities of agents only, landmarks
  // are at rest. Throws std::invalid_argument on wrong sizes. Does not touch the generator.
  void reset_to(std::span<const Vec2> agent_pos, std::span<const Vec2> agent_vel,
                std::span<const Vec2> landmark_pos);
  // Advances with one action per world agent, prey included, bypassing the prey policy
  // (replay, tests). Same errors and episode accounting as step().
  StepResult step_world(std::span<const int> world_actions);
  // The observation of any world agent (learner or not), tag_obs_dim(...) floats.
  int world_obs_dim(int agent) const;
  void world_observation(int agent, std::span<float> out) const;

 private:
  StepResult advance();
  int uniform_action();

  MpeTagConfig config_;
  EnvSpec spec_;
  MpeWorld world_;
  std::mt19937_64 rng_;
  int num_agents_ = 0;
  int steps_ = 0;
  std::array<double, MpeWorld::kMaxEntities> rewards_{};
  std::array<int, MpeWorld::kMaxEntities> world_actions_{};
};

// The environment behind a MultiAgentEnv pointer; throws std::invalid_argument with
// validate()'s message.
std::unique_ptr<MultiAgentEnv> make_mpe_tag(const MpeTagConfig& config, std::uint64_t seed);

}  // namespace spd::envs
