// Episode storage, batch layout and masks, the replay buffer, epsilon schedule and acting.
#include <doctest/doctest.h>

#include <set>
#include <sstream>

#include "marl/controller.hpp"
#include "marl/episode.hpp"
#include "marl/runner.hpp"
#include "toy_env.hpp"

using namespace spd;

namespace {
marl::Episode make_episode(const envs::EnvSpec& s, int length, float tag, bool terminal) {
  marl::Episode e(s);
  e.length = length;
  for (int t = 0; t <= length; ++t) {
    for (int k = 0; k < s.n_agents * s.obs_dim; ++k) e.obs_at(t)[k] = tag + 0.01f * t;
    for (int k = 0; k < s.state_dim; ++k) e.state_at(t)[k] = -tag - 0.01f * t;
    for (int k = 0; k < s.n_agents * s.n_actions; ++k) e.avail_at(t)[k] = 1;
    for (int k = 0; k < s.n_agents; ++k) e.actions_at(t)[k] = (t + k) % s.n_actions;
  }
  for (int t = 0; t < length; ++t) e.reward[std::size_t(t)] = tag * 10 + t;
  if (terminal) e.terminated[std::size_t(length - 1)] = 1;
  return e;
}
}  // namespace

TEST_CASE("marl: batches are step-major, zero-padded, and masked after the terminal step") {
  const envs::EnvSpec s{2, 3, 2, 4, 5};
  const marl::Episode a = make_episode(s, 5, 1.0f, true), b = make_episode(s, 3, 2.0f, true);
  marl::Batch batch;
  marl::gather_batch({&a, &b}, batch);
  CHECK(batch.T == 5);
  CHECK(batch.B == 2);
  // obs row (t*B + b)*n + i
  CHECK(batch.obs[((2 * 2 + 1) * 2 + 1) * 2] == doctest::Approx(2.02f));
  CHECK(batch.obs[((4 * 2 + 1) * 2 + 0) * 2] == 0.0f);  // past b's end: padding
  CHECK(batch.state[(3 * 2 + 1) * 4] == doctest::Approx(-2.03f));  // b's final state is kept
  CHECK(batch.reward[1 * 2 + 1] == doctest::Approx(21.0f));
  const std::vector<float> mask_a{1, 1, 1, 1, 1}, mask_b{1, 1, 1, 0, 0};
  for (int t = 0; t < 5; ++t) {
    CHECK(batch.mask[std::size_t(t) * 2] == mask_a[std::size_t(t)]);
    CHECK(batch.mask[std::size_t(t) * 2 + 1] == mask_b[std::size_t(t)]);
  }
  CHECK(batch.terminated[2 * 2 + 1] == 1.0f);
}

TEST_CASE("marl: the replay buffer is FIFO, samples distinct episodes, and round-trips") {
  const envs::EnvSpec s{2, 3, 2, 4, 4};
  marl::ReplayBuffer buf(s, 3);
  for (int k = 0; k < 5; ++k) buf.insert(make_episode(s, 4, float(k), true));
  CHECK(buf.size() == 3);
  std::multiset<float> tags;
  for (int i = 0; i < 3; ++i) tags.insert(buf.at(i).reward[0] / 10.0f);
  CHECK(tags == std::multiset<float>{2.0f, 3.0f, 4.0f});  // the two oldest were replaced
  std::mt19937_64 rng(3);
  marl::Batch batch;
  for (int rep = 0; rep < 20; ++rep) {
    buf.sample(3, rng, batch);
    std::set<float> seen;
    for (int b = 0; b < 3; ++b) seen.insert(batch.reward[std::size_t(b)]);
    CHECK(seen.size() == 3);
  }
  CHECK_THROWS_WITH_AS(buf.sample(4, rng, batch), doctest::Contains("3 episodes stored, 4 requested"),
                       std::logic_error);
  std::stringstream io;
  buf.save(io);
  marl::ReplayBuffer back(s, 3);
  back.load(io);
  REQUIRE(back.size() == 3);
  for (int i = 0; i < 3; ++i) CHECK(back.at(i).reward == buf.at(i).reward);
  back.insert(make_episode(s, 4, 9.0f, true));  // the insertion position survived the round trip
  buf.insert(make_episode(s, 4, 9.0f, true));
  for (int i = 0; i < 3; ++i) CHECK(back.at(i).reward == buf.at(i).reward);
  marl::ReplayBuffer other(s, 4);
  std::stringstream io2;
  buf.save(io2);
  CHECK_THROWS_WITH_AS(other.load(io2), doctest::Contains("capacity"), std::runtime_error);
  std::stringstream cut(io.str().substr(0, io.str().size() / 2));
  CHECK_THROWS_AS(back.load(cut), std::runtime_error);
}

TEST_CASE("marl: epsilon decays linearly in environment steps and then stays flat") {
  const marl::EpsilonSchedule e{1.0, 0.05, 100000};
  CHECK(e.at(0) == doctest::Approx(1.0));
  CHECK(e.at(50000) == doctest::Approx(0.525));
  CHECK(e.at(100000) == doctest::Approx(0.05));
  CHECK(e.at(400000) == doctest::Approx(0.05));
  CHECK(marl::EpsilonSchedule{1.0, 0.05, 0}.at(0) == doctest::Approx(0.05));
}

TEST_CASE("marl: acting respects availability, explores uniformly at epsilon 1, records pymarl's layout") {
  test::CueGame env(2, 4, 11);
  const envs::EnvSpec& s = env.spec();
  const marl::AgentInputLayout layout{s.obs_dim, s.n_actions, s.n_agents, true, true};
  marl::RnnAgent agent(layout.size(), 8, s.n_actions);
  std::mt19937_64 rng(5);
  agent.reset_parameters(rng);
  marl::Controller ctl(s, layout, 8);
  marl::Episode ep(s);
  std::vector<int> counts(3, 0);
  for (int k = 0; k < 300; ++k) {
    marl::RolloutOptions opt;
    opt.epsilon = 1.0;
    CHECK(marl::run_episode(env, agent, ctl, opt, rng, ep) == 4);
    CHECK(ep.length == 4);
    CHECK(ep.terminated[3] == 1);  // time-limit ends are terminal by default
    for (int t = 0; t <= 4; ++t) {
      CHECK(ep.actions_at(t)[0] != 0);  // agent 0 never takes its unavailable action
      counts[std::size_t(ep.actions_at(t)[1])]++;
    }
  }
  for (int c : counts) CHECK(c == doctest::Approx(500).epsilon(0.15));
  marl::RolloutOptions boot;
  boot.bootstrap_time_limit = true;
  marl::run_episode(env, agent, ctl, boot, rng, ep);
  CHECK(ep.terminated[3] == 0);
  // Greedy acting is deterministic for the same weights and observations.
  marl::Episode e1(s), e2(s);
  test::CueGame g1(2, 4, 99), g2(2, 4, 99);
  marl::run_episode(g1, agent, ctl, {}, rng, e1);
  marl::run_episode(g2, agent, ctl, {}, rng, e2);
  CHECK(e1.actions == e2.actions);
}
