// DIAYN: the discriminator's gradients, training and checkpoints; the floored and the paper's
// rewards; the once-per-episode update from the shared cache.
#include <doctest/doctest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <vector>

#include "nn_test_util.hpp"
#include "url/diayn_reward.hpp"
#include "url/discriminator.hpp"
#include "index_cast.hpp"

using namespace spd::url;
using spd::nn::Matrix;

namespace {

using spd::test::sz;

// `per_class` samples of each of `classes` clusters in `dim` dimensions: class y is centred
// at +-spread on coordinate y % dim (sign by y / dim), with N(0, 0.1) noise.
void clusters(std::mt19937_64& rng, int classes, int per_class, int dim, double spread, Matrix& x, std::vector<int>& y) {
  std::normal_distribution<double> noise(0.0, 0.1);
  x.resize(classes * per_class, dim);
  y.clear();
  for (int c = 0; c < classes; ++c)
    for (int i = 0; i < per_class; ++i) {
      const int r = c * per_class + i;
      for (int d = 0; d < dim; ++d) x(r, d) = float(noise(rng));
      x(r, c % dim) += float((c / dim) % 2 == 0 ? spread : -spread);
      y.push_back(c);
    }
}

double mean_log_q(const Discriminator& d, const Matrix& x, const std::vector<int>& y) {
  const auto lp = d.log_prob(x, y);
  return std::accumulate(lp.begin(), lp.end(), 0.0) / double(lp.size());
}

UrlConfig diayn_config(int skills) {
  UrlConfig c;
  c.algorithm = Algorithm::Diayn;
  c.skills = skills;
  c.disc_hidden = 32;
  c.disc_batch = 20;
  c.cache_size = 100;
  c.disc_lr = 1e-2;
  return c;
}

}  // namespace

TEST_CASE("url: log-softmax is stable for huge logits and normalised") {
  Matrix logits(2, 3);
  logits << 1000.0f, 0.0f, -1000.0f, 1.0f, 2.0f, 3.0f;
  Matrix out;
  log_softmax_rows(logits, out);
  CHECK(out(0, 0) == doctest::Approx(0.0));
  CHECK(out(0, 1) == doctest::Approx(-1000.0));
  CHECK(std::isfinite(out(0, 2)));
  double s = 0;
  for (int j = 0; j < 3; ++j) s += std::exp(double(out(1, j)));
  CHECK(s == doctest::Approx(1.0));
  CHECK(out(1, 2) == doctest::Approx(3.0 - std::log(std::exp(1.0) + std::exp(2.0) + std::exp(3.0))));
}

TEST_CASE("url: discriminator gradients match finite differences; initialisation is Xavier with zero biases") {
  std::mt19937_64 rng(17);
  Discriminator d(3, 4, 6, 1e-3, rng);
  Matrix x = spd::test::formula(7, 3, 1.3, 0.2);
  const std::vector<int> y = {0, 1, 2, 3, 1, 2, 0};
  d.loss_and_gradients(x, y);
  auto loss = [&] { return -mean_log_q(d, x, y); };
  for (auto* p : d.parameters()) {
    CAPTURE(p->name);
    const Matrix analytic = p->grad;
    CHECK(analytic.cwiseAbs().maxCoeff() > 0.0f);
    CHECK(spd::test::gradient_mismatches(p->value, analytic, loss, true, 1e-2f, 2e-2, 2e-4) == 0);
  }
  // Loss and its value agree.
  CHECK(d.loss_and_gradients(x, y) == doctest::Approx(loss()).epsilon(1e-6));

  std::mt19937_64 r2(1);
  Discriminator big(8, 10, 256, 3e-4, r2);
  const auto ps = big.parameters();
  const double a1 = std::sqrt(6.0 / (8 + 256)), a2 = std::sqrt(6.0 / (256 + 256));
  CHECK(ps[0]->value.cwiseAbs().maxCoeff() <= a1);
  CHECK(ps[0]->value.cwiseAbs().maxCoeff() > 0.95 * a1);
  CHECK(ps[2]->value.cwiseAbs().maxCoeff() <= a2);
  CHECK(ps[2]->value.cwiseAbs().maxCoeff() > 0.95 * a2);
  CHECK(ps[1]->value.cwiseAbs().maxCoeff() == 0.0f);
  CHECK(ps[5]->value.cwiseAbs().maxCoeff() == 0.0f);
  // Variance of U(-a, a) is a^2 / 3.
  const double var = ps[2]->value.cast<double>().array().square().mean();
  CHECK(var == doctest::Approx(a2 * a2 / 3).epsilon(0.03));
}

