#include "envs/mpe_config.hpp"

#include <string>

#include "envs/mpe_world.hpp"

namespace spd::envs {

std::string MpeTagConfig::first_problem() const {
  const auto bad = [](const char* field, const std::string& rule, long long got) {
    return std::string("MpeTagConfig: ") + field + " must be " + rule + " (got " +
           std::to_string(got) + ")";
  };
  if (num_predators < 1) return bad("num_predators", ">= 1", num_predators);
  if (num_prey < 1) return bad("num_prey", ">= 1", num_prey);
  if (num_landmarks < 0) return bad("num_landmarks", ">= 0", num_landmarks);
  const long long entities = static_cast<long long>(num_predators) + num_prey + num_landmarks;
  if (entities > MpeWorld::kMaxEntities) {
    return bad("num_predators + num_prey + num_landmarks",
               "<= " + std::to_string(MpeWorld::kMaxEntities), entities);
  }
  if (episode_limit < 1) return bad("episode_limit", ">= 1", episode_limit);
  switch (prey_control) {
    case PreyControl::Learner:
    case PreyControl::Random:
    case PreyControl::Scripted: break;
    default: return bad("prey_control", "Learner, Random or Scripted", static_cast<int>(prey_control));
  }
  return {};
}

MpeTagConfig simple_tag_v2_preset() {
  MpeTagConfig c;
  c.num_predators = 3;
  c.num_prey = 1;
  c.num_landmarks = 2;
  c.episode_limit = 25;
  c.observe_velocities = true;
  // PettingZoo's parallel env steps every agent, so all of them are the learner's.
  c.prey_control = PreyControl::Learner;
  c.prey_keeps_learner_slot = false;
  return c;
}

MpeTagConfig spd_tag_preset() {
  // The SPD code's variant of simple_tag_v2: the same teams, all of them the learner's.
  MpeTagConfig c = simple_tag_v2_preset();
  c.num_landmarks = 1;
  c.episode_limit = 50;
  c.observe_velocities = false;
  return c;
}

MpeTagConfig spd_tag_downstream_preset() {
  MpeTagConfig c = spd_tag_preset();
  c.prey_control = PreyControl::Random;
  c.prey_keeps_learner_slot = true;
  return c;
}

}  // namespace spd::envs
