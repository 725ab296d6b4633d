// Skill drawings: a well-formed SVG with one trail per agent per episode, discs fading with
// time, a view that holds the data wherever it lies, one titled panel per skill on the grid,
// the recording of greedy episodes, and the render command's output and refusals.
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"
#include "xml_check.hpp"
#include "cli/config.hpp"
#include "cli/evaluate_command.hpp"
#include "cli/render.hpp"
#include "envs/mpe_tag.hpp"
#include "nn/optim.hpp"
#include "url/model_files.hpp"

namespace fs = std::filesystem;
using namespace spd::cli;

using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {

// Every number pair of every polyline's points="x,y ...".
std::vector<std::pair<double, double>> polyline_points(const std::string& svg) {
  std::vector<std::pair<double, double>> out;
  for (auto at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) {
    const auto b = svg.find("points=\"", at) + 8, e = svg.find('"', b);
    std::istringstream in(svg.substr(b, e - b));
    double x = 0, y = 0;
    char comma = 0;
    while (in >> x >> comma >> y) out.emplace_back(x, y);
  }
  return out;
}

// The fill-opacity of each fading disc of `colour`, in drawing order (the final discs and the
// legend's swatches have no fill-opacity).
std::vector<double> fading_opacities(const std::string& svg, const std::string& colour) {
  std::vector<double> out;
  const std::string key = "fill=\"" + colour + "\" fill-opacity=\"";
  for (auto at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1))
    out.push_back(std::stod(svg.substr(at + key.size())));
  return out;
}

// An episode of 3 predators, 1 prey and 1 landmark over `steps` states around (cx, cy).
EpisodeTrack synthetic_episode(int steps, double cx, double cy, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 0.1);
  EpisodeTrack e;
  for (int i = 0; i < 5; ++i) {
    EntityTrack t;
    t.kind = i < 3 ? EntityKind::Predator : i == 3 ? EntityKind::Prey : EntityKind::Landmark;
    t.index = i < 3 ? i : 0;
    t.size = i < 3 ? 0.075 : i == 3 ? 0.05 : 0.2;
    spd::envs::Vec2 p{cx + 0.3 * i, cy - 0.2 * i};
    for (int s = 0; s < steps; ++s) {
      t.positions.push_back(p);
      if (t.kind != EntityKind::Landmark) p = {p.x + step(rng), p.y + step(rng)};
    }
    e.entities.push_back(std::move(t));
  }
  return e;
}

// config.toml and models/ of randomly initialised agents (the pretraining contract's format).
AppConfig write_random_run(const fs::path& dir, int skills) {
  std::vector<Assignment> a;
  for (const char* o : {"env.preset=spd", "qmix.rnn_hidden_dim=8", "run.seed=3"}) a.push_back(parse_override(o));
  a.push_back(parse_override("url.skills=" + std::to_string(skills)));
  const AppConfig config = resolve_config(a);
  fs::create_directories(dir / "models");
  std::ofstream(dir / "config.toml") << dump_toml(config);
  const auto spec = spd::envs::make_mpe_tag(config.mpe, 0)->spec();
  const auto layout = spd::marl::agent_input_layout(spec, config.qmix);
  for (int z = 0; z < skills; ++z) {
    spd::marl::RnnAgent agent(layout.size(), config.qmix.rnn_hidden_dim, spec.n_actions);
    std::mt19937_64 rng(static_cast<std::uint64_t>(z) + 1);
    agent.reset_parameters(rng);
    std::ofstream out(spd::url::model_files::skill(dir, z), std::ios::binary);
    spd::nn::save_parameters(out, agent.parameters());
  }
  return config;
}

}  // namespace