TEST_CASE("url: the discriminator learns to separate well-separated skills (log q -> 0)") {
  std::mt19937_64 rng(3);
  Matrix x;
  std::vector<int> y;
  clusters(rng, 5, 40, 8, 3.0, x, y);
  Discriminator d(8, 5, 64, 3e-3, rng);
  const double before = mean_log_q(d, x, y);
  const double last = d.fit(x, y, 200, 64, rng);
  const double after = mean_log_q(d, x, y);
  CHECK(before < -0.5);
  CHECK(after > -0.02);
  CHECK(last < 0.05);
  CHECK(d.steps_taken() == 200);
  // The DSR of the reference: the geometric mean probability of the true skill.
  CHECK(std::exp(after) > 0.98);
  Matrix lp;
  d.log_probs(x, lp);
  CHECK(lp.rows() == 200);
  CHECK(lp.cols() == 5);
}

TEST_CASE("url: a discriminator checkpoint restores weights and Adam state") {
  std::mt19937_64 rng(4);
  Matrix x;
  std::vector<int> y;
  clusters(rng, 3, 10, 4, 1.0, x, y);
  Discriminator a(4, 3, 16, 1e-2, rng);
  a.fit(x, y, 5, 10, rng);
  std::stringstream s;
  a.save(s);
  std::mt19937_64 other(99);
  Discriminator b(4, 3, 16, 1e-2, other);
  b.load(s);
  CHECK(mean_log_q(a, x, y) == mean_log_q(b, x, y));
  a.fit_step(x, y);
  b.fit_step(x, y);  // same moments and step count, so the same update
  CHECK(mean_log_q(a, x, y) == mean_log_q(b, x, y));
  CHECK(b.steps_taken() == 6);
  Discriminator c(4, 3, 8, 1e-2, other);
  std::stringstream s2;
  a.save(s2);
  CHECK_THROWS_AS(c.load(s2), std::runtime_error);
  CHECK_THROWS_AS(a.fit_step(x, std::vector<int>(sz(x.rows()), 3)), std::invalid_argument);
}

TEST_CASE("url: DIAYN rewards: floored max(log q, 10 log(1/Z)) and the paper's log q - log p(z)") {
  const int Z = 2, n = 2;
  UrlConfig c = diayn_config(Z);
  c.beta_r = 3.0;
  std::mt19937_64 rng(7);
  DiaynDiscriminatorReward r(c, n, rng);
  // Skill 0 lives near (+4, ...), skill 1 near (-4, ...).
  std::normal_distribution<double> noise(0.0, 0.1);
  auto feature = [&](int skill) {
    std::vector<float> f(4);
    for (auto& v : f) v = float(noise(rng));
    f[0] += skill == 0 ? 4.0f : -4.0f;
    return f;
  };
  for (int i = 0; i < 100; ++i) r.observe(i % 2, feature(i % 2));
  for (int e = 0; e < 300; ++e) r.end_of_episode(rng);
  REQUIRE(r.discriminator()->steps_taken() == 300);

  // A segment of skill 0 with two steps on skill 1's side: those are floored.
  std::vector<float> seg;
  for (int t = 0; t < 4; ++t) {
    const auto f = feature(t < 2 ? 0 : 1);
    seg.insert(seg.end(), f.begin(), f.end());
  }
  for (int t = 2; t < 4; ++t) seg[sz(4 * t)] -= 20.0f;  // far out, so log q(0 | s) is very negative
  const Matrix xs = Eigen::Map<const Matrix>(seg.data(), 4, 4);
  const auto logq = r.discriminator()->log_prob(xs, std::vector<int>(4, 0));
  const double floor = 10.0 * std::log(0.5);
  REQUIRE(logq[0] > -0.05);
  REQUIRE(logq[3] < floor);

  std::vector<float> rewards(4);
  std::mt19937_64 g(1);
  const auto info = r.segment_rewards(0, SegmentView{4, n, seg.data()}, rewards, g);
  CHECK(info.rewarded);
  CHECK(info.nearest_skill == -1);
  CHECK(info.d_sp == doctest::Approx(std::accumulate(logq.begin(), logq.end(), 0.0) / 4));
  double total = 0;
  for (int t = 0; t < 4; ++t) {
    CHECK(rewards[sz(t)] == doctest::Approx(3.0 * std::max(logq[sz(t)], floor)).epsilon(1e-6));
    total += rewards[sz(t)];
  }
  CHECK(rewards[3] == doctest::Approx(3.0 * floor));
  CHECK(info.pseudo_return == doctest::Approx(total));

  std::stringstream s;
  r.save(s);
  UrlConfig paper = c;
  paper.diayn_reward = DiaynReward::Paper;
  DiaynDiscriminatorReward p(paper, n);
  p.load(s);
  const auto ip = p.segment_rewards(0, SegmentView{4, n, seg.data()}, rewards, g);
  for (int t = 0; t < 4; ++t)
    CHECK(rewards[sz(t)] == doctest::Approx(3.0 * (logq[sz(t)] + std::log(2.0))).epsilon(1e-6));
  CHECK(rewards[0] > 0.0f);  // log q ~ 0 beats the uniform prior
  CHECK(ip.d_sp == doctest::Approx(info.d_sp));
}

