// Football difficulty probe: the goal (win) rate of simple policies per map style, to tell
// whether academy_3_vs_1_with_keeper is solvable by a hand-written policy and how often uniform
// random play scores. One thread, one environment per (map style, policy), fixed seeds.
//   build/release/bench/football_policies [EPISODES per (policy, map style), default 2000]
//       [--styles 0,1,3,4] [--markdown FILE]   (FILE: the results table is appended to it)
// Policies: random (uniform over the 19 actions), scripted (dribble at goal, shoot when close),
// scripted_pass (scripted + a short pass to a team-mate nearer goal when pressed).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "envs/football_env.hpp"

namespace {

using namespace spd::envs;
namespace fb = spd::envs::football;
using fb::Vec2;
constexpr double kPi = std::numbers::pi;

// What the policies see: the env's state vector (docs/football.md, "Observation and state")
// turned back into internal metres and m/s (+x our attack, +y the top of the screen), plus the
// owner player (GRF's ball_owned_player) from the env's public accessors.
struct View {
  std::array<Vec2, 6> pos{}, vel{};  // match order: left 0-3 (0 our keeper), right keeper, CB
  Vec2 ball, ball_vel;
  int owner = -1;  // match index of the ball's owner, -1 none
};

View view_of(const FootballEnv& env, std::vector<float>& s) {
  env.state(s);
  const auto m = [&](std::size_t i) { return Vec2{s[i] * fb::kObsScaleX, -s[i + 1] * fb::kObsScaleY}; };
  View v;  // directions are velocity x 0.1 s
  for (std::size_t k = 0; k < 4; ++k) v.pos[k] = m(2 * k), v.vel[k] = m(8 + 2 * k) * 10.0;
  for (std::size_t k = 0; k < 2; ++k) v.pos[4 + k] = m(16 + 2 * k), v.vel[4 + k] = m(20 + 2 * k) * 10.0;
  v.ball = m(24), v.ball_vel = m(27) * 10.0;
  const int team = env.ball_owned_team();
  if (team >= 0) v.owner = env.ball_owned_player() + (team == 0 ? 0 : 4);
  return v;
}

// The 8-way direction action nearest to d (internal frame: kTop is +y).
int dir_action(Vec2 d) {
  static constexpr int by_octant[8] = {fb::kRight, fb::kTopRight, fb::kTop,    fb::kTopLeft,
                                       fb::kLeft,  fb::kBottomLeft, fb::kBottom, fb::kBottomRight};
  const long k = std::lround(std::atan2(d.y, d.x) / (kPi / 4.0));
  return by_octant[static_cast<std::size_t>((k + 8) % 8)];
}

// One step of "run along d (stop when |d| < 1 m), sprinting or not" through the sticky stick and
// sprint: set the direction (kept while within 30 degrees of d), then toggle sprint, else idle
// (which keeps the sticky state).
int steer(const FootballEnv& env, int agent, Vec2 d, bool sprint) {
  const auto st = env.sticky_actions(agent);
  const auto on = [&](int a) { return st[static_cast<std::size_t>(a - 1)] != 0; };
  if (fb::norm(d) < 1.0) {
    for (int a = fb::kLeft; a <= fb::kBottomLeft; ++a)
      if (on(a)) return fb::kReleaseDirection;
    return st[8] ? fb::kReleaseSprint : fb::kIdle;
  }
  int a = dir_action(d);
  for (int b = fb::kLeft; b <= fb::kBottomLeft; ++b)
    if (on(b) && fb::angle_between(fb::action_direction(b), d) < kPi / 6.0) a = b;
  if (!on(a)) return a;
  if (bool(st[8]) != sprint) return sprint ? fb::kSprint : fb::kReleaseSprint;
  return fb::kIdle;
}

// The stick direction whose shot aims nearest to goal-line y = aim_y (docs: 9.5 is exact; aim
// y = 3.33 s^0.7 with s = the stick's signed angle from the goal direction g over 90 degrees).
int shot_stick(Vec2 g, double aim_y) {
  int best = fb::kRight;
  double err = 1e9;
  for (int b = fb::kLeft; b <= fb::kBottomLeft; ++b) {
    const Vec2 u = fb::action_direction(b);
    const double s = std::clamp(std::atan2(g.x * u.y - g.y * u.x, fb::dot(g, u)) / (kPi / 2.0), -1.0, 1.0);
    const double y = 3.33 * std::copysign(std::pow(std::abs(s), 0.7), s);
    if (std::abs(y - aim_y) < err) err = std::abs(y - aim_y), best = b;
  }
  return best;
}

double seg_dist(Vec2 p, Vec2 a, Vec2 b) {  // from p to the segment a-b
  const Vec2 ab = b - a;
  return fb::dist(p, a + ab * std::clamp(fb::dot(p - a, ab) / std::max(fb::dot(ab, ab), 1e-9), 0.0, 1.0));
}

// The scripted policies (metres; goal centre G = (55, 0)). The carrier (one of ours owns the ball):
//  1. shoots when within kShootRange of G and running at goal (speed < 2 m/s or within 45
//     degrees of G: a shot across the run is pulled wide, 9.7); the press is released next step
//     with the stick that aims 2 m off centre on the far side of the keeper from the shot line;
//  2. [scripted_pass] with the CB within kPressure ahead or the keeper within kKeeperNear (and
//     G within 20 m), short-passes to the team-mate nearest G among those less than 2 m farther
//     from G than himself with no opponent within 2 m of the passing line: released next step
//     with the stick at him; the receiver stands still for 6 steps (the pass leads his velocity);
//  3. shoots as in 1 when the keeper is within kKeeperNear and G within 20 m;
//  4. else runs at G, veering 60 degrees away from the CB when the CB is within 6 m ahead and
//     2.5 m of the line; sprints unless the CB is ahead and within 8 m.
// Without the ball: when nobody of ours owns it, the agent nearest to where the ball will be in
// 0.5 s sprints there; the others run into the box, to (min(ball x + 6, kLaneX), +-kLaneY), the
// upper one to the upper lane: runners nearer goal than the carrier keep the keeper on his line
// (12.3: his rush-out bias drops to 0.3). A kicker sits out 6 steps (no chasing his own kick).
// The constants are hand-tuned. With a fixed start (styles 0, 4) an episode is nearly deterministic,
// so the win rate is all or nothing in them: kKeeperNear 5 gives style 0 0 %, kLaneY 4 style 4 0 %.
class Scripted {
 public:
  static constexpr double kShootRange = 12.0, kKeeperNear = 6.0, kPressure = 2.0, kLaneX = 50.0, kLaneY = 5.0;
  explicit Scripted(bool pass) : pass_(pass) {}
  void reset() { pending_ = {}, rest_ = {}, wait_ = {}; }
  std::array<int, 3> act(const FootballEnv& env, const View& v) {
    const auto at = [&](int k) { return v.pos[static_cast<std::size_t>(k + 1)]; };  // agent k
    const int carrier = v.owner >= 1 && v.owner <= 3 ? v.owner - 1 : -1;           // agent
    const Vec2 soon = v.ball + v.ball_vel * 0.5;
    int chaser = -1;
    for (int k = 0; k < 3 && carrier < 0; ++k)
      if (rest_[std::size_t(k)] == 0 && (chaser < 0 || fb::dist(at(k), soon) < fb::dist(at(chaser), soon))) chaser = k;
    std::array<int, 3> out{};
    for (int k = 0; k < 3; ++k) {
      const std::size_t sk = std::size_t(k);
      const Vec2 me = at(k);
      rest_[sk] = std::max(rest_[sk] - 1, 0), wait_[sk] = std::max(wait_[sk] - 1, 0);
      if (pending_[sk] != 0) {  // release the pass/shot button with the stick set
        out[sk] = std::exchange(pending_[sk], 0);
      } else if (k == carrier) {
        out[sk] = rest_[sk] > 0 ? int(fb::kIdle) : carry(env, v, k);  // idle: the kick is under way
      } else if (wait_[sk] > 0) {  // a pass is coming: stand still, the magnet (7.6) does the rest
        out[sk] = steer(env, k, {}, false);
      } else if (k == chaser) {
        out[sk] = steer(env, k, soon - me, true);
      } else {
        int other = -1;  // the other runner
        for (int j = 0; j < 3; ++j)
          if (j != k && j != carrier && j != chaser) other = j;
        const Vec2 target{std::min(v.ball.x + 6.0, kLaneX), other < 0 || me.y >= at(other).y ? kLaneY : -kLaneY};
        out[sk] = steer(env, k, target - me, fb::dist(target, me) > 4.0);
      }
    }
    return out;
  }

