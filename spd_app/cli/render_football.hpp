#pragma once
// Drawings of football skills (the paper's Fig. 4): the trajectories of a skill's greedy episodes
// on the pitch as SVG, drawn in metres so that distances look as they are (GRF's observation
// frame is anisotropic: 54.4 m per x unit, 83.6 m per y unit). Our three controlled players in
// the agent colours, our keeper, the opponents' keeper and centre-back, and the ball; earlier
// positions fainter. One skill per figure, or all skills of a run on a grid.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "envs/football_config.hpp"
#include "url/evaluate.hpp"

namespace spd::cli {

struct PitchPoint {
  double x = 0.0, y = 0.0;  // GRF observation units: x in [-1, 1] (we attack +x), y in [-0.42, 0.42]
};

// One greedy episode: every player (match order: our keeper, players 1-3, their keeper, their
// centre-back) and the ball, in every state from the start to the state after the last step.
struct FootballTrack {
  std::array<std::vector<PitchPoint>, 6> players;
  std::vector<PitchPoint> ball;
  std::string end;  // why it ended (docs/football.md)
};

// The environment is seeded once with seed, so episode e starts where it does in evaluate.
std::vector<FootballTrack> record_football_episodes(const envs::FootballConfig& football,
                                                    const url::SkillPolicies& policies, int skill, int episodes,
                                                    std::uint64_t seed);

std::string render_football_svg(const std::vector<FootballTrack>& episodes, const std::string& title);
std::string render_football_grid_svg(const std::vector<std::vector<FootballTrack>>& skills,
                                     const std::vector<std::string>& panel_titles, const std::string& title);

}  // namespace spd::cli