TEST_CASE("cli: a skill's SVG has one trail per agent per episode and discs fading with time") {
  const std::vector<EpisodeTrack> episodes{synthetic_episode(6, 0, 0, 1), synthetic_episode(6, 0.5, -0.5, 2)};
  const std::string svg = render_skill_svg(episodes, "run <a> & skill 3");
  CHECK(well_formed(svg));
  CHECK(svg.find("run &lt;a&gt; &amp; skill 3") != std::string::npos);
  CHECK(occurrences(svg, "<polyline") == 2 * 4);
  for (int e = 0; e < 2; ++e)
    for (int agent = 0; agent < 4; ++agent)
      CHECK(occurrences(svg, "data-episode=\"" + std::to_string(e) + "\" data-agent=\"" + std::to_string(agent) + "\"") == 1);
  // Per agent and episode: 5 fading discs and the outlined last one; a disc per landmark.
  CHECK(occurrences(svg, "<circle class=\"final\"") == 2 * 4);
  CHECK(occurrences(svg, "<circle class=\"landmark\"") == 2);
  CHECK(occurrences(svg, "<circle") == 2 * 4 * 6 + 2 + 5);  // + the legend's 5 swatches
  const std::vector<double> alpha = fading_opacities(svg, "#1f77b4");  // predator 0
  REQUIRE(alpha.size() == 2 * 5);
  for (std::size_t i = 1; i < 5; ++i) CHECK(alpha[i] > alpha[i - 1]);
  CHECK(alpha[0] < 0.1);
  // Four different agent colours.
  for (const char* c : {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"}) CHECK(svg.find(std::string("stroke=\"") + c) != std::string::npos);
  CHECK(svg.find(">predator 0<") != std::string::npos);
  CHECK(svg.find(">prey 0<") != std::string::npos);
  CHECK(svg.find(">landmark<") != std::string::npos);
}

