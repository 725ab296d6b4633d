#include "cli/render.hpp"

#include "cli/svg_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "cli/plot.hpp"
#include "envs/mpe_tag.hpp"

namespace spd::cli {

namespace {

std::size_t usize(int v) { return static_cast<std::size_t>(v); }

constexpr const char* kLandmarkColour = "#8a8a8a";

// A square window on the world: [x0, x0 + span] x [y0, y0 + span].
struct View {
  double x0 = -1, y0 = -1, span = 2;
};

// The smallest square holding every disc (position +- size) of the episodes, plus a margin,
// centred on the data.
View fit_view(const std::vector<const std::vector<EpisodeTrack>*>& sets) {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const auto* episodes : sets)
    for (const EpisodeTrack& e : *episodes)
      for (const EntityTrack& t : e.entities)
        for (const envs::Vec2& p : t.positions) {
          if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
          xmin = std::min(xmin, p.x - t.size);
          xmax = std::max(xmax, p.x + t.size);
          ymin = std::min(ymin, p.y - t.size);
          ymax = std::max(ymax, p.y + t.size);
        }
  if (!(xmin <= xmax)) return View{};  // nothing recorded: the reset box of the agents
  const double span = std::max({xmax - xmin, ymax - ymin, 1e-6}) * 1.12;
  return View{(xmin + xmax - span) / 2, (ymin + ymax - span) / 2, span};
}

int agent_number(const EntityTrack& t, int predators) {
  return t.kind == EntityKind::Prey ? predators + t.index : t.index;
}

int count_predators(const std::vector<EpisodeTrack>& episodes) {
  int n = 0;
  if (!episodes.empty())
    for (const EntityTrack& t : episodes.front().entities) n += t.kind == EntityKind::Predator ? 1 : 0;
  return n;
}

// The palette of the learning curves: agent k has the colour run k has there.
std::string agent_colour(int agent) { return series_colour(usize(agent)); }

// One panel of side `size` at (left, top): frame, light grid with tick labels, landmarks, then
// each agent's trail, its fading discs and its final disc.
std::string draw_panel(const std::vector<EpisodeTrack>& episodes, const View& view, double left, double top,
                       double size, const std::string& title) {
  auto px = [&](double x) { return left + (x - view.x0) / view.span * size; };
  auto py = [&](double y) { return top + size - (y - view.y0) / view.span * size; };
  auto pr = [&](double r) { return r / view.span * size; };
  std::string s;
  if (!title.empty())
    s += "<text x=\"" + svg_num(left + size / 2) + "\" y=\"" + svg_num(top - 8) + "\" text-anchor=\"middle\" font-size=\"13\">" +
         xml_escape(title) + "</text>\n";
  s += "<rect x=\"" + svg_num(left) + "\" y=\"" + svg_num(top) + "\" width=\"" + svg_num(size) + "\" height=\"" + svg_num(size) +
       "\" fill=\"#fcfcfc\" stroke=\"none\"/>\n";
  const Ticks xt = nice_ticks(view.x0, view.x0 + view.span, 5), yt = nice_ticks(view.y0, view.y0 + view.span, 5);
  const double magnitude = std::max({std::abs(xt.lo), std::abs(xt.hi), std::abs(yt.lo), std::abs(yt.hi)});
  for (const double v : xt.values) {
    if (v < view.x0 || v > view.x0 + view.span) continue;
    s += "<line x1=\"" + svg_num(px(v)) + "\" y1=\"" + svg_num(top) + "\" x2=\"" + svg_num(px(v)) + "\" y2=\"" + svg_num(top + size) +
         "\" stroke=\"#e8e8e8\"/>\n";
    s += "<text x=\"" + svg_num(px(v)) + "\" y=\"" + svg_num(top + size + 12) +
         "\" text-anchor=\"middle\" font-size=\"9\" fill=\"#555\">" + xml_escape(format_tick(v, xt.step, magnitude)) +
         "</text>\n";
  }
  for (const double v : yt.values) {
    if (v < view.y0 || v > view.y0 + view.span) continue;
    s += "<line x1=\"" + svg_num(left) + "\" y1=\"" + svg_num(py(v)) + "\" x2=\"" + svg_num(left + size) + "\" y2=\"" +
         svg_num(py(v)) + "\" stroke=\"#e8e8e8\"/>\n";
    s += "<text x=\"" + svg_num(left - 4) + "\" y=\"" + svg_num(py(v) + 3) +
         "\" text-anchor=\"end\" font-size=\"9\" fill=\"#555\">" + xml_escape(format_tick(v, yt.step, magnitude)) +
         "</text>\n";
  }
  const int predators = count_predators(episodes);
  for (const EpisodeTrack& e : episodes)
    for (const EntityTrack& t : e.entities)
      if (t.kind == EntityKind::Landmark && !t.positions.empty())
        s += "<circle class=\"landmark\" cx=\"" + svg_num(px(t.positions.front().x)) + "\" cy=\"" +
             svg_num(py(t.positions.front().y)) + "\" r=\"" + svg_num(pr(t.size)) + "\" fill=\"" + kLandmarkColour +
             "\" fill-opacity=\"0.35\" stroke=\"" + kLandmarkColour + "\"/>\n";
  for (std::size_t ei = 0; ei < episodes.size(); ++ei)
    for (const EntityTrack& t : episodes[ei].entities) {
      if (t.kind == EntityKind::Landmark || t.positions.empty()) continue;
      const int agent = agent_number(t, predators);
      const std::string colour = agent_colour(agent);
      std::string points;
      for (std::size_t i = 0; i < t.positions.size(); ++i) {
        if (i) points += ' ';
        points += svg_num(px(t.positions[i].x));
        points += ',';
        points += svg_num(py(t.positions[i].y));
      }
      s += "<polyline class=\"trail\" data-episode=\"" + std::to_string(ei) + "\" data-agent=\"" +
           std::to_string(agent) + "\" points=\"" + points + "\" fill=\"none\" stroke=\"" + colour +
           "\" stroke-width=\"1\" stroke-opacity=\"0.55\" stroke-linejoin=\"round\"/>\n";
      // Time as fading: opacity grows linearly from the start state to the one before the last.
      const std::size_t last = t.positions.size() - 1;
      for (std::size_t i = 0; i < last; ++i) {
        const double alpha = 0.06 + 0.44 * double(i) / double(std::max<std::size_t>(1, last));
        s += "<circle cx=\"" + svg_num(px(t.positions[i].x)) + "\" cy=\"" + svg_num(py(t.positions[i].y)) + "\" r=\"" +
             svg_num(pr(t.size)) + "\" fill=\"" + colour + "\" fill-opacity=\"" + svg_num(alpha) + "\"/>\n";
      }
      s += "<circle class=\"final\" cx=\"" + svg_num(px(t.positions[last].x)) + "\" cy=\"" +
           svg_num(py(t.positions[last].y)) + "\" r=\"" + svg_num(pr(t.size)) + "\" fill=\"" + colour +
           "\" stroke=\"black\" stroke-width=\"0.8\"/>\n";
    }
  s += "<rect x=\"" + svg_num(left) + "\" y=\"" + svg_num(top) + "\" width=\"" + svg_num(size) + "\" height=\"" + svg_num(size) +
       "\" fill=\"none\" stroke=\"black\"/>\n";
  return s;
}

// A row of swatches (every agent of the episodes, the landmark) and below it how to read time.
std::string draw_legend(const std::vector<EpisodeTrack>& episodes, double left, double y) {
  std::string s;
  double x = left;
  auto swatch = [&](const std::string& colour, const std::string& label) { s += legend_swatch(x, y, colour, label); };
  const int predators = count_predators(episodes);
  bool landmark = false;
  if (!episodes.empty())
    for (const EntityTrack& t : episodes.front().entities) {
      if (t.kind == EntityKind::Landmark) {
        landmark = true;
        continue;
      }
      const std::string kind = t.kind == EntityKind::Predator ? "predator " : "prey ";
      swatch(agent_colour(agent_number(t, predators)), kind + std::to_string(t.index));
    }
  if (landmark) swatch(kLandmarkColour, "landmark");
  s += "<text x=\"" + svg_num(left) + "\" y=\"" + svg_num(y + 16) +
       "\" font-size=\"11\" fill=\"#555\">a disc per state, fainter = earlier; outlined = the last state</text>\n";
  return s;
}

}  // namespace

