// The QMIX learner (QMIX's and QPLEX's mixer): TD(lambda) targets, the loss gradient, learning
// a cooperative game, and a resumed trainer continuing exactly as an uninterrupted one.
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>

#include "marl/qmix_learner.hpp"
#include "marl/trainer.hpp"
#include "tiny_qmix.hpp"
#include "toy_env.hpp"

using namespace spd;

TEST_CASE("marl: TD(lambda) targets equal the forward-view lambda-return") {
  const int T = 6, B = 1;
  const double gamma = 0.9;
  std::vector<float> r{1, -2, 0.5f, 3, 0, 1}, term{0, 0, 0, 0, 0, 1}, mask(6, 1.0f), out;
  std::vector<float> qbar{0.3f, -1.0f, 2.0f, 0.7f, 1.5f, -0.4f, 9.0f};
  for (double lambda : {0.0, 0.6, 1.0}) {
    marl::td_lambda_targets(r, term, mask, qbar.data(), T, B, gamma, lambda, out);
    for (int t = 0; t < T; ++t) {
      const int L = T;  // the episode ends (terminal) after step L-1
      auto n_step = [&](int n) {
        double g = 0.0, disc = 1.0;
        for (int k = 0; k < n && t + k < L; ++k, disc *= gamma) g += disc * r[std::size_t(t + k)];
        if (t + n < L) g += disc * qbar[std::size_t(t + n)];
        return g;
      };
      double expect = 0.0, w = 1.0;
      for (int n = 1; n < L - t; ++n, w *= lambda) expect += (1.0 - lambda) * w * n_step(n);
      expect += w * n_step(L - t);
      CHECK(out[std::size_t(t)] == doctest::Approx(expect).epsilon(1e-5));
    }
  }
  // Non-terminated (bootstrapped) episodes take the last value as G_T.
  std::vector<float> no_term(6, 0.0f);
  marl::td_lambda_targets(r, no_term, mask, qbar.data(), T, B, gamma, 1.0, out);
  double mc = qbar[6];
  for (int t = T - 1; t >= 0; --t) mc = r[std::size_t(t)] + gamma * mc;
  CHECK(out[0] == doctest::Approx(mc).epsilon(1e-5));
}

namespace {
// tiny_qmix's widths with a narrower hypernetwork, a larger batch and buffer, and the default
// target cadence.
marl::QmixConfig tiny_config() {
  marl::QmixConfig c = spd::test::tiny_qmix();
  c.hypernet_embed = 6;
  c.batch_size = 4;
  c.buffer_size = 50;
  c.target_update_interval = marl::QmixConfig{}.target_update_interval;
  return c;
}

marl::Batch collect(envs::MultiAgentEnv& env, const marl::QmixLearner& learner, int episodes, std::uint64_t seed,
                    int hidden, double epsilon = 0.5) {
  std::mt19937_64 rng(seed);
  marl::Controller ctl(env.spec(), learner.layout(), hidden);
  std::vector<marl::Episode> eps(static_cast<std::size_t>(episodes), marl::Episode(env.spec()));
  std::vector<const marl::Episode*> ptr;
  for (auto& e : eps) {
    marl::RolloutOptions o;
    o.epsilon = epsilon;
    marl::run_episode(env, learner.agent(), ctl, o, rng, e);
    e.reward[0] += 0.5f;  // non-trivial targets
    ptr.push_back(&e);
  }
  marl::Batch b;
  marl::gather_batch(ptr, b);
  return b;
}

struct GradientCheck {
  int checked = 0, bad = 0, kinked = 0;
};

// Central differences of the learner's loss in 4 random entries of every parameter that
// `include` accepts, against the gradient compute_gradients left there.
template <class Include>
GradientCheck check_loss_gradient(marl::QmixLearner& learner, const marl::Batch& batch, Include include) {
  learner.compute_gradients(batch);
  std::mt19937_64 pick(3);
  GradientCheck out;
  for (nn::Parameter* p : learner.parameters()) {
    if (!include(p->name)) continue;
    const nn::Matrix g = p->grad;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Index i = std::uniform_int_distribution<Eigen::Index>(0, p->value.size() - 1)(pick);
      float& w = p->value.data()[i];
      const float w0 = w;
      auto central = [&](float h) {
        w = w0 + h;
        const double lp = learner.compute_gradients(batch).loss;
        w = w0 - h;
        const double lm = learner.compute_gradients(batch).loss;
        w = w0;
        return (lp - lm) / (2.0 * double(h));
      };
      // ReLU, |.| and the double-Q argmax make the loss piecewise smooth: where two step sizes
      // disagree, a kink lies within reach and the entry is not a fair test.
      const double fd = central(2e-3f), fd_half = central(1e-3f), an = g.data()[i];
      auto close = [](double x, double y, double rel) {
        return std::abs(x - y) <= rel * std::max(std::abs(x), std::abs(y)) + 2e-4;
      };
      if (!close(fd, fd_half, 5e-3)) {
        ++out.kinked;
        continue;
      }
      ++out.checked;
      if (!close(fd, an, 2e-2)) {
        ++out.bad;
        MESSAGE(p->name << "[" << i << "]: analytic " << an << " vs finite difference " << fd);
      }
    }
  }
  MESSAGE(out.checked << " entries checked, " << out.kinked << " skipped near a kink");
  return out;
}

bool any_name(const std::string&) { return true; }
bool attention_head(const std::string& name) { return name.find("si_weight") != std::string::npos; }

}  // namespace

