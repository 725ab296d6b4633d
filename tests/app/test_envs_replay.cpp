// Replay of the MPE world from STATE.json + ACTIONS.csv to TRACE.csv (docs/mpe.md, "Replay").
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/mpe_tag.hpp"
#include "envs/replay.hpp"

using namespace spd::envs;

namespace {

// docs/mpe.md, "Golden trajectory".
const char* kGoldenState = R"({
  "agents": [
    {"pos": [0.0, 0.0], "vel": [0.0, 0.0]},
    {"pos": [0.1, 0.0], "vel": [0.0, 0.0]},
    {"pos": [-0.3, -0.1], "vel": [0.0, 0.0]},
    {"pos": [0.05, 0.1], "vel": [0.0, 0.0]}
  ],
  "landmarks": [{"pos": [0.5, -0.5]}, {"pos": [-0.3, -0.3]}]
})";
const char* kGoldenActionsCsv = "adversary_0,adversary_1,adversary_2,agent_0\n2,1,4,3\n2,1,4,3\n2,1,4,3\n";

struct CsvRow {
  int step = 0;
  std::string entity;
  double v[5] = {0, 0, 0, 0, 0};  // x, y, vx, vy, reward
};

std::vector<CsvRow> parse_trace(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    CsvRow r;
    std::istringstream ls(line);
    std::string field;
    std::getline(ls, field, ',');
    r.step = std::stoi(field);
    std::getline(ls, r.entity, ',');
    for (double& v : r.v) {
      REQUIRE(std::getline(ls, field, ','));
      v = std::strtod(field.c_str(), nullptr);
    }
    CHECK_FALSE(std::getline(ls, field, ','));
    rows.push_back(r);
  }
  return rows;
}

std::string error_of(const std::string& state, const std::string& actions, int prey = 1) {
  try {
    (void)replay_mpe_csv(state, actions, prey);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no error>";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("envs: replay reproduces the golden trajectory through the string API") {
  const std::string csv = replay_mpe_csv(kGoldenState, kGoldenActionsCsv, 1);
  std::string header;
  const std::vector<CsvRow> rows = parse_trace(csv, &header);
  CHECK(header == "step,entity,x,y,vx,vy,reward");
  REQUIRE(rows.size() == 4 * 6);
  const char* names[] = {"adversary_0", "adversary_1", "adversary_2", "agent_0", "landmark_0",
                         "landmark_1"};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(rows[k].step == static_cast<int>(k / 6));
    CHECK(rows[k].entity == names[k % 6]);
  }
  // Step 0 is the start state with reward 0.
  CHECK(rows[1].v[0] == 0.1);
  CHECK(rows[2].v[1] == -0.1);
  for (std::size_t k = 0; k < 6; ++k) CHECK(rows[k].v[4] == 0.0);

  const double adv0[3][4] = {
      {-0.025901700268, -0.011803400536, -0.259017002679, -0.118034005359},
      {-0.017426691030, -0.023102394237, 0.084750092383, -0.112989937008},
      {-0.022649089103, -0.054825735853, -0.052223980732, -0.317233416168}};
  const double good[3][4] = {{0.05, 0.083606801072, 0, -0.163931989283},
                             {0.05, 0.036204788473, 0, -0.474020125984},
                             {0.05, 0.007151471707, 0, -0.290533167665}};
  for (int t = 1; t <= 3; ++t) {
    const CsvRow* s = &rows[static_cast<std::size_t>(6 * t)];
    const auto* a = adv0[t - 1];
    const auto* g = good[t - 1];
    for (int k = 0; k < 4; ++k) {
      INFO("t=" << t << " k=" << k);
      CHECK(std::abs(s[0].v[k] - a[k]) <= 1e-9);
      CHECK(std::abs(s[3].v[k] - g[k]) <= 1e-9);
    }
    CHECK(std::abs(s[1].v[0] - (0.1 - a[0])) <= 1e-9);  // adv1 mirrors adv0 about x = 0.05
    CHECK(std::abs(s[1].v[2] + a[2]) <= 1e-9);
    CHECK(std::abs(s[2].v[1] - (-0.1 + 0.1 * t)) <= 1e-9);  // adv2 at full speed 1.0 in +y
    for (int i = 0; i < 3; ++i) CHECK(s[i].v[4] == 20.0);
    CHECK(s[3].v[4] == -20.0);
    CHECK(s[4].v[0] == 0.5);  // landmarks fixed, at rest, reward 0
    CHECK(s[4].v[2] == 0.0);
    CHECK(s[5].v[1] == -0.3);
    CHECK(s[5].v[4] == 0.0);
  }

  // %.17g round-trips: the trace holds exactly the env's doubles.
  MpeTagEnv env(simple_tag_v2_preset(), 0);
  const MpeStartState start = parse_mpe_state_json(kGoldenState);
  env.reset_to(start.agent_pos, start.agent_vel, start.landmark_pos);
  const std::array<int, 4> acts = {2, 1, 4, 3};
  for (int t = 1; t <= 3; ++t) {
    env.step_world(acts);
    for (int e = 0; e < 4; ++e) {
      const CsvRow& r = rows[static_cast<std::size_t>(6 * t + e)];
      CHECK(r.v[0] == env.world().pos(e).x);
      CHECK(r.v[1] == env.world().pos(e).y);
      CHECK(r.v[2] == env.world().vel(e).x);
      CHECK(r.v[3] == env.world().vel(e).y);
    }
  }
}

