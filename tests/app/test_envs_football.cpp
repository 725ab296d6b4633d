// Football (GRF academy_3_vs_1_with_keeper behind SPD's wrapper): the checks of docs/football.md,
// "Checks" (15.n), that the kinematic model supports, physics invariants, SPD's map styles,
// terminations and rewards, determinism, the observation layout, errors and replay.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/football_env.hpp"
#include "envs/football_replay.hpp"
#include "temp_dir.hpp"

using namespace spd::envs;
using namespace spd::envs::football;

namespace {

FootballConfig style(int map_style) {
  FootballConfig c;
  c.map_style = map_style;
  return c;
}

std::vector<float> obs_of(const FootballEnv& env) {
  std::vector<float> o(static_cast<std::size_t>(kFootballAgents * kFootballObsDim));
  env.observations(o);
  return o;
}

StepResult act(FootballEnv& env, int a0, int a1 = kIdle, int a2 = kIdle) {
  const std::array<int, 3> a{a0, a1, a2};
  return env.step(a);
}

// A layout with player 1 holding position (x, y) metres with the ball 0.5 m ahead of him and
// the centre-back parked far away, so shots meet only the keeper.
FootballLayout shooter_layout(double x, double y) {
  FootballLayout l = football_start_layout(false);
  l.players[1] = {x, y};
  l.players[kRightCentreBack] = {0.0, 30.0};
  l.ball = {x + 0.5, y, kBallRadius};
  return l;
}

// The last step's result and the number of steps when every agent idles until the episode ends.
struct IdleRun {
  StepResult last;
  int steps = 0;
};

IdleRun idle_to_end(FootballEnv& env) {
  IdleRun run;
  while (!run.last.terminated) {
    run.last = act(env, kIdle);
    ++run.steps;
  }
  return run;
}

// Player 1 shoots from 40 m with the keeper parked 30 m off the goal; the ball is followed
// until the episode ends (40 steps at the most).
StepResult shoot_at_empty_goal(FootballEnv& env) {
  FootballLayout l = shooter_layout(40.0, 0.0);
  l.players[kRightKeeper] = {40.0, 30.0};
  env.reset_to(l);
  act(env, kIdle);
  StepResult r = act(env, kShot);
  for (int steps = 2; !r.terminated && steps < 40; ++steps) r = act(env, kIdle);
  return r;
}

}  // namespace

TEST_CASE("football: config validation and map-style table") {
  CHECK(spd::test::problem_of(FootballConfig{}).empty());
  CHECK(FootballConfig{}.map_style == 6);
  CHECK(FootballConfig{}.episode_limit == 150);
  FootballConfig c;
  c.map_style = 8;
  CHECK(spd::test::problem_of(c).find("map_style") != std::string::npos);
  c = {};
  c.right_difficulty = 1.5;
  CHECK(spd::test::problem_of(c).find("right_difficulty") != std::string::npos);
  c = {};
  c.episode_limit = 0;
  CHECK_THROWS_WITH_AS(FootballEnv(c, 1), doctest::Contains("episode_limit"), std::invalid_argument);
  CHECK_THROWS_AS(football_scenario(-1), std::invalid_argument);
  const struct { int style; bool full; double r; bool pc_ends; bool half; double scale; } table[] = {
      {0, false, 0.0, true, true, 1.0},  {1, false, 0.05, true, true, 1.0},
      {2, false, 0.2, true, true, 1.0},  {3, false, 0.05, false, true, 1.0},
      {4, true, 0.0, true, false, 1.0},  {5, true, 0.05, true, false, 1.0},
      {6, true, 0.05, false, false, 1.0}, {7, false, 0.0, true, true, 0.1}};
  for (const auto& row : table) {
    const FootballScenario s = football_scenario(row.style);
    INFO("map_style " << row.style);
    CHECK(s.full_court == row.full);
    CHECK(s.random_init == row.r);
    CHECK(s.end_on_possession_change == row.pc_ends);
    CHECK(s.half_court_rule == row.half);
    CHECK(s.win_reward_scale == row.scale);
  }
}