 private:
  int carry(const FootballEnv& env, const View& v, int k) {
    const std::size_t sk = std::size_t(k);
    const Vec2 goal{55.0, 0.0}, me = v.pos[sk + 1], run = v.vel[sk + 1], keeper = v.pos[4], cb = v.pos[5];
    const double dg = fb::dist(me, goal);
    const Vec2 g = fb::unit(goal - me);
    const auto shoot = [&] {
      const Vec2 rk = keeper - me;
      pending_[sk] = shot_stick(g, g.x * rk.y - g.y * rk.x > 0.0 ? -2.0 : 2.0);
      rest_[sk] = 6;
      return int(fb::kShot);
    };
    const bool square = fb::norm(run) < 2.0 || fb::angle_between(run, g) < kPi / 4.0;
    if (dg < kShootRange && square) return shoot();
    const bool keeper_near = dg < 20.0 && fb::dist(me, keeper) < kKeeperNear;
    const Vec2 rel = cb - me;
    const double ahead = fb::dot(rel, g), lateral = g.x * rel.y - g.y * rel.x;
    if (pass_ && ((ahead > 0.0 && fb::norm(rel) < kPressure) || keeper_near)) {
      int to = -1;
      double best = dg + 2.0;
      for (int j = 0; j < 3; ++j) {
        const Vec2 m = v.pos[std::size_t(j + 1)];
        if (j == k || seg_dist(cb, me, m) < 2.0 || seg_dist(keeper, me, m) < 2.0) continue;
        if (fb::dist(m, goal) < best) best = fb::dist(m, goal), to = j;
      }
      if (to >= 0) {
        pending_[sk] = dir_action(v.pos[std::size_t(to + 1)] - me);
        rest_[sk] = 6, wait_[std::size_t(to)] = 6;
        return fb::kShortPass;
      }
    }
    if (keeper_near && square) return shoot();
    Vec2 d = g;
    if (ahead > 0.0 && fb::norm(rel) < 6.0 && std::abs(lateral) < 2.5) d = fb::rotate(g, lateral > 0.0 ? -kPi / 3 : kPi / 3);
    return steer(env, k, d * 10.0, ahead < 0.0 || fb::norm(rel) >= 8.0);
  }

