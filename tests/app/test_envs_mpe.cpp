// MPE predator-prey: PettingZoo 1.17 physics (docs/mpe.md, "Golden trajectory"), simple_tag
// observations and rewards, the SPD presets and the prey controls.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "temp_dir.hpp"
#include "envs/mpe_tag.hpp"

using namespace spd::envs;

namespace {

// docs/mpe.md, "Golden trajectory": setup and the PettingZoo 1.17 (v then p) values.
const std::vector<Vec2> kGoldenAgentPos = {{0.0, 0.0}, {0.1, 0.0}, {-0.3, -0.1}, {0.05, 0.1}};
const std::vector<Vec2> kGoldenAgentVel = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
const std::vector<Vec2> kGoldenLandmarks = {{0.5, -0.5}, {-0.3, -0.3}};
const std::array<int, 4> kGoldenActions = {2, 1, 4, 3};

struct GoldenRow {
  Vec2 adv0_pos, adv0_vel, adv2_pos, adv2_vel, good_pos, good_vel;
};
const std::array<GoldenRow, 3> kGolden = {{
    {{-0.025901700268, -0.011803400536}, {-0.259017002679, -0.118034005359}, {-0.3, 0.0},
     {0, 1.0}, {0.05, 0.083606801072}, {0, -0.163931989283}},
    {{-0.017426691030, -0.023102394237}, {0.084750092383, -0.112989937008}, {-0.3, 0.1},
     {0, 1.0}, {0.05, 0.036204788473}, {0, -0.474020125984}},
    {{-0.022649089103, -0.054825735853}, {-0.052223980732, -0.317233416168}, {-0.3, 0.2},
     {0, 1.0}, {0.05, 0.007151471707}, {0, -0.290533167665}},
}};

void check_vec(Vec2 got, Vec2 want, double tol, const char* what, int t) {
  INFO(what << " at t=" << t << ": got (" << got.x << ", " << got.y << "), want (" << want.x
            << ", " << want.y << ")");
  CHECK(std::abs(got.x - want.x) <= tol);
  CHECK(std::abs(got.y - want.y) <= tol);
}

void check_golden_state(const MpeWorld& w, int t) {
  const GoldenRow& g = kGolden[static_cast<std::size_t>(t - 1)];
  check_vec(w.pos(0), g.adv0_pos, 1e-9, "adv0 pos", t);
  check_vec(w.vel(0), g.adv0_vel, 1e-9, "adv0 vel", t);
  // adv1 starts as adv0's mirror image about x = 0.05 and pushes the opposite way.
  check_vec(w.pos(1), {0.1 - g.adv0_pos.x, g.adv0_pos.y}, 1e-9, "adv1 pos", t);
  check_vec(w.vel(1), {-g.adv0_vel.x, g.adv0_vel.y}, 1e-9, "adv1 vel", t);
  check_vec(w.pos(2), g.adv2_pos, 1e-9, "adv2 pos", t);
  check_vec(w.vel(2), g.adv2_vel, 1e-9, "adv2 vel", t);
  check_vec(w.pos(3), g.good_pos, 1e-9, "good pos", t);
  check_vec(w.vel(3), g.good_vel, 1e-9, "good vel", t);
  // Landmarks never move.
  CHECK(w.pos(4) == kGoldenLandmarks[0]);
  CHECK(w.pos(5) == kGoldenLandmarks[1]);
}

MpeTagEnv golden_env() {
  MpeTagEnv env(simple_tag_v2_preset(), 0);
  env.reset_to(kGoldenAgentPos, kGoldenAgentVel, kGoldenLandmarks);
  return env;
}

}  // namespace