TEST_CASE("football: spec, first observation (check 15.1) and observation layout") {
  FootballEnv env(style(0), 3);
  CHECK(env.spec().n_agents == 3);
  CHECK(env.spec().n_actions == 19);
  CHECK(env.spec().obs_dim == 37);
  CHECK(env.spec().state_dim == 37);
  CHECK(env.spec().episode_limit == 150);
  CHECK(env.synergy_nodes() == 4);
  // 2.1 to 4 decimals.
  const double want[6][2] = {{-1.0110, 0.0}, {0.6066, 0.0}, {0.7077, 0.2033},
                             {0.7077, -0.2033}, {1.0110, 0.0}, {0.7583, 0.0}};
  for (int j = 0; j < 6; ++j) {
    CHECK(std::abs(env.player_obs(j)[0] - want[j][0]) < 5e-5);
    CHECK(std::abs(env.player_obs(j)[1] - want[j][1]) < 5e-5);
  }
  CHECK(std::abs(env.ball_obs()[0] - 0.62) < 5e-5);
  CHECK(env.ball_obs()[1] == 0.0);
  CHECK(env.ball_obs()[2] == doctest::Approx(0.11));
  CHECK(env.ball_owned_team() == -1);
  CHECK(env.ball_owned_player() == -1);
  CHECK(env.steps_left() == 401);
  CHECK(env.game_mode() == 0);
  for (int k = 0; k < 3; ++k) {
    for (auto f : env.sticky_actions(k)) CHECK(f == 0);
  }
  CHECK_THROWS_AS(env.sticky_actions(3), std::invalid_argument);
  // docs/football.md, "Observation and state", agent 1 (ego = left player 2).
  const std::vector<float> o = obs_of(env);
  const float* a = o.data() + 37;
  const auto ego = env.player_obs(2);
  CHECK(a[0] == doctest::Approx(ego[0]));
  CHECK(a[1] == doctest::Approx(ego[1]));
  const int others[3] = {0, 1, 3};
  for (int k = 0; k < 3; ++k) {
    CHECK(a[2 + 2 * k] == doctest::Approx(env.player_obs(others[k])[0] - ego[0]));
    CHECK(a[3 + 2 * k] == doctest::Approx(env.player_obs(others[k])[1] - ego[1]));
  }
  for (int k = 8; k < 16; ++k) CHECK(a[k] == 0.0f);  // everyone at rest
  CHECK(a[16] == doctest::Approx(env.player_obs(4)[0] - ego[0]));
  CHECK(a[19] == doctest::Approx(env.player_obs(5)[1] - ego[1]));
  for (int k = 20; k < 24; ++k) CHECK(a[k] == 0.0f);
  CHECK(a[24] == doctest::Approx(env.ball_obs()[0] - ego[0]));
  CHECK(a[25] == doctest::Approx(env.ball_obs()[1] - ego[1]));
  CHECK(a[26] == doctest::Approx(0.11));
  CHECK(a[30] == 1.0f);  // nobody owns the ball
  CHECK(a[31] == 0.0f);
  CHECK(a[32] == 0.0f);
  CHECK(a[33] == 0.0f);  // the keeper is not agent-controlled
  CHECK(a[34] == 1.0f);
  CHECK(a[35] == 1.0f);
  CHECK(a[36] == 1.0f);
  // State: left abs, left dirs, right abs, right dirs, ball, ball dir, owner, control flags.
  std::vector<float> s(37);
  env.state(s);
  for (int j = 0; j < 4; ++j) CHECK(s[static_cast<std::size_t>(2 * j)] == doctest::Approx(env.player_obs(j)[0]));
  CHECK(s[16] == doctest::Approx(env.player_obs(4)[0]));
  CHECK(s[19] == doctest::Approx(env.player_obs(5)[1]));
  CHECK(s[24] == doctest::Approx(0.62));
  CHECK(s[26] == doctest::Approx(0.11));
  CHECK(s[30] == 1.0f);
  CHECK(s[33] == 0.0f);
  CHECK(s[36] == 1.0f);
  // Synergy nodes: the 3 controlled players and the ball.
  std::vector<float> pos(8);
  env.synergy_positions(o, pos);
  for (int k = 0; k < 3; ++k) {
    CHECK(pos[static_cast<std::size_t>(2 * k)] == doctest::Approx(env.player_obs(k + 1)[0]));
    CHECK(pos[static_cast<std::size_t>(2 * k + 1)] == doctest::Approx(env.player_obs(k + 1)[1]));
  }
  CHECK(pos[6] == doctest::Approx(0.62));
  CHECK(pos[7] == doctest::Approx(0.0).epsilon(1e-6));
  std::vector<std::uint8_t> avail(57, 0);
  env.avail_actions(avail);
  for (auto f : avail) CHECK(f == 1);
  // After a step the carrier owns the ball and the one-hot says so; sticky flags follow the
  // actions (agent 2: sprint then top-left stays set, release_direction clears the stick).
  act(env, kIdle, kIdle, kSprint);
  act(env, kIdle, kIdle, kTopLeft);
  CHECK(env.sticky_actions(2)[1] == 1);
  CHECK(env.sticky_actions(2)[8] == 1);
  act(env, kIdle, kIdle, kReleaseDirection);
  CHECK(env.sticky_actions(2)[1] == 0);
  CHECK(env.sticky_actions(2)[8] == 1);
  CHECK(env.sticky_actions(0)[8] == 0);
  const std::vector<float> o2 = obs_of(env);
  CHECK(env.ball_owned_team() == 0);
  CHECK(env.ball_owned_player() == 1);
  CHECK(o2[31] == 1.0f);
  CHECK(env.steps_left() == 398);
}

