#include "envs/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "envs/actions_csv.hpp"
#include "envs/mpe_tag.hpp"

namespace spd::envs {

namespace {

using nlohmann::json;

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw std::runtime_error(std::string(source) + ": " + what);
}

std::string describe(const json& j) {
  return std::string(j.type_name());
}

Vec2 read_pair(const json& parent, const char* key, std::string_view source,
               const std::string& path) {
  const auto it = parent.find(key);
  if (it == parent.end()) fail(source, path + ": missing key '" + key + "'");
  const std::string here = path + "." + key;
  if (!it->is_array()) fail(source, here + ": expected an array [x, y], got " + describe(*it));
  if (it->size() != 2) {
    fail(source, here + ": expected 2 numbers, got " + std::to_string(it->size()));
  }
  double v[2] = {0.0, 0.0};
  for (std::size_t k = 0; k < 2; ++k) {
    const json& e = (*it)[k];
    if (!e.is_number()) {
      fail(source, here + "[" + std::to_string(k) + "]: expected a number, got " + describe(e));
    }
    v[k] = e.get<double>();
    if (!std::isfinite(v[k])) {
      fail(source, here + "[" + std::to_string(k) + "]: not a finite number");
    }
  }
  return {v[0], v[1]};
}

const json& read_array(const json& root, const char* key, std::string_view source) {
  const auto it = root.find(key);
  if (it == root.end()) fail(source, std::string("missing key '") + key + "'");
  if (!it->is_array()) {
    fail(source, std::string(key) + ": expected an array, got " + describe(*it));
  }
  return *it;
}

// Line and column of nlohmann's 1-based byte count of the last character read.
std::string json_location(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte > 0 ? byte - 1 : 0, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(end - line_start + 1);
}

// nlohmann's message without its "[json.exception...] parse error at ...: " prefix.
std::string json_detail(const char* what) {
  const std::string s(what);
  const auto p = s.find("parse error");
  if (p == std::string::npos) return s;
  const auto colon = s.find(": ", p);
  return colon == std::string::npos ? s : s.substr(colon + 2);
}

std::string format_double(double v) {
  char buf[40];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), "cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(path.string(), "read error");
  return ss.str();
}

void check_num_prey(int num_agents, int num_prey, std::string_view state_source) {
  if (num_prey < 1 || num_prey >= num_agents) {
    fail(state_source, "--prey " + std::to_string(num_prey) + " must be between 1 and " +
                           std::to_string(num_agents - 1) + " for its " +
                           std::to_string(num_agents) + " agents (at least one predator and one prey)");
  }
}

}  // namespace

MpeStartState parse_mpe_state_json(std::string_view text, std::string_view source) {
  json root;
  try {
    root = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    fail(source, json_location(text, e.byte) + ": invalid JSON: " + json_detail(e.what()));
  } catch (const json::exception& e) {
    fail(source, std::string("invalid JSON: ") + e.what());
  }
  if (!root.is_object()) fail(source, "expected a JSON object at the top level, got " + describe(root));
  MpeStartState s;
  const json& agents = read_array(root, "agents", source);
  const json& landmarks = read_array(root, "landmarks", source);
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const std::string path = "agents[" + std::to_string(i) + "]";
    const json& a = agents[i];
    if (!a.is_object()) fail(source, path + ": expected an object, got " + describe(a));
    s.agent_pos.push_back(read_pair(a, "pos", source, path));
    s.agent_vel.push_back(read_pair(a, "vel", source, path));
  }
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    const std::string path = "landmarks[" + std::to_string(i) + "]";
    const json& l = landmarks[i];
    if (!l.is_object()) fail(source, path + ": expected an object, got " + describe(l));
    s.landmark_pos.push_back(read_pair(l, "pos", source, path));
  }
  if (s.agent_pos.size() < 2) {
    fail(source, "agents: need at least 2 agents (a predator and a prey), got " +
                     std::to_string(s.agent_pos.size()));
  }
  const std::size_t entities = s.agent_pos.size() + s.landmark_pos.size();
  if (entities > static_cast<std::size_t>(MpeWorld::kMaxEntities)) {
    fail(source, std::to_string(s.agent_pos.size()) + " agents and " +
                     std::to_string(s.landmark_pos.size()) + " landmarks exceed the world's " +
                     std::to_string(MpeWorld::kMaxEntities) + " entities");
  }
  return s;
}

std::vector<std::vector<int>> parse_mpe_actions_csv(std::string_view text, int num_agents,
                                                    std::string_view source) {
  ActionsCsv csv = parse_actions_csv(text, static_cast<std::size_t>(num_agents), kNumMoveActions,
                                     " \t\r");
  const ActionsCsvError& e = csv.error;
  const std::string where = "line " + std::to_string(e.line);
  const std::string step = where + " (step " + std::to_string(e.step) + ")";
  const std::string col = step + ", column " + std::to_string(e.column + 1);
  switch (e.problem) {
    case ActionsCsvProblem::None: break;
    case ActionsCsvProblem::HeaderWidth:
      fail(source, where + ": the header names " + std::to_string(e.fields) +
                       " columns, expected one per agent (" + std::to_string(num_agents) + ")");
    case ActionsCsvProblem::RowWidth:
      fail(source, step + ": expected " + std::to_string(num_agents) +
                       " actions (one per agent), got " + std::to_string(e.fields));
    case ActionsCsvProblem::NotInteger:
      fail(source, col + ": '" + std::string(e.field) + "' is not an integer action");
    case ActionsCsvProblem::OutOfRange:
      fail(source, col + ": action " + std::to_string(e.value) + " is outside 0..4");
  }
  return std::move(csv.rows);
}