TEST_CASE("url: DIAYN trains once per episode on disc_batch cached pairs, only once the cache holds them") {
  const int n = 2;
  UrlConfig c = diayn_config(3);
  c.cache_size = 30;
  DiaynDiscriminatorReward r(c, n);
  CHECK(r.discriminator() == nullptr);
  std::mt19937_64 rng(2);
  std::vector<float> f = {0.1f, 0.2f, 0.3f, 0.4f};
  for (int i = 0; i < 19; ++i) r.observe(i % 3, f);
  r.end_of_episode(rng);
  REQUIRE(r.discriminator() != nullptr);  // initialised from the first generator it saw
  CHECK(r.discriminator()->steps_taken() == 0);
  CHECK(std::isnan(r.last_loss()));
  r.observe(0, f);
  r.end_of_episode(rng);
  CHECK(r.discriminator()->steps_taken() == 1);
  CHECK(std::isfinite(r.last_loss()));
  for (int i = 0; i < 40; ++i) r.observe(2, f);
  CHECK(r.cache().size() == 30);  // FIFO of capacity cache_size
  CHECK(r.cache().label(0) == 2);
  CHECK_THROWS_AS(r.observe(3, f), std::out_of_range);
}

TEST_CASE("url: DIAYN is deterministic for a fixed seed and survives a checkpoint mid-run") {
  const int n = 2;
  const UrlConfig c = diayn_config(3);
  auto run = [&](DiaynDiscriminatorReward& r, std::mt19937_64& rng, int episodes) {
    std::uniform_real_distribution<double> U(-1, 1);
    std::vector<float> seg(8);
    std::vector<float> rewards(2);
    std::vector<float> out;
    for (int e = 0; e < episodes; ++e) {
      const int z = e % 3;
      for (auto& v : seg) v = float(U(rng) + z);
      r.observe(z, std::span<const float>(seg.data(), 4));
      r.observe(z, std::span<const float>(seg.data() + 4, 4));
      r.prepare(rng);
      r.segment_rewards(z, SegmentView{2, n, seg.data()}, rewards, rng);
      out.insert(out.end(), rewards.begin(), rewards.end());
      r.end_of_episode(rng);
    }
    return out;
  };
  DiaynDiscriminatorReward a(c, n), b(c, n);
  std::mt19937_64 ga(11), gb(11);
  const auto ra = run(a, ga, 30);
  const auto rb = run(b, gb, 30);
  CHECK(ra == rb);
  // Checkpoint at episode 30, continue both.
  std::stringstream s;
  a.save(s);
  DiaynDiscriminatorReward d(c, n);
  d.load(s);
  std::mt19937_64 gd = ga;
  CHECK(run(a, ga, 10) == run(d, gd, 10));
  DiaynDiscriminatorReward e(c, n);
  std::mt19937_64 ge(12);
  CHECK(run(e, ge, 30) != ra);
}