TEST_CASE("football: map-style start positions and random init box") {
  FootballEnv full(style(4), 1);
  CHECK(std::abs(full.player_obs(1)[0] - 0.2 * 55 / 54.4) < 1e-9);
  CHECK(std::abs(full.player_obs(2)[0] - (-0.5 * 55 / 54.4)) < 1e-9);
  CHECK(std::abs(full.player_obs(2)[1] - 0.2 * 84.96 / 83.6) < 1e-9);
  CHECK(full.ball_obs()[0] == 0.0);
  for (int s : {1, 2, 5, 6}) {
    FootballEnv env(style(s), 11);
    const double r = football_scenario(s).random_init;
    const FootballLayout base = football_start_layout(football_scenario(s).full_court);
    std::array<double, 2> first{};
    for (int e = 0; e < 20; ++e) {
      env.reset();
      for (int k = 1; k <= 3; ++k) {
        const Vec2 p = env.match().player(k).pos;
        const Vec2 b = base.players[static_cast<std::size_t>(k)];
        CHECK(std::abs(p.x - b.x) <= r * 55.0 + 1e-9);
        CHECK(std::abs(p.y - b.y) <= 0.42 * r * 84.96 + 1e-9);
      }
      // Keepers, the CB and the ball are not moved.
      CHECK(env.match().player(0).pos.x == -55.0);
      CHECK(env.match().player(5).pos.x == 41.25);
      CHECK(env.ball_obs()[0] == doctest::Approx(football_scenario(s).full_court ? 0.0 : 0.62));
      if (e == 0) first = env.player_obs(1);
    }
    CHECK(env.player_obs(1) != first);  // redrawn every episode
  }
}

TEST_CASE("football: constant sprint from rest (check 15.2), no diagonal bonus") {
  // map_style 3: the CB's tackle on the idle carrier does not end the episode.
  FootballEnv env(style(3), 1);
  // Player 2 (agent 1) sprints right, away from the ball.
  act(env, kIdle, kSprint);
  std::vector<double> dx;
  for (int t = 0; t < 25; ++t) {
    const double x0 = env.player_obs(2)[0];
    act(env, kIdle, kRight);
    dx.push_back(env.player_obs(2)[0] - x0);
  }
  // Max speed 7.75 m/s for index 2: 0.01425 per step.
  CHECK(dx.back() == doctest::Approx(7.75 * 0.1 / 54.4).epsilon(0.02));
  // ~90 % of it after ~0.9-1.0 s, not much earlier.
  CHECK(dx[9] >= 0.88 * dx.back());
  CHECK(dx[5] < 0.88 * dx.back());
  // Diagonal: the same speed, not faster.
  FootballEnv diag(style(3), 1);
  act(diag, kIdle, kSprint);
  Vec2 p0{};
  for (int t = 0; t < 25; ++t) {
    p0 = diag.match().player(2).pos;
    act(diag, kIdle, kTopRight);
  }
  const double v = norm(diag.match().player(2).pos - p0) / 0.1;
  CHECK(v == doctest::Approx(7.75).epsilon(0.02));
}

