#include "envs/football_replay.hpp"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "envs/football_env.hpp"

namespace spd::envs {

namespace {

[[noreturn]] void fail(std::string_view source, int line, const std::string& what) {
  std::string m(source);
  m.append(":").append(std::to_string(line)).append(": ").append(what);
  throw std::runtime_error(m);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

bool is_name(std::string_view f) {
  return !f.empty() && (std::isalpha(static_cast<unsigned char>(f.front())) || f.front() == '_');
}

void append_num(std::string& s, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  s.append(buf);
}

}  // namespace

std::vector<std::array<int, 3>> parse_football_actions_csv(std::string_view text, std::string_view source) {
  std::vector<std::array<int, 3>> rows;
  int line_no = 0;
  bool first = true;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    line = trim(line);
    if (line.empty()) continue;
    const auto fields = split(line);
    if (first) {
      first = false;
      bool names = true;
      for (auto f : fields) names = names && is_name(f);
      if (names) {
        if (fields.size() != 3) {
          std::string m = "header has ";
          m.append(std::to_string(fields.size())).append(" names, expected 3 (one per agent)");
          fail(source, line_no, m);
        }
        continue;
      }
    }
    if (fields.size() != 3) {
      std::string m = "expected 3 actions, got ";
      m.append(std::to_string(fields.size()));
      fail(source, line_no, m);
    }
    std::array<int, 3> row{};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string_view f = fields[k];
      int v = 0;
      const auto res = std::from_chars(f.data(), f.data() + f.size(), v);
      if (res.ec != std::errc() || res.ptr != f.data() + f.size()) {
        std::string m = "field ";
        m.append(std::to_string(k + 1)).append(" '").append(f).append("' is not an integer");
        fail(source, line_no, m);
      }
      if (v < 0 || v >= kFootballActions) {
        std::string m = "action ";
        m.append(std::to_string(v)).append(" of agent ").append(std::to_string(k)).append(" is outside [0, 19)");
        fail(source, line_no, m);
      }
      row[k] = v;
    }
    rows.push_back(row);
  }
  return rows;
}

std::string replay_football_csv(std::string_view actions_csv, int map_style, std::uint64_t seed,
                                std::string_view source) {
  const auto actions = parse_football_actions_csv(actions_csv, source);
  FootballConfig cfg;
  cfg.map_style = map_style;
  {
    const std::string why = cfg.validate();
    if (!why.empty()) throw std::runtime_error(why);
  }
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