TEST_CASE("envs: replay structured API, prey count and entity names") {
  const MpeStartState start = parse_mpe_state_json(kGoldenState);
  CHECK(start.agent_pos.size() == 4);
  CHECK(start.landmark_pos.size() == 2);
  const auto actions = parse_mpe_actions_csv("2,1,4,3\n4,4,4,4\n", 4);
  const MpeTrace trace = replay_mpe(start, actions, 2);
  CHECK(trace.num_predators == 2);
  CHECK(trace.num_prey == 2);
  CHECK(trace.rows.size() == 3 * 6);
  CHECK(mpe_entity_name(1, 2, 4) == "adversary_1");
  CHECK(mpe_entity_name(2, 2, 4) == "agent_0");
  CHECK(mpe_entity_name(3, 2, 4) == "agent_1");
  CHECK(mpe_entity_name(5, 2, 4) == "landmark_1");
  const std::string csv = format_mpe_trace_csv(trace);
  CHECK(contains(csv, "\n1,agent_1,"));
  CHECK_FALSE(contains(csv, "adversary_2"));
  // Every predator's reward is 10 per (predator, prey) pair within 0.075 + 0.05, prey being
  // agents 2 and 3 now; recounted here from the traced positions.
  int catches_seen = 0;
  for (int t = 1; t <= 2; ++t) {
    const MpeTraceRow* row = &trace.rows[static_cast<std::size_t>(6 * t)];
    int pairs = 0;
    for (int a = 0; a < 2; ++a) {
      for (int g = 2; g < 4; ++g) {
        pairs += std::hypot(row[a].pos.x - row[g].pos.x, row[a].pos.y - row[g].pos.y) < 0.125;
      }
    }
    catches_seen += pairs;
    CHECK(row[0].reward == 10.0 * pairs);
    CHECK(row[1].reward == 10.0 * pairs);
    CHECK(row[2].reward <= 0.0);
    CHECK(row[3].reward <= 0.0);
  }
  CHECK(catches_seen > 0);
}

TEST_CASE("envs: replay file API writes the same trace") {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("spd_envs_replay_" + std::to_string(std::rand()));
  std::filesystem::create_directories(dir);
  const auto state = dir / "state.json";
  const auto actions = dir / "actions.csv";
  const auto out = dir / "trace.csv";
  std::ofstream(state) << kGoldenState;
  std::ofstream(actions) << kGoldenActionsCsv;
  replay_mpe_to_csv(state, actions, out, 1);
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == replay_mpe_csv(kGoldenState, kGoldenActionsCsv, 1));

  try {
    replay_mpe_to_csv(dir / "missing.json", actions, out, 1);
    FAIL("a missing file was accepted");
  } catch (const std::runtime_error& e) {
    CHECK(contains(e.what(), "missing.json"));
    CHECK(contains(e.what(), "cannot open"));
  }
  std::ofstream(actions) << "2,1,4,3\n2,1,9,3\n";
  try {
    replay_mpe_to_csv(state, actions, out, 1);
    FAIL("a bad action was accepted");
  } catch (const std::runtime_error& e) {
    CHECK(contains(e.what(), actions.string()));
    CHECK(contains(e.what(), "line 2"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("envs: replay actions CSV accepts blank lines, CRLF and no header") {
  const auto rows = parse_mpe_actions_csv("\r\n1, 2 ,3,4\r\n\n  \n0,0,0,0", 4);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0] == std::vector<int>{1, 2, 3, 4});
  CHECK(rows[1] == std::vector<int>{0, 0, 0, 0});
  CHECK(parse_mpe_actions_csv("", 4).empty());
  CHECK(parse_mpe_actions_csv("a,b,c,d\n", 4).empty());
  // No actions: the trace is the start state alone.
  const std::string csv = replay_mpe_csv(kGoldenState, "", 1);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 6);
}