  bool pass_;
  std::array<int, 3> pending_{}, rest_{}, wait_{};  // per agent
};

const char* const kPolicies[] = {"random", "scripted", "scripted_pass"};
const char* const kEnds[] = {"none",          "goal",       "goal against",  "out of play", "foul",
                             "possession change", "half court", "game duration", "time limit"};

struct Result {
  long wins = 0, steps = 0;
  std::array<long, 9> ends{};  // by FootballEnd
};

Result run(int style, int policy, long episodes) {
  FootballConfig config;
  config.map_style = style;
  FootballEnv env(config, 1000 + std::uint64_t(style));  // the constructor draws the first start
  std::mt19937_64 rng(17 + std::uint64_t(style));
  std::vector<float> s(kFootballStateDim);
  Scripted scripted(policy == 2);
  Result r;
  for (long e = 0; e < episodes; ++e) {
    if (e > 0) env.reset();
    scripted.reset();
    StepResult sr{};
    for (; !sr.terminated; ++r.steps) {
      std::array<int, 3> a{};
      if (policy == 0) for (int& x : a) x = int(rng() % kFootballActions);
      else a = scripted.act(env, view_of(env, s));
      sr = env.step(a);
    }
    r.wins += sr.won ? 1 : 0;
    ++r.ends[static_cast<std::size_t>(env.end_reason())];
  }
  return r;
}

std::string style_name(int style) {
  const FootballScenario sc = football_scenario(style);
  return std::string(sc.full_court ? "full court, " : "half court, ") + (sc.random_init > 0.0 ? "random" : "fixed") +
         (sc.end_on_possession_change ? "" : ", pc ok");
}

}  // namespace