std::vector<EpisodeTrack> record_skill_episodes(const envs::MpeTagConfig& mpe, const url::SkillPolicies& policies,
                                                int skill, int episodes, std::uint64_t seed) {
  if (skill < 0 || usize(skill) >= policies.agents.size())
    throw std::invalid_argument("record_skill_episodes: no skill " + std::to_string(skill) + " (the run has " +
                                std::to_string(policies.agents.size()) + ")");
  if (episodes < 1) throw std::invalid_argument("record_skill_episodes: episodes must be >= 1");
  envs::MpeTagEnv env(mpe, seed);
  marl::Controller controller(policies.spec, policies.layout, policies.hidden_dim);
  const envs::MpeWorld& world = env.world();
  const int agents = env.num_world_agents();
  std::vector<EpisodeTrack> out(usize(episodes));
  for (EpisodeTrack& e : out) {
    int predators = 0, prey = 0, landmarks = 0;
    for (int i = 0; i < world.size(); ++i) {
      EntityTrack t;
      if (i >= agents) {
        t.kind = EntityKind::Landmark;
        t.index = landmarks++;
      } else if (i < mpe.num_predators) {
        t.index = predators++;
      } else {
        t.kind = EntityKind::Prey;
        t.index = prey++;
      }
      t.size = world.props(i).size;
      e.entities.push_back(std::move(t));
    }
    url::play_greedy_episode(env, policies.agents[usize(skill)], controller, [&](int, std::span<const float>) {
      for (int i = 0; i < world.size(); ++i) e.entities[usize(i)].positions.push_back(world.pos(i));
    });
  }
  return out;
}

