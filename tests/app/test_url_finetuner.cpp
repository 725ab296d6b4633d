// Downstream fine-tuning: the selection phase (round robin, EMA scores of greedy tests, the
// choice at candidate 0's turn after judge_t, epsilon restarting from judge_t), starting from
// pretrained learners, and a restored finetuner continuing exactly.
#include <doctest/doctest.h>

#include <sstream>

#include "temp_dir.hpp"
#include "tiny_qmix.hpp"
#include "toy_env.hpp"
#include "url/finetuner.hpp"

using namespace spd;

namespace {
marl::QmixConfig finetune_qmix() {
  marl::QmixConfig c = test::tiny_qmix();
  c.epsilon_anneal_time = 100;
  return c;
}
url::FinetuneConfig tiny_finetune() {
  url::FinetuneConfig f;
  f.from = "pretrained";  // only validated for being non-empty with a skill
  f.judge_t = 40;
  f.select_epsilon_start = 0.2;
  f.select_epsilon_finish = 0.1;
  f.select_epsilon_anneal_time = 40;
  return f;
}
std::unique_ptr<url::Finetuner> make(std::vector<int> labels, std::uint64_t seed = 3) {
  return std::make_unique<url::Finetuner>(std::make_unique<test::CueGame>(2, 5, 1), std::make_unique<test::CueGame>(2, 5, 2),
                                          finetune_qmix(), tiny_finetune(), std::move(labels), seed);
}
std::string saved(const url::Finetuner& f) {
  std::ostringstream out;
  f.save(out);
  return out.str();
}
}  // namespace

TEST_CASE("url: one candidate trains from the start with the main epsilon schedule") {
  auto f = make({-1});
  CHECK_FALSE(f->selecting());
  CHECK(f->chosen() == 0);
  CHECK(f->epsilon() == doctest::Approx(1.0));
  int trained = 0;
  for (int e = 0; e < 4; ++e) {
    const url::FinetuneEpisode ep = f->train_episode();
    CHECK(ep.candidate == 0);
    CHECK(ep.steps == 5);
    CHECK_FALSE(ep.chose_now);
    trained += ep.trained ? 1 : 0;
  }
  CHECK(trained == 3);  // from the second episode on (batch 2)
  CHECK(f->updates() == 3);
  CHECK(f->epsilon() == doctest::Approx(1.0 - 0.95 * 20.0 / 100.0));
  const auto tests = f->test(3);
  REQUIRE(tests.size() == 1);
  CHECK(tests[0].episodes == 3);
  CHECK(f->scores()[0] == 0.0);  // scores only move while selecting
}

TEST_CASE("url: selection plays candidates in turn, scores greedy tests, keeps the best after judge_t") {
  auto f = make({4, 7, 9});
  CHECK(f->selecting());
  CHECK(f->label(1) == 7);
  CHECK(f->epsilon() == doctest::Approx(0.2));
  const auto t0 = f->test(4);
  REQUIRE(t0.size() == 3);
  for (const url::CandidateTest& t : t0) CHECK(f->scores()[std::size_t(t.candidate)] == doctest::Approx(0.2 * t.return_mean));
  std::vector<double> before = f->scores();
  for (int e = 0; e < 6; ++e) {  // 30 steps < judge_t = 40
    const url::FinetuneEpisode ep = f->train_episode();
    CHECK(ep.candidate == e % 3);
    CHECK_FALSE(ep.chose_now);
  }
  CHECK(f->epsilon() == doctest::Approx(0.2 - 0.1 * 30.0 / 40.0));
  const auto t1 = f->test(4);
  for (const url::CandidateTest& t : t1)
    CHECK(f->scores()[std::size_t(t.candidate)] ==
          doctest::Approx(0.8 * before[std::size_t(t.candidate)] + 0.2 * t.return_mean));
  const int leader = f->leader();
  for (int k = 0; k < 3; ++k) CHECK(f->scores()[std::size_t(k)] <= f->scores()[std::size_t(leader)]);
  // t_env 30 -> 45 with candidates 0, 1, 2: still selecting (the choice waits for candidate 0's turn).
  for (int e = 0; e < 3; ++e) CHECK_FALSE(f->train_episode().chose_now);
  CHECK(f->selecting());
  CHECK(f->t_env() == 45);
  const url::FinetuneEpisode chosen = f->train_episode();
  CHECK(chosen.chose_now);
  CHECK(chosen.candidate == leader);
  CHECK(f->chosen() == leader);
  CHECK_FALSE(f->selecting());
  // Phase 2 exploration restarts at qmix.epsilon_start, measured from judge_t.
  CHECK(f->epsilon() == doctest::Approx(1.0 - 0.95 * (50.0 - 40.0) / 100.0));
  CHECK_THROWS_AS(f->learner((leader + 1) % 3), std::logic_error);
  for (int e = 0; e < 3; ++e) CHECK(f->train_episode().candidate == leader);
  CHECK(f->test(2).size() == 1);
}

