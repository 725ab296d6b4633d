#pragma once
// Configuration of the football environment: GRF's academy_3_vs_1_with_keeper as wrapped by SPD
// (docs/reference-code.md, "Football wrapper"), with SPD's "map styles" selecting the court, the
// random start box and whether a possession change ends the episode. Plain data; is_valid() / validate() name
// the first invalid field. See docs/football.md.
#include <string>

#include "common/validity.hpp"

namespace spd::envs {

struct FootballConfig : Validated<FootballConfig> {
  int map_style = 6;             // SPD's map_style 0-7 (the yaml default 6: full court, random, pc ok)
  int episode_limit = 150;       // SPD/CDS wrapper time limit in env steps (100 ms each)
  int game_duration = 400;       // GRF scenario game_duration (engine steps; 401 agent steps at most)
  double right_difficulty = 0.6; // GRF default right_team_difficulty (the built-in opponents)
  double left_difficulty = 1.0;  // GRF default left_team_difficulty (our keeper's AI, our stats)
  double win_reward = 100.0;     // reward of a step where the left team scores (map_style 7: x0.1)
  double end_reward = -1.0;      // reward of any other terminal step (SPD: -int(done))

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

// What a map style selects (SPD's wrapper -> scenario_cfg; docs/football.md, "Map styles").
struct FootballScenario {
  bool full_court = false;              // CMs at (0.2,0), (-0.5,+-0.2) and the ball at the centre
  double random_init = 0.0;             // r: each CM gets x += U(-r,r), y += U(-0.42r,0.42r)
  bool end_on_possession_change = true; // GRF end_episode_on_possession_change (= not pc_ok)
  bool half_court_rule = true;          // end when the ball or a field player has x < 0
  double win_reward_scale = 1.0;        // map_style 7 pays a tenth of the win reward
};

// Throws std::invalid_argument for a style outside 0-7.
FootballScenario football_scenario(int map_style);

// Presets: SPD's pretraining default (map_style 6) and the README downstream example (0).
FootballConfig football_pretrain_preset();
FootballConfig football_downstream_preset();

}  // namespace spd::envs