TEST_CASE("envs: replay bad input names the file, the place and the problem") {
  const std::string ok_actions = "2,1,4,3\n";
  std::string e;

  e = error_of(R"({"agents": [)", ok_actions);
  CHECK(contains(e, "STATE.json"));
  CHECK(contains(e, "line 1"));
  CHECK(contains(e, "invalid JSON"));
  e = error_of("{\n  \"agents\": [\n    {\"pos\": [0, 0],, }\n  ]\n}", ok_actions);
  CHECK(contains(e, "line 3"));
  CHECK(contains(e, "invalid JSON"));
  e = error_of(R"({"agents": [{"pos": [1e999, 0], "vel": [0, 0]}], "landmarks": []})", ok_actions);
  CHECK(contains(e, "STATE.json"));
  CHECK(contains(e, "invalid JSON"));
  e = error_of("[1, 2]", ok_actions);
  CHECK(contains(e, "top level"));
  e = error_of(R"({"agents": []})", ok_actions);
  CHECK(contains(e, "missing key 'landmarks'"));
  e = error_of(R"({"landmarks": []})", ok_actions);
  CHECK(contains(e, "missing key 'agents'"));
  e = error_of(R"({"agents": {}, "landmarks": []})", ok_actions);
  CHECK(contains(e, "agents: expected an array"));
  e = error_of(R"({"agents": [{"pos": [0, 0], "vel": [0, 0]}, {"pos": [0, 1]}], "landmarks": []})",
               ok_actions);
  CHECK(contains(e, "agents[1]: missing key 'vel'"));
  e = error_of(R"({"agents": [{"pos": [0, 0, 1], "vel": [0, 0]}], "landmarks": []})", ok_actions);
  CHECK(contains(e, "agents[0].pos: expected 2 numbers, got 3"));
  e = error_of(R"({"agents": [{"pos": [0, "a"], "vel": [0, 0]}], "landmarks": []})", ok_actions);
  CHECK(contains(e, "agents[0].pos[1]: expected a number, got string"));
  e = error_of(R"({"agents": [{"pos": [0, 0], "vel": [0, 0]}, 3], "landmarks": []})", ok_actions);
  CHECK(contains(e, "agents[1]: expected an object"));
  e = error_of(R"({"agents": [{"pos": [0, 0], "vel": [0, 0]}, {"pos": [0, 0], "vel": [0, 0]}],
                   "landmarks": [{"vel": [0, 0]}]})",
               "0,0\n");
  CHECK(contains(e, "landmarks[0]: missing key 'pos'"));
  e = error_of(R"({"agents": [{"pos": [0, 0], "vel": [0, 0]}], "landmarks": []})", "0\n");
  CHECK(contains(e, "at least 2 agents"));

  // ACTIONS.csv problems against the golden state: the input, and a part of its message.
  const struct { const char* actions; const char* message; } bad_actions[] = {
      {"2,1,4,3\n2,1,7,3\n", "ACTIONS.csv"},
      {"2,1,4,3\n2,1,7,3\n", "line 2 (step 2), column 3"},
      {"2,1,4,3\n2,1,7,3\n", "action 7 is outside 0..4"},
      {"2,1,4,3\n\n2,1,-1,3\n", "line 3 (step 2), column 3"},
      {"header_a,b,c,d\n2,1,4\n", "line 2 (step 1): expected 4 actions (one per agent), got 3"},
      {"2,1,4,3,0\n", "line 1 (step 1): expected 4 actions"},
      {"2,1,x,3\n", "column 3: 'x' is not an integer action"},
      {"2,1,2.5,3\n", "'2.5' is not an integer action"},
      {"2,,4,3\n", "column 2: '' is not an integer action"},
      {"a,b,c\n2,1,4,3\n", "line 1: the header names 3 columns"},
      // A header only as the first line.
      {"2,1,4,3\na,b,c,d\n", "line 2 (step 2), column 1: 'a' is not an integer action"},
  };
  for (const auto& c : bad_actions) {
    CAPTURE(c.actions);
    CHECK(contains(error_of(kGoldenState, c.actions), c.message));
  }

  e = error_of(kGoldenState, ok_actions, 4);
  CHECK(contains(e, "STATE.json"));
  CHECK(contains(e, "--prey 4"));
  e = error_of(kGoldenState, ok_actions, 0);
  CHECK(contains(e, "--prey 0"));

  // The structured API checks its rows too.
  const MpeStartState start = parse_mpe_state_json(kGoldenState);
  CHECK_THROWS_WITH_AS(replay_mpe(start, {{1, 2, 3}}, 1), doctest::Contains("step 1"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(replay_mpe(start, {{1, 2, 3, 4}, {1, 2, 3, 5}}, 1),
                       doctest::Contains("step 2, agent 3: action 5"), std::runtime_error);
}