TEST_CASE("football: ball physics (check 15.3), bounces and woodwork") {
  // A ground pass launched at 16.1 m/s with the pass elevation 0.11 (9.2).
  BallState b;
  b.pos = {0.0, 0.0, kBallRadius};
  b.vel = {16.1 / std::sqrt(1.0 + 0.11 * 0.11), 0.0, 16.1 * 0.11 / std::sqrt(1.0 + 0.11 * 0.11)};
  double t10 = -1;
  int frames = 0;
  while (norm(b.vel) > 0.0 && frames < 3000) {
    ball_frame(b);
    ++frames;
    if (t10 < 0 && b.pos.x >= 10.0) t10 = frames * 0.01;
  }
  CHECK(t10 == doctest::Approx(0.70).epsilon(0.05));
  CHECK(b.pos.x == doctest::Approx(28.0).epsilon(0.1));
  // Purely rolling from the start it stops sooner (friction acts from the first frame).
  BallState roll;
  roll.vel = {16.1, 0.0, 0.0};
  for (int f = 0; f < 3000; ++f) ball_frame(roll);
  CHECK(roll.pos.x == doctest::Approx(20.7).epsilon(0.02));
  CHECK(norm(roll.vel) == 0.0);
  CHECK(b.pos.z == kBallRadius);
  // Dropped from 2 m: every bounce lower, then at rest on the ground.
  BallState d;
  d.pos = {0.0, 0.0, 2.0};
  double prev_peak = 2.0, peak = 0.0;
  int bounces = 0;
  double last_vz = 0.0;
  for (int f = 0; f < 500; ++f) {
    ball_frame(d);
    peak = std::max(peak, d.pos.z);
    if (last_vz <= 0.0 && d.vel.z > 0.0) {
      ++bounces;
      if (bounces > 1) {
        CHECK(peak < prev_peak);
        prev_peak = peak;
      }
      peak = 0.0;
    }
    last_vz = d.vel.z;
  }
  CHECK(bounces >= 3);
  CHECK(d.pos.z == kBallRadius);
  CHECK(d.vel.z == 0.0);
  // A ball rolling into the post comes back out slower.
  BallState w;
  w.pos = {54.85, 3.7, 1.0};
  w.vel = {10.0, 0.0, 0.0};
  CHECK(ball_woodwork(w));
  CHECK(w.vel.x < 0.0);
  CHECK(norm(w.vel) == doctest::Approx(8.0).epsilon(0.01));
}

TEST_CASE("football: one-step short pass from the start reaches a wide CM (check 15.4)") {
  FootballEnv env(style(0), 2);
  act(env, kShortPass);
  int left_at = -1;
  double launch = 0.0;
  bool owner_none_in_flight = true;
  int received = -1;
  for (int t = 1; t < 30 && !env.done() && received < 0; ++t) {
    act(env, kIdle);
    if (left_at < 0 && norm(xy(env.match().ball().vel)) > 15.0) {
      left_at = t;
      launch = norm(env.match().ball().vel);
    }
    if (left_at >= 0 && received < 0) {
      if (env.ball_owned_team() == 0 && env.ball_owned_player() != 1) {
        received = env.ball_owned_player();
      } else if (env.ball_owned_team() != -1) {
        owner_none_in_flight = false;
      }
    }
  }
  REQUIRE(left_at > 0);
  // The press at step 0 executes on release (100 ms), the strike 0.1-0.4 s later.
  CHECK(left_at * 0.1 >= 0.2 - 1e-9);
  CHECK(left_at * 0.1 <= 0.5 + 1e-9);
  CHECK(launch == doctest::Approx(22.0).epsilon(0.12));
  CHECK(env.match().last_pass_receiver() == 2);  // exact tie between the wide CMs -> index 2
  CHECK(owner_none_in_flight);
  CHECK(received == 2);
  CHECK_FALSE(env.done());
}