TEST_CASE("envs: world reproduces the PettingZoo 1.17 golden trajectory") {
  MpeWorld w = make_simple_tag_world(3, 1, 2);
  std::vector<Vec2> pos = kGoldenAgentPos;
  pos.insert(pos.end(), kGoldenLandmarks.begin(), kGoldenLandmarks.end());
  const std::vector<Vec2> vel(6);
  w.set_state(pos, vel);
  std::array<double, 4> rewards{};
  for (int t = 1; t <= 3; ++t) {
    for (int i = 0; i < 4; ++i) w.set_action(i, kGoldenActions[static_cast<std::size_t>(i)]);
    w.step();
    check_golden_state(w, t);
    tag_rewards(w, 3, 4, rewards);
    CHECK(rewards[0] == 20.0);
    CHECK(rewards[1] == 20.0);
    CHECK(rewards[2] == 20.0);
    CHECK(rewards[3] == -20.0);
  }
}

TEST_CASE("envs: env reproduces the golden trajectory, rewards and team reward") {
  MpeTagEnv env = golden_env();
  for (int t = 1; t <= 3; ++t) {
    const StepResult r = env.step(kGoldenActions);
    check_golden_state(env.world(), t);
    CHECK(r.reward == 20.0f);
    CHECK_FALSE(r.terminated);
    const auto rew = env.agent_rewards();
    REQUIRE(rew.size() == 4);
    CHECK(rew[0] == 20.0);
    CHECK(rew[1] == 20.0);
    CHECK(rew[2] == 20.0);
    CHECK(rew[3] == -20.0);
    CHECK(env.steps() == t);
  }
}

TEST_CASE("envs: observation of adversary_0 after the first golden step") {
  MpeTagEnv env = golden_env();
  env.step(kGoldenActions);
  const std::array<float, 16> want = {-0.259017f,  -0.118034f,  -0.0259017f, -0.0118034f,
                                      0.5259017f,  -0.4881966f, -0.2740983f, -0.2881966f,
                                      0.1518034f,  0.0f,        -0.2740983f, 0.0118034f,
                                      0.0759017f,  0.0954102f,  0.0f,        -0.163932f};
  REQUIRE(env.world_obs_dim(0) == 16);
  std::vector<float> obs(16);
  env.world_observation(0, obs);
  for (std::size_t k = 0; k < 16; ++k) {
    INFO("obs[" << k << "] = " << obs[k] << ", want " << want[k]);
    CHECK(std::abs(obs[k] - want[k]) <= 1e-6f);
  }
  // float32 of the double difference, as PettingZoo's astype(np.float32).
  CHECK(obs[4] == static_cast<float>(0.5 - env.world().pos(0).x));

  // simple_tag_v2: predators 16, prey 14 (no own velocity), padded to 16; state = 16*3 + 14.
  const EnvSpec& s = env.spec();
  CHECK(s.n_agents == 4);
  CHECK(s.obs_dim == 16);
  CHECK(s.state_dim == 62);
  CHECK(env.world_obs_dim(3) == 14);
  std::vector<float> all(static_cast<std::size_t>(s.n_agents * s.obs_dim));
  env.observations(all);
  for (std::size_t k = 0; k < 16; ++k) CHECK(all[k] == obs[k]);
  std::vector<float> prey(14);
  env.world_observation(3, prey);
  for (std::size_t k = 0; k < 14; ++k) CHECK(all[48 + k] == prey[k]);
  CHECK(all[62] == 0.0f);
  CHECK(all[63] == 0.0f);
  std::vector<float> state(62, -99.0f);
  env.state(state);
  for (std::size_t k = 0; k < 48; ++k) CHECK(state[k] == all[k]);
  for (std::size_t k = 0; k < 14; ++k) CHECK(state[48 + k] == prey[k]);
}

