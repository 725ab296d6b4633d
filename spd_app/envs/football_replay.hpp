#pragma once
// Replay of the football environment from a map style's start state (drawn with a seed, as
// FootballEnv(config, seed) does) and a list of actions, the core of `spd_app replay --env
// football`. Formats (docs/football.md, "Replay"):
//   ACTIONS.csv  one row per step, 3 integer actions 0-18 (agents 0, 1, 2 = left players 1, 2,
//                3), comma-separated; blank lines are skipped; the first line may be a header of
//                3 names (fields starting with a letter or '_'). The episode must not end before
//                the last row.
//   TRACE.csv    header `step,reward,done,end,ball_owned_team,game_mode,ball_x,ball_y,ball_z,
//                left0_x,left0_y,...,left3_y,right0_x,right0_y,right1_x,right1_y`, then one row
//                per step, step 0 the start state; positions in observation units (x / 54.4,
//                -y / 83.6, z in metres) as %.9g; end is football_end_name() of the episode's end
//                ("none" while running).
// Every error is a std::runtime_error whose message names the file, the line and the problem.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace spd::envs {

std::vector<std::array<int, 3>> parse_football_actions_csv(std::string_view text,
                                                           std::string_view source = "ACTIONS.csv");
// Actions text -> TRACE.csv text, with FootballConfig{map_style} and the seed.
std::string replay_football_csv(std::string_view actions_csv, int map_style, std::uint64_t seed,
                                std::string_view source = "ACTIONS.csv");
// The whole command: reads actions_csv, writes out_csv.
void replay_football_to_csv(const std::filesystem::path& actions_csv,
                            const std::filesystem::path& out_csv, int map_style,
                            std::uint64_t seed);

}  // namespace spd::envs
