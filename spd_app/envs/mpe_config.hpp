#pragma once
// Configuration of the MPE predator-prey world (PettingZoo 1.17 simple_tag physics).
// Plain data; presets build the named variants, is_valid() / validate() name the first invalid field.
#include <string>

#include "common/validity.hpp"

namespace spd::envs {

enum class PreyControl {
  Learner,  // the prey is one of the learner's agents (SPD pretraining: all 4 agents controlled)
  Random,   // the prey takes a uniformly random action every step
  Scripted  // the prey flees from the nearest predator (a simple built-in heuristic)
};

struct MpeTagConfig : Validated<MpeTagConfig> {
  int num_predators = 3;             // PettingZoo's adversaries, world order first
  int num_prey = 1;                  // PettingZoo's good agents, after the predators
  int num_landmarks = 2;             // PettingZoo's obstacles
  int episode_limit = 25;            // PettingZoo's max_cycles
  bool observe_velocities = true;    // append the other prey's velocities (PettingZoo's other_vel)
  PreyControl prey_control = PreyControl::Random;
  // With a random or scripted prey, keep the prey as a (non-acting) learner slot as the SPD code
  // does downstream: the team has predators + prey agents, and the learner's action for the prey
  // slot is replaced before the world steps. Off: the learner controls only the predators.
  bool prey_keeps_learner_slot = false;

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

// PettingZoo simple_tag_v2 defaults: 3 predators, 1 prey, 2 landmarks, 25 steps, velocities.
MpeTagConfig simple_tag_v2_preset();
// SPD pretraining variant: 1 landmark, no velocities (12-float obs, 48-float state), 50 steps,
// all 4 agents controlled by the learner.
MpeTagConfig spd_tag_preset();
// SPD downstream variant: as spd_tag_preset() but the prey moves at random (keeping its slot).
MpeTagConfig spd_tag_downstream_preset();

}  // namespace spd::envs