TEST_CASE("football: shots — empty goal scores, wide ends, keeper catch ends without reward") {
  SUBCASE("empty goal: +100, won, done") {
    FootballEnv env(style(0), 4);
    const StepResult r = shoot_at_empty_goal(env);
    CHECK(r.terminated);
    CHECK(r.reward == 100.0f);
    CHECK(r.won);
    CHECK_FALSE(r.time_limit);
    CHECK(env.end_reason() == FootballEnd::GoalFor);
    CHECK(env.score()[0] == 1);
    CHECK(env.game_mode() == static_cast<int>(GameMode::KickOff));
  }
  SUBCASE("map_style 7 pays 10") {
    FootballEnv env(style(7), 4);
    const StepResult r = shoot_at_empty_goal(env);
    CHECK(r.reward == 10.0f);
    CHECK(r.won);
  }
  SUBCASE("wide: out of play, -1") {
    FootballEnv env(style(0), 4);
    FootballLayout l = shooter_layout(40.0, 20.0);
    l.players[kRightKeeper] = {40.0, -30.0};
    l.ball = {40.5, 20.0, kBallRadius};
    env.reset_to(l);
    act(env, kIdle);
    // Facing +x from y = 20 m, aim at the goal but the ball is 0.5 m ahead: shoot with the
    // stick pointing away from goal (up) so the shot flies wide of the far post.
    act(env, kTop);
    act(env, kShot);
    StepResult r{};
    for (int t = 0; t < 60 && !env.done(); ++t) r = act(env, kIdle);
    REQUIRE(env.done());
    CHECK(env.end_reason() == FootballEnd::OutOfPlay);
    CHECK(r.reward == -1.0f);
    CHECK_FALSE(r.won);
    CHECK(env.score()[0] == 0);
  }
  SUBCASE("keeper catch of a 20 m shot: possession change, -1") {
    FootballEnv env(style(0), 4);
    env.reset_to(shooter_layout(35.0, 0.0));
    act(env, kIdle);
    act(env, kShot);
    StepResult r{};
    for (int t = 0; t < 40 && !env.done(); ++t) r = act(env, kIdle);
    REQUIRE(env.done());
    CHECK(env.end_reason() == FootballEnd::PossessionChange);
    CHECK(env.ball_owned_team() == 1);
    CHECK(env.ball_owned_player() == 0);  // the right keeper
    CHECK(r.reward == -1.0f);
  }
}

TEST_CASE("football: dribbling over the side line is a throw-in") {
  FootballEnv env(style(3), 4);
  FootballLayout l = football_start_layout(false);
  l.players[1] = {20.0, 33.0};
  l.ball = {20.0, 33.5, kBallRadius};
  l.players[kRightCentreBack] = {45.0, -20.0};
  env.reset_to(l);
  StepResult r = act(env, kTop);
  for (int t = 0; t < 40 && !r.terminated; ++t) r = act(env, kIdle);
  CHECK(r.terminated);
  CHECK(env.end_reason() == FootballEnd::OutOfPlay);
  CHECK(env.game_mode() == static_cast<int>(GameMode::ThrowIn));
  CHECK(r.reward == -1.0f);
}

TEST_CASE("football: centre-back presses and tackles; possession change per map style") {
  // Walking the carrier straight at the CB loses the ball within a few seconds.
  for (int s : {0, 3}) {
    FootballEnv env(style(s), 9);
    act(env, kRight);
    bool cb_owned = false;
    for (int t = 0; t < 60 && !env.done(); ++t) {
      act(env, kIdle);
      if (env.ball_owned_team() == 1) cb_owned = true;
    }
    INFO("map_style " << s);
    CHECK(cb_owned);
    if (s == 0) {
      CHECK(env.end_reason() == FootballEnd::PossessionChange);
    } else {
      CHECK(env.end_reason() != FootballEnd::PossessionChange);
    }
  }
}