TEST_CASE("url: a learner starts from a pretrained one's agent, and optionally its mixer and Adam state") {
  envs::EnvSpec spec = test::CueGame(2, 5, 1).spec();
  marl::QmixLearner source(spec, finetune_qmix(), 5);
  std::ostringstream blob;
  source.save(blob);
  auto same = [](const nn::ParameterList& a, const nn::ParameterList& b) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i]->value != b[i]->value) return false;
    return true;
  };
  auto state = [](const marl::QmixLearner& l) {
    std::ostringstream s;
    l.save(s);
    return s.str();
  };
  {
    marl::QmixLearner l(spec, finetune_qmix(), 6);
    std::istringstream in(blob.str());
    l.start_from(in, false, false);
    CHECK(same(l.agent().parameters(), source.agent().parameters()));
    CHECK_FALSE(same(l.mixer_parameters(), source.mixer_parameters()));
  }
  {
    marl::QmixLearner l(spec, finetune_qmix(), 6);
    std::istringstream in(blob.str());
    l.start_from(in, true, true);
    CHECK(same(l.agent().parameters(), source.agent().parameters()));
    CHECK(same(l.mixer_parameters(), source.mixer_parameters()));
    CHECK(state(l) == state(source));  // agent, mixer, both targets, optimiser: all equal
  }
  {
    marl::QmixConfig wide = finetune_qmix();
    wide.rnn_hidden_dim = 16;
    marl::QmixLearner l(spec, wide, 6);
    std::istringstream in(blob.str());
    CHECK_THROWS(l.start_from(in, false, false));  // shapes differ: an error, not a partial load
  }
}

TEST_CASE("url: a restored finetuner continues exactly as the uninterrupted one") {
  auto a = make({0, 1, 2});
  a->test(2);
  for (int e = 0; e < 5; ++e) a->train_episode();
  auto b = make({0, 1, 2}, 99);  // another seed: everything must come from the checkpoint
  {
    std::istringstream in(saved(*a));
    b->load(in);
  }
  CHECK(saved(*b) == saved(*a));
  for (int e = 0; e < 8; ++e) {
    if (e == 3) CHECK(a->test(2)[0].return_mean == b->test(2)[0].return_mean);
    const url::FinetuneEpisode x = a->train_episode(), y = b->train_episode();
    CHECK(x.candidate == y.candidate);
    CHECK(x.env_return == y.env_return);
    CHECK(x.chose_now == y.chose_now);
  }
  CHECK(a->chosen() >= 0);  // the restored pair passed the choice together
  CHECK(saved(*b) == saved(*a));
  auto c = make({0, 1});
  std::istringstream in(saved(*a));
  CHECK_THROWS_WITH(c->load(in), doctest::Contains("candidate teams"));
}

TEST_CASE("url: finetune configuration errors name the key") {
  url::FinetuneConfig f;
  CHECK(spd::test::problem_of(f).empty());
  f.skill = 2;
  CHECK(spd::test::problem_of(f).find("finetune.from") != std::string::npos);
  f = {};
  f.reward_alpha = 1.0;
  CHECK(spd::test::problem_of(f).find("finetune.reward_alpha") != std::string::npos);
  f = {};
  f.load_mixer = true;
  CHECK(spd::test::problem_of(f).find("finetune.load_mixer") != std::string::npos);
  f = {};
  f.select_epsilon_start = 1.5;
  CHECK(spd::test::problem_of(f).find("finetune.select_epsilon_start") != std::string::npos);
  CHECK_FALSE(f.is_valid());
  CHECK_THROWS_WITH_AS(f.validate(), doctest::Contains("finetune.select_epsilon_start"), std::invalid_argument);
}
