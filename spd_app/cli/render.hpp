#pragma once
// Drawings of skills: the trajectories of a skill's greedy episodes in the MPE arena as SVG
// (predators, prey and landmarks at their sizes, one colour per agent, earlier positions
// fainter), one skill per figure or all skills of a run on a grid, and the `render` command.
// The arena is unbounded, so the view is fitted to the data (a square with a margin).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "envs/mpe_config.hpp"
#include "envs/mpe_world.hpp"
#include "url/evaluate.hpp"

namespace spd::cli {

enum class EntityKind { Predator, Prey, Landmark };

struct EntityTrack {
  EntityKind kind = EntityKind::Predator;
  int index = 0;      // among the entities of its kind
  double size = 0.0;  // radius in world units
  std::vector<envs::Vec2> positions;  // one per recorded state, oldest first
};
// Every entity of one episode, in world order (predators, prey, landmarks).
struct EpisodeTrack {
  std::vector<EntityTrack> entities;
};

// `episodes` greedy episodes of `skill`, recording each entity's position in every state from
// the start state to the state after the last step. The environment is seeded once with seed,
// so episode e starts where episode e of `spd_app evaluate --seed seed` starts.
std::vector<EpisodeTrack> record_skill_episodes(const envs::MpeTagConfig& mpe, const url::SkillPolicies& policies,
                                                int skill, int episodes, std::uint64_t seed);

// A standalone SVG: one panel with all episodes overlaid (one <polyline> per agent per episode,
// a disc per recorded position, fading from the start, the last one outlined), a legend.
std::string render_skill_svg(const std::vector<EpisodeTrack>& episodes, const std::string& title);
// A standalone SVG with one titled panel per skill (a <g class="panel"> each), all on the same
// view so that panels compare, and one legend.
std::string render_skill_grid_svg(const std::vector<std::vector<EpisodeTrack>>& skills,
                                  const std::vector<std::string>& panel_titles, const std::string& title);

// ---- the render command (render_command.cpp) -------------------------------------------------

struct RenderRequest {
  std::filesystem::path run;
  std::optional<int> skill;  // exactly one of skill and grid
  bool grid = false;
  int episodes = 3;
  std::optional<std::uint64_t> seed;  // default: the run's run.seed
  std::filesystem::path out;          // default: <run name>_skill_<K>.svg or <run name>_skills.svg
  bool force = false;                 // replace an existing output file
};
// Throws UsageError for a bad request, a missing run or models, or an existing output file.
int run_render(const RenderRequest& request);

}  // namespace spd::cli
