#pragma once
// Replay of the MPE predator-prey world from an explicit start state and a list of actions, the
// core of `spd_app replay --env mpe_tag`. Formats (docs/mpe.md, "Replay"):
//   STATE.json   {"agents": [{"pos": [x, y], "vel": [vx, vy]}, ...], "landmarks": [{"pos": [x, y]}, ...]}
//                in world order: predators first, the last num_prey agents the prey.
//   ACTIONS.csv  one row per step, one integer action 0-4 per agent (all agents, world order),
//                comma-separated; blank lines are skipped; the first line may be a header whose
//                fields are all names (starting with a letter or '_'), with one name per agent.
//   TRACE.csv    header `step,entity,x,y,vx,vy,reward`, then one row per step and entity, step 0
//                being the start state (reward 0); entity is the PettingZoo name (adversary_<i>,
//                agent_<i>, landmark_<i>); numbers as %.17g; reward is the agent's own PettingZoo
//                reward of that step, 0 for landmarks.
// Every error is a std::runtime_error whose message names the file, the place (JSON path or CSV
// line) and the problem.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "envs/mpe_world.hpp"

namespace spd::envs {

struct MpeStartState {
  std::vector<Vec2> agent_pos;
  std::vector<Vec2> agent_vel;
  std::vector<Vec2> landmark_pos;
};

// One entity at one step of a replay.
struct MpeTraceRow {
  int step = 0;
  int entity = 0;  // world index: agents, then landmarks
  Vec2 pos;
  Vec2 vel;
  double reward = 0.0;
};

struct MpeTrace {
  int num_predators = 0;
  int num_prey = 0;
  int num_landmarks = 0;
  std::vector<MpeTraceRow> rows;  // step-major, entities in world order
};

// `source` names the input in error messages (the file name for files).
MpeStartState parse_mpe_state_json(std::string_view text, std::string_view source = "STATE.json");
std::vector<std::vector<int>> parse_mpe_actions_csv(std::string_view text, int num_agents,
                                                    std::string_view source = "ACTIONS.csv");
// Runs the world: PettingZoo simple_tag constants, the last num_prey agents the prey.
// Throws std::runtime_error when num_prey leaves no predator or no prey, or a row's size or an
// action is wrong (`state_source`, `actions_source` name the inputs in messages).
MpeTrace replay_mpe(const MpeStartState& start, const std::vector<std::vector<int>>& actions,
                    int num_prey, std::string_view state_source = "STATE.json",
                    std::string_view actions_source = "ACTIONS.csv");
// PettingZoo's name of a world entity: adversary_<i>, agent_<i> or landmark_<i>.
std::string mpe_entity_name(int entity, int num_predators, int num_agents);
std::string format_mpe_trace_csv(const MpeTrace& trace);
// State text + actions text -> TRACE.csv text.
std::string replay_mpe_csv(std::string_view state_json, std::string_view actions_csv, int num_prey,
                           std::string_view state_source = "STATE.json",
                           std::string_view actions_source = "ACTIONS.csv");
// The whole command: reads both files, writes out_csv.
void replay_mpe_to_csv(const std::filesystem::path& state_json,
                       const std::filesystem::path& actions_csv,
                       const std::filesystem::path& out_csv, int num_prey = 1);

}  // namespace spd::envs