TEST_CASE("envs: action forces, damping and integration order") {
  CHECK(action_direction(0) == Vec2{0, 0});
  CHECK(action_direction(1) == Vec2{-1, 0});
  CHECK(action_direction(2) == Vec2{1, 0});
  CHECK(action_direction(3) == Vec2{0, -1});
  CHECK(action_direction(4) == Vec2{0, 1});

  MpeWorld w = make_simple_tag_world(1, 0, 0);
  w.set_pos(0, {0.2, 0.3});
  w.set_vel(0, {0.4, 0.0});
  w.set_action(0, 4);
  w.step();
  // v = 0.4 * 0.75 + 0 = 0.3 in x, 0 + 3 * 0.1 = 0.3 in y; p moves by the new v * dt.
  CHECK(w.vel(0).x == doctest::Approx(0.3).epsilon(1e-15));
  CHECK(w.vel(0).y == doctest::Approx(0.3).epsilon(1e-15));
  CHECK(w.pos(0).x == doctest::Approx(0.23).epsilon(1e-15));
  CHECK(w.pos(0).y == doctest::Approx(0.33).epsilon(1e-15));
  CHECK_THROWS_AS(w.set_action(0, 5), std::invalid_argument);
  CHECK_THROWS_AS(w.set_action(0, -1), std::invalid_argument);
}