TEST_CASE("marl: the QMIX loss gradient matches finite differences through mixer, GRU and fc layers") {
  test::CueGame env(3, 4, 7);
  const marl::QmixConfig cfg = tiny_config();
  marl::QmixLearner learner(env.spec(), cfg, 42);
  // Make the online networks differ from the targets, as after some training.
  for (nn::Parameter* p : learner.parameters()) p->value *= 1.3f;
  const marl::Batch batch = collect(env, learner, 4, 1, cfg.rnn_hidden_dim);
  const GradientCheck c = check_loss_gradient(learner, batch, any_name);
  CHECK(c.checked >= 40);
  CHECK(c.kinked <= c.checked / 5);
  CHECK(c.bad == 0);
}

TEST_CASE("marl: the QPLEX loss gradient matches finite differences (the advantage's gradient stopped)") {
  test::CueGame env(3, 4, 7);
  marl::QmixConfig cfg = tiny_config();
  cfg.mixer = marl::MixerKind::Qplex;
  cfg.qplex_kernels = 2;
  cfg.qplex_adv_embed = 6;
  marl::QmixLearner learner(env.spec(), cfg, 42);
  for (nn::Parameter* p : learner.parameters()) p->value *= 1.3f;
  // pymarl2 stops the gradient of A_i = w_i (Q_i - max Q_i), so the loss's true derivative
  // differs from the learner's wherever A != 0 - except in the attention heads, which A does not
  // depend on. Greedy episodes make every A zero (and keep it zero under small changes), so there
  // the whole gradient is checked; exploring ones check the heads, which then learn.
  SUBCASE("greedy episodes: every parameter") {
    const marl::Batch batch = collect(env, learner, 4, 1, cfg.rnn_hidden_dim, 0.0);
    const GradientCheck c = check_loss_gradient(learner, batch, any_name);
    CHECK(c.checked >= 60);
    CHECK(c.kinked <= c.checked / 5);
    CHECK(c.bad == 0);
    for (nn::Parameter* p : learner.parameters())
      if (attention_head(p->name)) CHECK(p->grad.isZero(0));
  }
  SUBCASE("exploring episodes: the attention heads") {
    const marl::Batch batch = collect(env, learner, 4, 1, cfg.rnn_hidden_dim, 1.0);
    const GradientCheck c = check_loss_gradient(learner, batch, attention_head);
    CHECK(c.checked >= 30);
    CHECK(c.kinked <= c.checked / 5);
    CHECK(c.bad == 0);
    double head_grad = 0.0;
    for (nn::Parameter* p : learner.parameters())
      if (attention_head(p->name)) head_grad += p->grad.squaredNorm();
    CHECK(head_grad > 1e-8);
  }
}

TEST_CASE("marl: QMIX and QPLEX learn a cooperative cue game far above random play") {
  marl::QmixConfig cfg = tiny_config();
  cfg.rnn_hidden_dim = 16;
  cfg.batch_size = 16;
  cfg.buffer_size = 400;
  cfg.lr = 5e-3;
  cfg.epsilon_anneal_time = 1500;
  cfg.target_update_interval = 20;
  for (const marl::MixerKind mixer : {marl::MixerKind::Qmix, marl::MixerKind::Qplex}) {
    const bool qplex = mixer == marl::MixerKind::Qplex;
    CAPTURE(qplex);
    cfg.mixer = mixer;
    marl::QmixTrainer trainer(std::make_unique<test::CueGame>(2, 3, 1), std::make_unique<test::CueGame>(2, 3, 2), cfg,
                              9);
    const double before = trainer.test(100).return_mean;
    while (trainer.episodes() < 900) trainer.train_episode();
    const marl::TestInfo after = trainer.test(100);
    MESSAGE(std::string(qplex ? "QPLEX" : "QMIX") << ": greedy return before " << before << ", after " << after.return_mean
                                       << " (max 3, random ~0.33)");
    CHECK(after.return_mean >= 2.7);
    CHECK(trainer.learner().updates() == 900 - 16 + 1);
  }
}

TEST_CASE("marl: a trainer restored from a checkpoint continues exactly as an uninterrupted one") {
  marl::QmixConfig cfg = tiny_config();
  cfg.target_update_interval = 7;
  cfg.epsilon_anneal_time = 200;
  SUBCASE("QMIX") {}
  SUBCASE("QPLEX") { cfg.mixer = marl::MixerKind::Qplex; }
  auto make = [&] {
    return std::make_unique<marl::QmixTrainer>(std::make_unique<test::CueGame>(2, 3, 5),
                                               std::make_unique<test::CueGame>(2, 3, 6), cfg, 17);
  };
  auto a = make();
  for (int k = 0; k < 30; ++k) a->train_episode();
  a->test(5);
  std::stringstream mid;
  a->save(mid);
  for (int k = 0; k < 30; ++k) a->train_episode();
  const double a_test = a->test(5).return_mean;

  auto b = make();
  b->load(mid);
  for (int k = 0; k < 30; ++k) b->train_episode();
  const double b_test = b->test(5).return_mean;
  std::stringstream sa, sb;
  a->save(sa);
  b->save(sb);
  CHECK(a->t_env() == b->t_env());
  CHECK(a_test == b_test);
  CHECK(sa.str() == sb.str());  // weights, optimiser, buffer, generators: bit for bit

  auto c = make();
  std::stringstream cut(mid.str().substr(0, mid.str().size() - 100));
  CHECK_THROWS_AS(c->load(cut), std::runtime_error);
}