TEST_CASE("football: half-court rule, time limit, game duration") {
  SUBCASE("half court: a field player at x < 0 ends styles 0-3 and 7, not 4-6") {
    for (int s = 0; s < 8; ++s) {
      FootballEnv env(style(s), 1);
      FootballLayout l = football_start_layout(false);
      l.players[3] = {-0.5, -17.0};
      env.reset_to(l);
      const StepResult r = act(env, kIdle);
      INFO("map_style " << s);
      CHECK(r.terminated == football_scenario(s).half_court_rule);
      if (r.terminated) {
        CHECK(env.end_reason() == FootballEnd::HalfCourt);
        CHECK(r.reward == -1.0f);
        CHECK_FALSE(r.time_limit);
      }
    }
  }
  SUBCASE("150-step limit is the only truncation") {
    FootballEnv env(style(6), 1);
    const auto [r, steps] = idle_to_end(env);
    CHECK(steps == 150);
    CHECK(r.time_limit);
    CHECK(r.reward == -1.0f);
    CHECK(env.end_reason() == FootballEnd::TimeLimit);
    CHECK_THROWS_WITH_AS(act(env, kIdle), doctest::Contains("reset()"), std::logic_error);
  }
  SUBCASE("GRF's game duration: at most 401 agent steps (check 15.7)") {
    FootballConfig c = style(6);
    c.episode_limit = 1000;
    FootballEnv env(c, 1);
    const auto [r, steps] = idle_to_end(env);
    CHECK(steps == 401);
    CHECK(env.end_reason() == FootballEnd::GameDuration);
    CHECK_FALSE(r.time_limit);
  }
}

TEST_CASE("football: random play stays finite and on the field in every map style") {
  std::mt19937_64 g(11);
  for (int s = 0; s < 8; ++s) {
    FootballEnv env(style(s), static_cast<std::uint64_t>(100 + s));
    int goals = 0, episodes = 0;
    for (int e = 0; e < 15; ++e) {
      env.reset();
      StepResult r{};
      while (!r.terminated) {
        const std::array<int, 3> a{static_cast<int>(g() % 19), static_cast<int>(g() % 19),
                                   static_cast<int>(g() % 19)};
        r = env.step(a);
        CHECK(env.steps() <= 150);
      }
      ++episodes;
      goals += r.won ? 1 : 0;
      CHECK(env.end_reason() != FootballEnd::None);
      CHECK(r.reward == (r.won ? static_cast<float>(100.0 * football_scenario(s).win_reward_scale) : -1.0f));
      const std::vector<float> o = obs_of(env);
      bool finite = true;
      for (float v : o) finite = finite && std::isfinite(v);
      CHECK(finite);
      for (int j = 0; j < kNumPlayers; ++j) {
        CHECK(std::abs(env.player_obs(j)[0]) <= 60.0 / 54.4 + 1e-12);
        CHECK(std::abs(env.player_obs(j)[1]) <= 40.0 / 83.6 + 1e-12);
      }
    }
    CHECK(episodes == 15);
    (void)goals;
  }
}

TEST_CASE("football: bad input throws with a clear message") {
  FootballEnv env(style(0), 1);
  const std::array<int, 2> two{0, 0};
  CHECK_THROWS_WITH_AS(env.step(two), doctest::Contains("expected 3 actions, got 2"), std::invalid_argument);
  const std::array<int, 3> big{0, 19, 0};
  CHECK_THROWS_WITH_AS(env.step(big), doctest::Contains("action 19 of agent 1"), std::invalid_argument);
  const std::array<int, 3> neg{-1, 0, 0};
  CHECK_THROWS_AS(env.step(neg), std::invalid_argument);
  std::vector<float> small(10);
  CHECK_THROWS_AS(env.observations(small), std::invalid_argument);
  CHECK_THROWS_AS(env.state(small), std::invalid_argument);
  CHECK_THROWS_AS(env.set_rng_state("not a state"), std::invalid_argument);
}

