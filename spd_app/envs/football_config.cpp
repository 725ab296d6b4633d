#include "envs/football_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace spd::envs {

namespace {

std::string bad(const char* field, const char* rule, const std::string& got) {
  std::string m = "FootballConfig: ";
  m.append(field).append(" must be ").append(rule).append(" (got ").append(got).append(")");
  return m;
}

}  // namespace

std::string FootballConfig::first_problem() const {
  if (map_style < 0 || map_style > 7) return bad("map_style", "in 0..7", std::to_string(map_style));
  if (episode_limit < 1) return bad("episode_limit", ">= 1", std::to_string(episode_limit));
  if (game_duration < 1) return bad("game_duration", ">= 1", std::to_string(game_duration));
  // GRF accepts difficulties in [0, 1]; outside that the stat multiplier leaves its range.
  if (!(right_difficulty >= 0.0 && right_difficulty <= 1.0)) {
    return bad("right_difficulty", "in [0, 1]", std::to_string(right_difficulty));
  }
  if (!(left_difficulty >= 0.0 && left_difficulty <= 1.0)) {
    return bad("left_difficulty", "in [0, 1]", std::to_string(left_difficulty));
  }
  if (!std::isfinite(win_reward)) return bad("win_reward", "finite", std::to_string(win_reward));
  if (!std::isfinite(end_reward)) return bad("end_reward", "finite", std::to_string(end_reward));
  return {};
}

FootballScenario football_scenario(int map_style) {
  FootballScenario s;
  switch (map_style) {
    case 0: break;
    case 1: s.random_init = 0.05; break;
    case 2: s.random_init = 0.2; break;
    case 3: s.random_init = 0.05; s.end_on_possession_change = false; break;
    case 4: s.full_court = true; s.half_court_rule = false; break;
    case 5: s.full_court = true; s.half_court_rule = false; s.random_init = 0.05; break;
    case 6:
      s.full_court = true;
      s.half_court_rule = false;
      s.random_init = 0.05;
      s.end_on_possession_change = false;
      break;
    case 7: s.win_reward_scale = 0.1; break;
    default:
      throw std::invalid_argument(bad("map_style", "in 0..7", std::to_string(map_style)));
  }
  return s;
}

FootballConfig football_pretrain_preset() { return FootballConfig{}; }

FootballConfig football_downstream_preset() {
  FootballConfig c;
  c.map_style = 0;
  return c;
}

}  // namespace spd::envs