std::string render_skill_svg(const std::vector<EpisodeTrack>& episodes, const std::string& title) {
  const double size = 520, left = 48, top = title.empty() ? 20 : 44;
  const double width = left + size + 24, height = top + size + 76;
  const View view = fit_view({&episodes});
  std::string svg = svg_open(width, height);
  if (!title.empty())
    svg += "<text x=\"" + svg_num(width / 2) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" + xml_escape(title) +
           "</text>\n";
  svg += "<g class=\"panel\">\n" + draw_panel(episodes, view, left, top, size, "") + "</g>\n";
  svg += draw_legend(episodes, left, top + size + 40);
  svg += "</svg>\n";
  return svg;
}

std::string render_skill_grid_svg(const std::vector<std::vector<EpisodeTrack>>& skills,
                                  const std::vector<std::string>& panel_titles, const std::string& title) {
  if (panel_titles.size() != skills.size())
    throw std::invalid_argument("render_skill_grid_svg: " + std::to_string(panel_titles.size()) + " titles for " +
                                std::to_string(skills.size()) + " skills");
  const int n = static_cast<int>(skills.size());
  const int cols = std::max(1, std::min(n, 5)), rows = std::max(1, (n + cols - 1) / cols);
  const double size = 230, gap_x = 50, gap_y = 56, left = 44, top = title.empty() ? 30 : 58;
  const double width = left + cols * size + (cols - 1) * gap_x + 20;
  const double height = top + rows * size + (rows - 1) * gap_y + 80;
  std::vector<const std::vector<EpisodeTrack>*> all;
  for (const auto& s : skills) all.push_back(&s);
  const View view = fit_view(all);
  std::string svg = svg_open(width, height);
  if (!title.empty())
    svg += "<text x=\"" + svg_num(width / 2) + "\" y=\"26\" text-anchor=\"middle\" font-size=\"15\">" + xml_escape(title) +
           "</text>\n";
  for (int k = 0; k < n; ++k) {
    const double x = left + (k % cols) * (size + gap_x), y = top + (k / cols) * (size + gap_y);
    svg += "<g class=\"panel\" data-skill=\"" + std::to_string(k) + "\">\n" +
           draw_panel(skills[usize(k)], view, x, y, size, panel_titles[usize(k)]) + "</g>\n";
  }
  if (n > 0) svg += draw_legend(skills.front(), left, top + rows * size + (rows - 1) * gap_y + 40);
  svg += "</svg>\n";
  return svg;
}

}  // namespace spd::cli