TEST_CASE("football: determinism and rng_state round trip") {
  const auto run = [](FootballEnv& env, std::uint64_t action_seed, int episodes) {
    std::mt19937_64 g(action_seed);
    std::vector<float> trace;
    for (int e = 0; e < episodes; ++e) {
      env.reset();
      for (;;) {
        const std::array<int, 3> a{static_cast<int>(g() % 19), static_cast<int>(g() % 19),
                                   static_cast<int>(g() % 19)};
        const StepResult r = env.step(a);
        const std::vector<float> o = obs_of(env);
        trace.insert(trace.end(), o.begin(), o.end());
        trace.push_back(r.reward);
        if (r.terminated) break;
      }
    }
    return trace;
  };
  FootballEnv a(style(6), 42), b(style(6), 42), c(style(6), 43);
  const auto ta = run(a, 1, 3);
  CHECK(ta == run(b, 1, 3));
  CHECK(ta != run(c, 1, 3));
  // Resume: the saved generator continues the same stream in another instance.
  FootballEnv d(style(6), 7);
  const std::string saved = d.rng_state();
  const auto td = run(d, 2, 2);
  FootballEnv e(style(6), 999);
  e.set_rng_state(saved);
  CHECK(e.rng_state() == saved);
  CHECK(run(e, 2, 2) == td);
  // make_football gives the same environment behind the interface.
  auto p = make_football(style(2), 5);
  CHECK(p->spec().obs_dim == 37);
  CHECK_THROWS_AS(make_football(style(9), 5), std::invalid_argument);
}

TEST_CASE("football: replay writes the trace of a direct run and rejects bad files") {
  spd::test::TempDir tmp("football_replay");
  std::string actions = "agent_0,agent_1,agent_2\n";
  FootballEnv env(style(1), 77);
  std::vector<std::array<double, 3>> balls{env.ball_obs()};
  std::mt19937_64 g(5);
  for (int t = 0; t < 150; ++t) {
    const std::array<int, 3> a{static_cast<int>(g() % 9), kIdle, static_cast<int>(g() % 19)};
    actions.append(std::to_string(a[0])).append(",").append(std::to_string(a[1])).append(",");
    actions.append(std::to_string(a[2])).append("\n");
    const StepResult r = env.step(a);
    balls.push_back(env.ball_obs());
    if (r.terminated) break;
  }
  const auto in = tmp.write("ACTIONS.csv", actions + "\n");
  const auto out = tmp.path / "TRACE.csv";
  replay_football_to_csv(in, out, 1, 77);
  std::istringstream trace(spd::test::slurp(out));
  std::string line;
  std::getline(trace, line);
  CHECK(line.rfind("step,reward,done,end,ball_owned_team,game_mode,ball_x,ball_y,ball_z,left0_x", 0) == 0);
  std::size_t rows = 0;
  std::string last;
  while (std::getline(trace, line)) {
    // ball_x is field 7.
    std::istringstream f(line);
    std::string cell;
    for (int k = 0; k < 7; ++k) std::getline(f, cell, ',');
    REQUIRE(rows < balls.size());
    CHECK(std::stod(cell) == doctest::Approx(balls[rows][0]).epsilon(1e-7));
    ++rows;
    last = line;
  }
  CHECK(rows == balls.size());
  CHECK(last.find(",1,") != std::string::npos);  // the last row is the terminal one
  CHECK_THROWS_WITH_AS(replay_football_csv("0,0\n", 0, 1), doctest::Contains("ACTIONS.csv:1: expected 3 actions, got 2"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(replay_football_csv("a,b,c\n0,0,25\n", 0, 1), doctest::Contains(":2: action 25 of agent 2"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(replay_football_csv("0,x,0\n", 0, 1), doctest::Contains("'x' is not an integer"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(replay_football_csv("0,0,0\n", 8, 1), doctest::Contains("map_style"), std::runtime_error);
  std::string too_long;
  for (int t = 0; t < 151; ++t) too_long += "0,0,0\n";
  CHECK_THROWS_WITH_AS(replay_football_csv(too_long, 6, 1), doctest::Contains("episode ended"), std::runtime_error);
  CHECK_THROWS_AS(replay_football_to_csv(tmp.path / "missing.csv", out, 0, 1), std::runtime_error);
}