TEST_CASE("envs: speed is clamped before the position update, only above max_speed") {
  MpeWorld w = make_simple_tag_world(1, 1, 0);
  w.set_pos(0, {-5.0, 0.0});
  w.set_pos(1, {5.0, 0.0});
  w.set_vel(0, {2.0, 0.0});   // 1.5 after damping: over the predator's 1.0
  w.set_vel(1, {1.6, 0.0});   // 1.2 after damping: under the prey's 1.3
  w.step();
  CHECK(w.vel(0).x == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(w.pos(0).x == doctest::Approx(-4.9).epsilon(1e-12));  // clamped speed * dt
  CHECK(w.vel(1).x == doctest::Approx(1.2).epsilon(1e-12));
  CHECK(w.pos(1).x == doctest::Approx(5.12).epsilon(1e-12));
}

TEST_CASE("envs: softplus contact force matches numpy's logaddexp") {
  CHECK(logaddexp0(0.0) == std::log(2.0));
  CHECK(logaddexp0(800.0) == 800.0);  // no overflow in exp
  CHECK(logaddexp0(-800.0) == 0.0);
  CHECK(logaddexp0(-30.0) == std::log1p(std::exp(-30.0)));
  CHECK(logaddexp0(30.0) == 30.0 + std::log1p(std::exp(-30.0)));
  CHECK(std::isnan(logaddexp0(std::numeric_limits<double>::quiet_NaN())));

  // Gap 0.01 between a predator and the prey still pushes (docs/mpe.md, "The world": about
  // 4.5e-6).
  MpeWorld w = make_simple_tag_world(1, 1, 0);
  w.set_pos(0, {0.0, 0.0});
  w.set_pos(1, {0.135, 0.0});
  const Vec2 f = w.contact_force(0, 1);
  CHECK(f.y == 0.0);
  CHECK(f.x < 0.0);  // pushes the predator away from the prey (towards -x)
  CHECK(-f.x == doctest::Approx(1e2 * 1e-3 * std::log1p(std::exp(-10.0))).epsilon(1e-9));
  CHECK(-f.x == doctest::Approx(4.54e-6).epsilon(1e-3));
  w.step();
  CHECK(w.last_force(0).x == f.x);
  CHECK(w.last_force(1).x == -f.x);
}

TEST_CASE("envs: coincident entities feel no contact force instead of NaN") {
  MpeWorld w = make_simple_tag_world(2, 1, 1);
  w.set_pos(0, {0.3, 0.3});
  w.set_pos(1, {0.3, 0.3});   // on top of predator 0
  w.set_pos(2, {0.35, 0.3});  // overlapping both
  w.set_pos(3, {-0.5, -0.5});
  CHECK(w.contact_force(0, 1) == Vec2{0.0, 0.0});
  const Vec2 f02 = w.contact_force(0, 2);
  CHECK(f02.x < -1.0);  // a real overlap: strong push
  w.step();
  for (int i = 0; i < 4; ++i) {
    CHECK(std::isfinite(w.pos(i).x));
    CHECK(std::isfinite(w.pos(i).y));
    CHECK(std::isfinite(w.vel(i).x));
  }
  // Both coincident predators feel only the prey's push (same for both), so they stay together.
  CHECK(w.pos(0) == w.pos(1));
  CHECK(w.pos(0).x < 0.3);
}

TEST_CASE("envs: collisions, team reward counting and the boundary penalty") {
  CHECK(tag_bound_penalty(0.0) == 0.0);
  CHECK(tag_bound_penalty(0.8999) == 0.0);
  CHECK(tag_bound_penalty(0.95) == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(tag_bound_penalty(1.0) == 1.0);  // exp(0)
  CHECK(tag_bound_penalty(1.2) == doctest::Approx(std::exp(0.4)).epsilon(1e-15));
  CHECK(tag_bound_penalty(3.0) == 10.0);  // capped

  MpeWorld w = make_simple_tag_world(2, 2, 1);
  w.set_pos(4, {5.0, 5.0});  // landmark out of the way
  // Exactly touching (distance == 0.075 + 0.05) is no collision: the test is strict.
  w.set_pos(0, {0.0, 0.0});
  w.set_pos(1, {-3.0, 0.0});
  w.set_pos(2, {0.125, 0.0});
  w.set_pos(3, {-3.0, 0.5});
  CHECK_FALSE(tag_is_collision(w, 0, 2));
  w.set_pos(2, {0.1249, 0.0});
  CHECK(tag_is_collision(w, 0, 2));

  // Prey 2 is caught by both predators, prey 3 by none but it is off-screen in x and y.
  w.set_pos(0, {-0.9, 0.1});
  w.set_pos(1, {-0.95, 0.05});
  w.set_pos(2, {-0.9, 0.02});
  w.set_pos(3, {-0.95, 1.2});
  std::array<double, 4> r{};
  tag_rewards(w, 2, 4, r);
  CHECK(r[0] == 20.0);
  CHECK(r[1] == 20.0);
  CHECK(r[2] == -20.0);  // |x| = 0.9 is the first value with a (zero) linear penalty
  CHECK(r[3] == doctest::Approx(-(0.95 - 0.9) * 10 - std::exp(2 * 1.2 - 2)).epsilon(1e-12));

  // Every predator counts all predator-prey contacts: 2 on prey 2, 1 on prey 3.
  w.set_pos(0, {0.0, 0.0});
  w.set_pos(1, {0.1, 0.0});
  w.set_pos(2, {0.05, 0.0});
  w.set_pos(3, {0.2, 0.0});
  tag_rewards(w, 2, 4, r);
  CHECK(r[0] == 30.0);
  CHECK(r[1] == 30.0);
  CHECK(r[2] == -20.0);
  CHECK(r[3] == -10.0);
}

TEST_CASE("envs: SPD preset dimensions and the episode limit") {
  MpeTagEnv env(spd_tag_preset(), 3);
  const EnvSpec& s = env.spec();
  CHECK(s.n_agents == 4);
  CHECK(s.n_actions == 5);
  CHECK(s.obs_dim == 12);
  CHECK(s.state_dim == 48);
  CHECK(s.episode_limit == 50);
  CHECK(env.world().size() == 5);

  std::vector<std::uint8_t> avail(20, 0);
  env.avail_actions(avail);
  for (auto a : avail) CHECK(a == 1);

  std::vector<float> obs(48), state(48);
  const std::array<int, 4> acts = {1, 2, 3, 4};
  for (int t = 1; t <= 50; ++t) {
    const StepResult r = env.step(acts);
    CHECK(r.terminated == (t == 50));
    CHECK(r.time_limit == (t == 50));
    CHECK(r.reward == static_cast<float>(env.agent_rewards()[0]));
  }
  // No velocities: the state is the four observations back to back, no padding.
  env.observations(obs);
  env.state(state);
  CHECK(obs == state);
  CHECK(obs[0] == static_cast<float>(env.world().vel(0).x));
  CHECK(obs[6] == static_cast<float>(env.world().pos(1).x - env.world().pos(0).x));
  CHECK_THROWS_AS(env.step(acts), std::logic_error);
  env.reset();
  CHECK(env.steps() == 0);
  CHECK_FALSE(env.step(acts).terminated);

  const MpeTagConfig v2 = simple_tag_v2_preset();
  CHECK(v2.num_landmarks == 2);
  CHECK(v2.episode_limit == 25);
  CHECK(MpeTagEnv(v2, 0).spec().episode_limit == 25);
  MpeTagEnv down(spd_tag_downstream_preset(), 3);
  CHECK(down.spec().n_agents == 4);
  CHECK(down.spec().state_dim == 48);
  CHECK(down.spec().episode_limit == 50);
}

TEST_CASE("envs: start states are uniform in PettingZoo's ranges") {
  MpeTagEnv env(simple_tag_v2_preset(), 11);
  double min_a = 1.0, max_a = -1.0, min_l = 1.0, max_l = -1.0;
  for (int e = 0; e < 200; ++e) {
    env.reset();
    for (int i = 0; i < 4; ++i) {
      CHECK(env.world().vel(i) == Vec2{0, 0});
      for (double c : {env.world().pos(i).x, env.world().pos(i).y}) {
        min_a = std::min(min_a, c);
        max_a = std::max(max_a, c);
      }
    }
    for (int l = 4; l < 6; ++l) {
      for (double c : {env.world().pos(l).x, env.world().pos(l).y}) {
        min_l = std::min(min_l, c);
        max_l = std::max(max_l, c);
      }
    }
  }
  CHECK(min_a >= -1.0);
  CHECK(max_a < 1.0);
  CHECK(min_a < -0.95);
  CHECK(max_a > 0.95);
  CHECK(min_l >= -0.9);
  CHECK(max_l < 0.9);
  CHECK(min_l < -0.8);
  CHECK(max_l > 0.8);
}

TEST_CASE("envs: learner prey executes the learner's action") {
  MpeTagEnv env(spd_tag_preset(), 5);
  for (int a = 0; a < 5; ++a) {
    const std::array<int, 4> acts = {0, 1, 2, a};
    env.step(acts);
    CHECK(env.last_world_actions()[3] == a);
    CHECK(env.last_world_actions()[1] == 1);
  }
}

TEST_CASE("envs: random prey draws uniform actions from the env generator") {
  MpeTagConfig c = spd_tag_preset();
  c.prey_control = PreyControl::Random;
  c.episode_limit = 100000;
  MpeTagEnv env(c, 9);
  CHECK(env.spec().n_agents == 3);  // the prey is not a learner agent
  CHECK(env.spec().state_dim == 36);
  std::array<int, 5> counts{};
  const std::array<int, 3> acts = {0, 0, 0};
  const int n = 10000;
  for (int t = 0; t < n; ++t) {
    env.step(acts);
    ++counts[static_cast<std::size_t>(env.last_world_actions()[3])];
  }
  for (int k = 0; k < 5; ++k) {
    INFO("action " << k << ": " << counts[static_cast<std::size_t>(k)]);
    CHECK(counts[static_cast<std::size_t>(k)] > n / 5 - 300);  // ~5 sigma
    CHECK(counts[static_cast<std::size_t>(k)] < n / 5 + 300);
  }
  const std::array<int, 4> four = {0, 0, 0, 0};
  CHECK_THROWS_AS(env.step(four), std::invalid_argument);
}

TEST_CASE("envs: downstream preset ignores the learner's prey action") {
  MpeTagEnv a(spd_tag_downstream_preset(), 21);
  MpeTagEnv b(spd_tag_downstream_preset(), 21);
  bool prey_moved_differently_from_learner = false;
  for (int t = 0; t < 40; ++t) {
    const std::array<int, 4> acts_a = {2, 3, 4, 0};
    const std::array<int, 4> acts_b = {2, 3, 4, 4};
    a.step(acts_a);
    b.step(acts_b);
    CHECK(a.last_world_actions()[3] == b.last_world_actions()[3]);
    prey_moved_differently_from_learner |= a.last_world_actions()[3] != 0;
    for (int i = 0; i < 5; ++i) CHECK(a.world().pos(i) == b.world().pos(i));
  }
  CHECK(prey_moved_differently_from_learner);
}

TEST_CASE("envs: scripted prey flees the nearest predator") {
  MpeWorld w = make_simple_tag_world(2, 1, 0);
  w.set_pos(0, {0.0, 0.0});
  w.set_pos(1, {2.0, 2.0});
  w.set_pos(2, {0.5, 0.1});
  CHECK(tag_flee_action(w, 2, 2) == 2);  // +x
  w.set_pos(2, {0.1, -0.5});
  CHECK(tag_flee_action(w, 2, 2) == 3);  // -y
  w.set_pos(2, {-0.4, 0.2});
  CHECK(tag_flee_action(w, 2, 2) == 1);  // -x
  w.set_pos(2, {1.9, 2.5});             // predator 1 is the nearest now
  CHECK(tag_flee_action(w, 2, 2) == 4);  // +y
  w.set_pos(2, {0.3, 0.3});
  CHECK(tag_flee_action(w, 2, 2) == 2);  // tie between +x and +y: the lower action
  w.set_pos(2, {0.0, 0.0});
  CHECK(tag_flee_action(w, 2, 2) == 0);  // on the predator: no direction

  MpeTagConfig c = spd_tag_preset();
  c.prey_control = PreyControl::Scripted;
  MpeTagEnv env(c, 4);
  const std::array<Vec2, 4> pos = {Vec2{0.0, 0.0}, Vec2{-0.8, 0.8}, Vec2{-0.8, -0.8}, Vec2{0.2, 0.1}};
  const std::array<Vec2, 4> vel{};
  const std::array<Vec2, 1> land = {Vec2{0.0, -0.9}};
  env.reset_to(pos, vel, land);
  const std::array<int, 3> idle = {0, 0, 0};
  for (int t = 0; t < 10; ++t) {
    const int expected = tag_flee_action(env.world(), 3, 3);
    env.step(idle);
    CHECK(env.last_world_actions()[3] == expected);
  }
  CHECK(env.world().pos(3).x > 0.6);  // ran along +x away from predator 0
}

TEST_CASE("envs: a seed fixes the episode, rng state round trip") {
  MpeTagConfig c = spd_tag_preset();
  c.prey_control = PreyControl::Random;
  c.prey_keeps_learner_slot = true;
  const auto run = [](MpeTagEnv& env) {
    std::vector<double> xs;
    const std::array<int, 4> acts = {1, 2, 3, 0};
    for (int t = 0; t < 20; ++t) {
      env.step(acts);
      for (int i = 0; i < 5; ++i) xs.push_back(env.world().pos(i).x);
    }
    return xs;
  };
  MpeTagEnv a(c, 42), b(c, 42), other(c, 43);
  CHECK(a.world().pos(0) == b.world().pos(0));
  CHECK_FALSE(a.world().pos(0) == other.world().pos(0));
  CHECK(run(a) == run(b));

  // Re-seeding reproduces the constructor's start state.
  MpeTagEnv c42(c, 42);
  c42.reset();
  CHECK_FALSE(c42.world().pos(0) == MpeTagEnv(c, 42).world().pos(0));
  c42.seed(42);
  c42.reset();
  CHECK(c42.world().pos(0) == MpeTagEnv(c, 42).world().pos(0));

  const std::string saved = a.rng_state();
  a.reset();
  const Vec2 first_start = a.world().pos(0);
  const std::vector<double> first = run(a);
  a.set_rng_state(saved);
  a.reset();
  CHECK(a.world().pos(0) == first_start);
  const std::vector<double> second = run(a);
  CHECK(first == second);

  // The state moves to another env: it continues the same stream.
  other.set_rng_state(saved);
  other.reset();
  CHECK(run(other) == first);

  CHECK_THROWS_AS(a.set_rng_state("not a generator"), std::invalid_argument);
  CHECK_THROWS_AS(a.set_rng_state(saved + " 17"), std::invalid_argument);
}

TEST_CASE("envs: validate names the invalid field and the factory throws its message") {
  for (const MpeTagConfig& ok : {simple_tag_v2_preset(), spd_tag_preset(),
                                  spd_tag_downstream_preset(), MpeTagConfig{}}) {
    CHECK(spd::test::problem_of(ok).empty());
  }
  const auto message = [](auto mutate) {
    MpeTagConfig c = spd_tag_preset();
    mutate(c);
    return spd::test::problem_of(c);
  };
  CHECK(message([](MpeTagConfig& c) { c.num_predators = 0; }).find("num_predators") != std::string::npos);
  CHECK(message([](MpeTagConfig& c) { c.num_prey = 0; }).find("num_prey") != std::string::npos);
  CHECK(message([](MpeTagConfig& c) { c.num_landmarks = -1; }).find("num_landmarks") != std::string::npos);
  CHECK(message([](MpeTagConfig& c) { c.episode_limit = 0; }).find("episode_limit") != std::string::npos);
  CHECK(message([](MpeTagConfig& c) { c.num_landmarks = 40; }).find("<= 32") != std::string::npos);
  CHECK(message([](MpeTagConfig& c) { c.prey_control = static_cast<PreyControl>(7); })
            .find("prey_control") != std::string::npos);

  MpeTagConfig bad = spd_tag_preset();
  bad.episode_limit = -3;
  try {
    (void)make_mpe_tag(bad, 1);
    FAIL("make_mpe_tag accepted an invalid config");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) == spd::test::problem_of(bad));
  }
  const auto env = make_mpe_tag(spd_tag_preset(), 1);
  CHECK(env->spec().state_dim == 48);
}

