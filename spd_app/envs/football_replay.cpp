#include "envs/football_replay.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "envs/actions_csv.hpp"
#include "envs/football_env.hpp"

namespace spd::envs {

namespace {

[[noreturn]] void fail(std::string_view source, int line, const std::string& what) {
  std::string m(source);
  m.append(":").append(std::to_string(line)).append(": ").append(what);
  throw std::runtime_error(m);
}

void append_num(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  s.append(buf);
}

}  // namespace

std::vector<std::array<int, 3>> parse_football_actions_csv(std::string_view text, std::string_view source) {
  // std::isspace's blanks in the C locale.
  const ActionsCsv csv = parse_actions_csv(text, 3, kFootballActions, " \t\n\v\f\r");
  const ActionsCsvError& e = csv.error;
  const int line_no = static_cast<int>(e.line);
  std::string m;
  switch (e.problem) {
    case ActionsCsvProblem::None: break;
    case ActionsCsvProblem::HeaderWidth:
      m = "header has ";
      m.append(std::to_string(e.fields)).append(" names, expected 3 (one per agent)");
      fail(source, line_no, m);
    case ActionsCsvProblem::RowWidth:
      m = "expected 3 actions, got ";
      m.append(std::to_string(e.fields));
      fail(source, line_no, m);
    case ActionsCsvProblem::NotInteger:
      m = "field ";
      m.append(std::to_string(e.column + 1)).append(" '").append(e.field).append("' is not an integer");
      fail(source, line_no, m);
    case ActionsCsvProblem::OutOfRange:
      m = "action ";
      m.append(std::to_string(e.value)).append(" of agent ").append(std::to_string(e.column)).append(" is outside [0, 19)");
      fail(source, line_no, m);
  }
  std::vector<std::array<int, 3>> rows;
  rows.reserve(csv.rows.size());
  for (const std::vector<int>& r : csv.rows) rows.push_back({r[0], r[1], r[2]});
  return rows;
}

std::string replay_football_csv(std::string_view actions_csv, int map_style, std::uint64_t seed,
                                std::string_view source) {
  const auto actions = parse_football_actions_csv(actions_csv, source);
  FootballConfig cfg;
  cfg.map_style = map_style;
  if (std::string why; !cfg.is_valid(&why)) throw std::runtime_error(why);
  FootballEnv env(cfg, seed);
  std::string out = "step,reward,done,end,ball_owned_team,game_mode,ball_x,ball_y,ball_z";
  for (int j = 0; j < 4; ++j) {
    out.append(",left").append(std::to_string(j)).append("_x,left").append(std::to_string(j)).append("_y");
  }
  for (int j = 0; j < 2; ++j) {
    out.append(",right").append(std::to_string(j)).append("_x,right").append(std::to_string(j)).append("_y");
  }
  out.push_back('\n');
  const auto row = [&](int step, double reward) {
    out.append(std::to_string(step)).push_back(',');
    append_num(out, reward);
    out.append(env.done() ? ",1," : ",0,").append(football_end_name(env.end_reason())).push_back(',');
    out.append(std::to_string(env.ball_owned_team())).push_back(',');
    out.append(std::to_string(env.game_mode()));
    for (double v : env.ball_obs()) {
      out.push_back(',');
      append_num(out, v);
    }
    for (int j = 0; j < football::kNumPlayers; ++j) {
      for (double v : env.player_obs(j)) {
        out.push_back(',');
        append_num(out, v);
      }
    }
    out.push_back('\n');
  };
  row(0, 0.0);
  for (std::size_t t = 0; t < actions.size(); ++t) {
    if (env.done()) {
      std::string m = std::string(source);
      m.append(": the episode ended (").append(football_end_name(env.end_reason())).append(") after step ");
      m.append(std::to_string(t)).append(" but ").append(std::to_string(actions.size() - t));
      m.append(" action row(s) follow");
      throw std::runtime_error(m);
    }
    const StepResult r = env.step(actions[t]);
    row(static_cast<int>(t) + 1, r.reward);
  }
  return out;
}

void replay_football_to_csv(const std::filesystem::path& actions_csv, const std::filesystem::path& out_csv,
                            int map_style, std::uint64_t seed) {
  std::ifstream in(actions_csv, std::ios::binary);
  if (!in) throw std::runtime_error(actions_csv.string() + ": cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string trace = replay_football_csv(text.str(), map_style, seed, actions_csv.string());
  std::ofstream out(out_csv, std::ios::binary);
  if (!out) throw std::runtime_error(out_csv.string() + ": cannot open for writing");
  out << trace;
  if (!out) throw std::runtime_error(out_csv.string() + ": write failed");
}

}  // namespace spd::envs