TEST_CASE("cli: the view fits the data wherever it lies, equally scaled") {
  for (const double centre : {0.0, 250.0, -40.0}) {
    CAPTURE(centre);
    const std::vector<EpisodeTrack> episodes{synthetic_episode(20, centre, -centre, 3)};
    const std::string svg = render_skill_svg(episodes, "");
    const auto points = polyline_points(svg);
    REQUIRE(points.size() == 4 * 20);
    double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
    for (const auto& [x, y] : points) {
      xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
    // Inside the 520-wide panel at (48, 20), and spread over a good part of it.
    CHECK(xmin > 48);
    CHECK(xmax < 48 + 520);
    CHECK(ymin > 20);
    CHECK(ymax < 20 + 520);
    CHECK(std::max(xmax - xmin, ymax - ymin) > 200);
  }
}

TEST_CASE("cli: the grid has one titled panel per skill") {
  std::vector<std::vector<EpisodeTrack>> skills;
  std::vector<std::string> titles;
  for (int z = 0; z < 7; ++z) {
    skills.push_back({synthetic_episode(4, z, 0, 10 + z), synthetic_episode(4, -z, 1, 20 + z)});
    titles.push_back("skill " + std::to_string(z));
  }
  const std::string svg = render_skill_grid_svg(skills, titles, "run: 7 skills");
  CHECK(well_formed(svg));
  CHECK(occurrences(svg, "<g class=\"panel\"") == 7);
  for (int z = 0; z < 7; ++z) {
    CHECK(svg.find("data-skill=\"" + std::to_string(z) + "\"") != std::string::npos);
    CHECK(svg.find(">skill " + std::to_string(z) + "</text>") != std::string::npos);
  }
  CHECK(occurrences(svg, "<polyline") == 7 * 2 * 4);
  CHECK(svg.find(">run: 7 skills</text>") != std::string::npos);
  CHECK_THROWS_AS(render_skill_grid_svg(skills, {"one title"}, ""), std::invalid_argument);
}

TEST_CASE("cli: greedy episodes are recorded state by state for every entity") {
  TempDir tmp;
  const AppConfig config = write_random_run(tmp.path, 2);
  const TrainedRun run = load_trained_run(tmp.path);
  const auto tracks = record_skill_episodes(config.mpe, run.policies, 1, 2, 9);
  REQUIRE(tracks.size() == 2);
  for (const EpisodeTrack& e : tracks) {
    REQUIRE(e.entities.size() == 5);  // spd preset: 3 predators, 1 prey, 1 landmark
    CHECK(e.entities[0].kind == EntityKind::Predator);
    CHECK(e.entities[3].kind == EntityKind::Prey);
    CHECK(e.entities[4].kind == EntityKind::Landmark);
    CHECK(e.entities[0].size == spd::envs::tag::kPredatorSize);
    CHECK(e.entities[3].size == spd::envs::tag::kPreySize);
    CHECK(e.entities[4].size == spd::envs::tag::kLandmarkSize);
    for (const EntityTrack& t : e.entities) CHECK(t.positions.size() == std::size_t(config.mpe.episode_limit) + 1);
    CHECK(e.entities[4].positions.front() == e.entities[4].positions.back());
  }
  bool moved = false;
  for (const EpisodeTrack& e : tracks)
    for (int i = 0; i < 4; ++i) moved = moved || !(e.entities[i].positions.front() == e.entities[i].positions.back());
  CHECK(moved);
  CHECK(!(tracks[0].entities[0].positions.front() == tracks[1].entities[0].positions.front()));
  // Reproducible from the seed; episode e starts where evaluate's episode e of that seed starts.
  const auto again = record_skill_episodes(config.mpe, run.policies, 1, 2, 9);
  CHECK(again[1].entities[2].positions == tracks[1].entities[2].positions);
  const auto samples = spd::url::collect_greedy_samples(run.policies, config.mpe, 2, 9, 1);
  const auto& skill1 = samples.skills[1].positions;
  const std::size_t second = static_cast<std::size_t>(samples.skills[1].episode_begin[1]) * 8;
  CHECK(skill1[second] == static_cast<float>(tracks[1].entities[0].positions[0].x));
  CHECK(skill1[second + 7] == static_cast<float>(tracks[1].entities[3].positions[0].y));
  CHECK_THROWS_AS(record_skill_episodes(config.mpe, run.policies, 2, 1, 9), std::invalid_argument);
}

TEST_CASE("cli: spd_app render writes a skill or the grid, and refuses bad requests") {
  TempDir tmp;
  write_random_run(tmp.path / "run", 3);
  const std::string run = (tmp.path / "run").string();
  const fs::path one = tmp.path / "figs" / "one.svg", grid = tmp.path / "figs" / "grid.svg";
  std::string err;
  CHECK(run_exe("render " + run + " --skill 2 --episodes 2 --out " + one.string(), &err) == 0);
  const std::string svg = slurp(one);
  CHECK(well_formed(svg));
  CHECK(occurrences(svg, "<polyline") == 2 * 4);
  CHECK(svg.find("run: skill 2 (spd, 2 greedy episodes, seed 3)") != std::string::npos);
  CHECK(run_exe("render " + run + " --grid --episodes 1 --out " + grid.string(), &err) == 0);
  const std::string g = slurp(grid);
  CHECK(occurrences(g, "<g class=\"panel\"") == 3);
  CHECK(occurrences(g, "<polyline") == 3 * 1 * 4);

  CHECK(run_exe("render " + run + " --skill 2 --out " + one.string(), &err) == 2);
  CHECK(err.find("exists; use --force") != std::string::npos);
  CHECK(run_exe("render " + run + " --skill 2 --force --out " + one.string(), &err) == 0);
  CHECK(run_exe("render " + run, &err) == 2);
  CHECK(err == "spd_app: error: render: give exactly one of --skill K and --grid\n");
  CHECK(run_exe("render " + run + " --skill 1 --grid", &err) == 2);
  CHECK(run_exe("render " + run + " --skill 3 --out " + (tmp.path / "x.svg").string(), &err) == 2);
  CHECK(err == "spd_app: error: --skill 3: the run has skills 0 to 2\n");
  CHECK(run_exe("render " + run + " --skill 0 --out " + (tmp.path / "x.png").string(), &err) == 2);
  CHECK(err.find("must name a .svg file") != std::string::npos);
  CHECK(run_exe("render " + (tmp.path / "nothing").string() + " --skill 0 --out " + (tmp.path / "y.svg").string(),
                &err) == 2);
  CHECK(err.find("no such directory") != std::string::npos);
}