TEST_CASE("envs: step rejects wrong action counts and values") {
  MpeTagEnv env(spd_tag_preset(), 1);
  const std::array<int, 3> three = {0, 0, 0};
  const std::array<int, 4> bad = {0, 5, 0, 0};
  const std::array<int, 4> neg = {0, 0, -1, 0};
  CHECK_THROWS_AS(env.step(three), std::invalid_argument);
  CHECK_THROWS_AS(env.step(bad), std::invalid_argument);
  CHECK_THROWS_AS(env.step(neg), std::invalid_argument);
  CHECK(env.steps() == 0);
  std::vector<float> small(10);
  CHECK_THROWS_AS(env.observations(small), std::invalid_argument);
  CHECK_THROWS_AS(env.state(small), std::invalid_argument);
  const std::array<Vec2, 3> three_pos{};
  const std::array<Vec2, 4> four{};
  const std::array<Vec2, 1> one{};
  CHECK_THROWS_AS(env.reset_to(three_pos, four, one), std::invalid_argument);
  CHECK_THROWS_AS(env.reset_to(four, four, three_pos), std::invalid_argument);
}

TEST_CASE("envs: the synergy-graph nodes are the learner agents at their observed absolute positions") {
  spd::envs::MpeTagEnv env(spd::envs::spd_tag_preset(), 3);
  env.reset();
  const auto& s = env.spec();
  REQUIRE(env.synergy_nodes() == 4);
  std::vector<float> obs(static_cast<std::size_t>(s.n_agents * s.obs_dim)), pos(8);
  env.observations(obs);
  env.synergy_positions(obs, pos);
  for (int i = 0; i < 4; ++i) {
    CHECK(pos[static_cast<std::size_t>(2 * i)] == doctest::Approx(env.world().pos(i).x));
    CHECK(pos[static_cast<std::size_t>(2 * i + 1)] == doctest::Approx(env.world().pos(i).y));
  }
}