int main(int argc, char** argv) {
  long episodes = 2000;
  std::vector<int> styles{0, 1, 3, 4};
  std::string markdown, cmd = "football_policies";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    cmd += " " + a;
    if (a == "--markdown" && i + 1 < argc) {
      markdown = argv[++i];
      cmd += " " + markdown;
    } else if (a == "--styles" && i + 1 < argc) {
      const std::string v = argv[++i];
      cmd += " " + v;
      styles.clear();  // single digits 0-7, comma-separated; anything else is marked -1
      for (std::size_t p = 0; p < v.size(); p += 2)
        styles.push_back(v[p] >= '0' && v[p] <= '7' && (p + 1 == v.size() || v[p + 1] == ',') ? v[p] - '0' : -1);
      if (styles.empty() || v.back() == ',' || std::count(styles.begin(), styles.end(), -1) > 0) {
        std::fprintf(stderr, "football_policies: --styles takes comma-separated map styles 0-7\n");
        return 2;
      }
    } else if (a[0] != '-' && std::atol(a.c_str()) > 0) {
      episodes = std::atol(a.c_str());
    } else {
      std::fprintf(stderr, "usage: football_policies [EPISODES] [--styles 0,1,3,4] [--markdown FILE]\n");
      return 2;
    }
  }
  // "other": goal against + game duration (never reached with the 150-step limit).
  std::string md = "\n`" + cmd + "`\n\n| map style | policy | episodes | win rate | mean length | goal | out of play | "
                   "foul | possession change | half court | time limit | other |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const int st : styles) {
    for (int p = 0; p < 3; ++p) {
      const Result r = run(st, p, episodes);
      const double win = 100.0 * double(r.wins) / double(episodes), len = double(r.steps) / double(episodes);
      const std::string name = style_name(st);
      std::printf("map style %d (%s) %-13s episodes %ld  win rate %6.2f%%  mean length %6.1f  ends:", st, name.c_str(),
                  kPolicies[p], episodes, win, len);
      for (std::size_t k = 1; k < r.ends.size(); ++k)
        if (r.ends[k] > 0) std::printf(" %s %ld", kEnds[k], r.ends[k]);
      std::printf("\n");
      std::fflush(stdout);
      char b[320];
      std::snprintf(b, sizeof b, "| %d (%s) | %s | %ld | %.2f %% | %.1f | %ld | %ld | %ld | %ld | %ld | %ld | %ld |\n", st,
                    name.c_str(), kPolicies[p], episodes, win, len, r.ends[1], r.ends[3], r.ends[4], r.ends[5],
                    r.ends[6], r.ends[8], r.ends[2] + r.ends[7]);
      md += b;
    }
  }
  std::printf("%s", md.c_str());
  if (!markdown.empty()) {
    std::FILE* f = std::fopen(markdown.c_str(), "a");
    const bool ok = f && std::fputs(md.c_str(), f) >= 0;
    if ((f && std::fclose(f) != 0) || !ok) {
      std::fprintf(stderr, "football_policies: cannot append to %s\n", markdown.c_str());
      return 1;
    }
  }
  return 0;
}