MpeTrace replay_mpe(const MpeStartState& start, const std::vector<std::vector<int>>& actions,
                    int num_prey, std::string_view state_source, std::string_view actions_source) {
  const int num_agents = static_cast<int>(start.agent_pos.size());
  if (start.agent_vel.size() != start.agent_pos.size()) {
    fail(state_source, "agents: " + std::to_string(start.agent_pos.size()) + " positions but " +
                           std::to_string(start.agent_vel.size()) + " velocities");
  }
  check_num_prey(num_agents, num_prey, state_source);
  for (std::size_t r = 0; r < actions.size(); ++r) {
    if (actions[r].size() != static_cast<std::size_t>(num_agents)) {
      fail(actions_source, "step " + std::to_string(r + 1) + ": expected " +
                               std::to_string(num_agents) + " actions (one per agent), got " +
                               std::to_string(actions[r].size()));
    }
    for (std::size_t k = 0; k < actions[r].size(); ++k) {
      if (actions[r][k] < 0 || actions[r][k] >= kNumMoveActions) {
        fail(actions_source, "step " + std::to_string(r + 1) + ", agent " + std::to_string(k) +
                                 ": action " + std::to_string(actions[r][k]) + " is outside 0..4");
      }
    }
  }
  MpeTagConfig config;
  config.num_predators = num_agents - num_prey;
  config.num_prey = num_prey;
  config.num_landmarks = static_cast<int>(start.landmark_pos.size());
  config.episode_limit = std::max<int>(1, static_cast<int>(actions.size()));
  config.observe_velocities = false;
  config.prey_control = PreyControl::Learner;
  if (std::string why; !config.is_valid(&why)) fail(state_source, why);

  MpeTagEnv env(config, 0);
  env.reset_to(start.agent_pos, start.agent_vel, start.landmark_pos);
  MpeTrace trace;
  trace.num_predators = config.num_predators;
  trace.num_prey = num_prey;
  trace.num_landmarks = config.num_landmarks;
  const int entities = env.world().size();
  trace.rows.reserve((actions.size() + 1) * static_cast<std::size_t>(entities));
  const auto record = [&](int step) {
    const auto rewards = env.agent_rewards();
    for (int e = 0; e < entities; ++e) {
      MpeTraceRow row;
      row.step = step;
      row.entity = e;
      row.pos = env.world().pos(e);
      row.vel = env.world().vel(e);
      row.reward = e < num_agents ? rewards[static_cast<std::size_t>(e)] : 0.0;
      trace.rows.push_back(row);
    }
  };
  record(0);
  for (std::size_t r = 0; r < actions.size(); ++r) {
    env.step_world(actions[r]);
    record(static_cast<int>(r + 1));
  }
  return trace;
}

std::string mpe_entity_name(int entity, int num_predators, int num_agents) {
  if (entity < num_predators) return "adversary_" + std::to_string(entity);
  if (entity < num_agents) return "agent_" + std::to_string(entity - num_predators);
  return "landmark_" + std::to_string(entity - num_agents);
}

std::string format_mpe_trace_csv(const MpeTrace& trace) {
  const int num_agents = trace.num_predators + trace.num_prey;
  std::string out = "step,entity,x,y,vx,vy,reward\n";
  for (const MpeTraceRow& r : trace.rows) {
    out += std::to_string(r.step);
    out += ',';
    out += mpe_entity_name(r.entity, trace.num_predators, num_agents);
    for (double v : {r.pos.x, r.pos.y, r.vel.x, r.vel.y, r.reward}) {
      out += ',';
      out += format_double(v);
    }
    out += '\n';
  }
  return out;
}

std::string replay_mpe_csv(std::string_view state_json, std::string_view actions_csv, int num_prey,
                           std::string_view state_source, std::string_view actions_source) {
  const MpeStartState start = parse_mpe_state_json(state_json, state_source);
  const int num_agents = static_cast<int>(start.agent_pos.size());
  // Before the actions are read, so a wrong --prey is reported as such, not as a bad row.
  check_num_prey(num_agents, num_prey, state_source);
  const auto actions = parse_mpe_actions_csv(actions_csv, num_agents, actions_source);
  return format_mpe_trace_csv(replay_mpe(start, actions, num_prey, state_source, actions_source));
}

void replay_mpe_to_csv(const std::filesystem::path& state_json,
                       const std::filesystem::path& actions_csv,
                       const std::filesystem::path& out_csv, int num_prey) {
  const std::string state_text = read_file(state_json);
  const std::string actions_text = read_file(actions_csv);
  const std::string trace =
      replay_mpe_csv(state_text, actions_text, num_prey, state_json.string(), actions_csv.string());
  std::ofstream out(out_csv, std::ios::binary | std::ios::trunc);
  if (!out) fail(out_csv.string(), "cannot open file for writing");
  out << trace;
  out.flush();
  if (!out) fail(out_csv.string(), "write error");
}

}  // namespace spd::envs
