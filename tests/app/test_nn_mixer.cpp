// QMixer: values and gradients against pymarl2's nmix Mixer in PyTorch, every gradient
// against finite differences.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "nn/mixer.hpp"
#include "nn_test_util.hpp"

using spd::nn::Linear;
using spd::nn::Matrix;
using spd::nn::QMixer;

using namespace spd::test;

TEST_CASE("nn: QMixer matches pymarl2's nmix Mixer") {
  // Reference values: tests/app/data/gen_nn_reference.py (torch 1.13), mixer_case().
  constexpr float kMixerQtot[] = {-0.413417876f, -0.780902386f, 0.787890255f, -1.00977552f};
  constexpr float kMixerDq[] = {-0.0184442513f, -0.0107987784f, -0.0116657f, -0.0773995295f,
      -0.00489721168f, -0.0834305435f, -0.306099057f, -0.3227005f, -0.170687586f, -0.112240523f,
      -0.115214333f, -0.117399f};
  constexpr float kMixerGrads[] = {-0.429941565f, -0.0172961336f, 0.403483927f, 0.634499192f,
      -0.0538453162f, -0.0225769654f, 0.0193096846f, 0.0521146879f, -0.331500947f, -0.0123883225f,
      0.312550694f, 0.490492254f, 0.000184302873f, -0.00271200994f, -0.00433282182f, -0.00391584029f,
      -0.0179628283f, 0.0149679407f, 0.0408590548f, 0.0475335158f, -0.646631122f, 0.0710359141f,
      -0.500024617f, 0.00443241792f, 0.048044797f, -0.153329417f, -0.00586537831f, -0.0199935734f,
      -0.000544759678f, 9.95762312e-05f, 0.0425805263f, -0.00787483808f, 0.00558933802f,
      7.50187319e-05f, 0.000293966033f, 0.798920512f, -0.0653077662f, 0.105192125f, 0.00074439036f,
      -0.0217635017f, 0.182958305f, -0.0273141228f, 0.0251646917f, -0.00204530428f, -4.99704038e-05f,
      0.0522125475f, -0.0404457003f, 0.00703495881f, -0.000281658402f, -0.000147521176f,
      -0.991849661f, 0.0441585034f, -0.132398918f, 0.00279481919f, -0.0109215919f, 0.126539066f,
      -0.0476473607f, 0.018500464f, -0.00367343007f, 2.31372851e-05f, -0.0372881927f, 0.0698449537f,
      -0.00517192902f, 0.00050586724f, -6.83052203e-05f, 0.755160093f, 0.13315402f, 0.0973364264f,
      0.00501958234f, -0.00505691255f, -0.131885409f, 0.0279518701f, 0.50403744f, 0.119789273f,
      8.45044851e-05f, -0.807334125f, 0.0513543747f, 0.0419820622f, 0.741968334f, -0.0611307546f,
      0.024189176f, 0.0981325582f, 0.125922665f, 0.03804335f, 0.026695963f, 0.00279304455f,
      -0.0224234816f, -0.334847152f, -0.00562919863f, 0.326236218f, 0.50466764f, -0.223829344f,
      -0.12424127f, -1.19490719f, -0.369594455f, -0.0120350784f, 0.351184547f, 0.549236596f,
      -0.463869929f, -0.105665691f, 0.302234769f, 0.567989469f, 0.768261731f, 0.0287102461f,
      -0.724344075f, -1.13672805f, -0.477583915f, -0.195424214f, 0.178646579f, 0.468697071f, 0.0f,
      0.0f, 0.0f, 0.0f, -0.560198486f, 0.633646846f, 1.15881956f, 0.545528293f, 0.0f, -2.83905315f,
      -0.0575150885f, -0.856855094f, -0.128452808f, 0.0f, 0.940052807f, 0.319534361f, 0.303580016f,
      0.0692694783f, 0.0f, 0.83981359f, -0.759120345f, 0.264511287f, -0.172260106f, 0.0f,
      -2.59961343f, 1.30328822f, -0.326847523f, 0.0192988943f, -0.000323905377f, -0.0197943673f,
      -0.0299552288f, -0.338982761f, -0.0288431924f, 0.294861794f, 0.479888648f, 0.328521132f,
      -0.00551377377f, -0.336955458f, -0.50992173f, 0.0307067018f, 0.52271384f, 0.52271384f,
      -0.869241655f, -0.79222244f, -0.403274298f, -2.57209873f};

  const int n = 3, S = 4, E = 3, Hy = 5, N = 4;
  QMixer mixer(n, S, E, Hy);
  const auto params = mixer.parameters();
  REQUIRE(params.size() == 14);
  for (std::size_t i = 0; i < params.size(); ++i) {
    Matrix& v = params[i]->value;
    v = formula(static_cast<int>(v.rows()), static_cast<int>(v.cols()), 0.5, 2.0 + 0.1 * static_cast<double>(i));
  }
  const Matrix q = formula(N, n, 1.0, 3.0), s = formula(N, S, 1.0, 3.1);
  Matrix q_tot, dq;
  QMixer::Cache cache;
  mixer.forward(q, s, q_tot, &cache);
  CHECK(max_abs_diff(q_tot, from_array(kMixerQtot, N, 1)) < 1e-5);
  mixer.backward(cache, formula(N, 1, 1.0, 3.2), &dq);
  CHECK(max_abs_diff(dq, from_array(kMixerDq, N, n)) < 1e-5);
  CHECK(max_abs_diff(flat_grads(mixer), from_array(kMixerGrads, 1, 156)) < 1e-5);

  // The names follow pymarl2's state_dict, in its order.
  CHECK(params[0]->name == "mixer.hyper_w1.0.weight");
  CHECK(params[3]->name == "mixer.hyper_w1.2.bias");
  CHECK(params[4]->name == "mixer.hyper_b1.weight");
  CHECK(params[8]->name == "mixer.hyper_w2.2.weight");
  CHECK(params[13]->name == "mixer.hyper_b2.2.bias");
  CHECK(mixer.n_agents() == n);
  CHECK(mixer.state_dim() == S);

  // Without a cache the values are the same.
  Matrix again;
  mixer.forward(q, s, again);
  CHECK(max_abs_diff(again, q_tot) == 0.0);
}

TEST_CASE("nn: QMixer backward matches finite differences (dq and every hypernet parameter)") {
  const int n = 3, S = 4, E = 3, Hy = 5, N = 6;
  QMixer mixer(n, S, E, Hy);
  std::mt19937_64 rng(21);
  mixer.reset_parameters(rng);
  Matrix q = formula(N, n, 1.5, 0.3);
  const Matrix s = formula(N, S, 1.0, 1.9), w = formula(N, 1, 1.0, 0.8);
  Matrix q_tot, y;
  QMixer::Cache cache;
  const auto cached = [&](const Matrix QMixer::Cache::*field) {
    return [&, field] {
      mixer.forward(q, s, q_tot, &cache);
      return cache.*field;
    };
  };
  const float margin = 0.05f;
  clear_of_zero(mixer.hyper_w1_a, [&] { mixer.hyper_w1_a.forward(s, y); return y; }, margin);
  clear_of_zero(mixer.hyper_w1_b, cached(&QMixer::Cache::w1_raw), margin);
  clear_of_zero(mixer.hyper_b1, cached(&QMixer::Cache::pre), margin);
  clear_of_zero(mixer.hyper_w2_a, [&] { mixer.hyper_w2_a.forward(s, y); return y; }, margin);
  clear_of_zero(mixer.hyper_w2_b, cached(&QMixer::Cache::w2_raw), margin);
  clear_of_zero(mixer.v_a, [&] { mixer.v_a.forward(s, y); return y; }, margin);

  const auto loss = [&] {
    Matrix out;
    mixer.forward(q, s, out);
    return weighted_sum(out, w);
  };
  Matrix dq;
  for (auto* p : mixer.parameters()) p->zero_grad();
  mixer.forward(q, s, q_tot, &cache);
  mixer.backward(cache, w, &dq);
  for (auto* p : mixer.parameters()) {
    CAPTURE(p->name);
    CHECK(p->grad.size() > 0);
    CHECK(gradient_mismatches(p->value, p->grad, loss) == 0);
  }
  CHECK(gradient_mismatches(q, dq, loss) == 0);
  // Some of each kind of path is alive (the checks above are not all comparisons of zeros).
  CHECK(mixer.hyper_w1_a.weight.grad.norm() > 1e-3);
  CHECK(mixer.hyper_w2_a.weight.grad.norm() > 1e-3);
  CHECK(mixer.v_a.weight.grad.norm() > 1e-3);

  // A gradient off by 0.05 in one hypernet entry, or in dq, is caught.
  Matrix wrong = mixer.hyper_w1_b.weight.grad;
  wrong(4, 1) += 0.05f;
  CHECK(gradient_mismatches(mixer.hyper_w1_b.weight.value, wrong, loss, false) == 1);
  Matrix wrong_dq = dq;
  wrong_dq(2, 1) -= 0.05f;
  CHECK(gradient_mismatches(q, wrong_dq, loss, false) == 1);
}

TEST_CASE("nn: QMixer is monotone in each agent's Q and |x| has gradient 0 at 0") {
  const int n = 4, S = 6, E = 8, Hy = 16, N = 20;
  QMixer mixer(n, S, E, Hy);
  std::mt19937_64 rng(2);
  mixer.reset_parameters(rng);
  const Matrix q = formula(N, n, 2.0, 0.4), s = formula(N, S, 1.0, 1.1);
  // Make the hypernet output W2[:, 0] exactly zero: torch's abs backward gives it gradient 0.
  mixer.hyper_w2_b.weight.value.row(0).setZero();
  mixer.hyper_w2_b.bias.value(0, 0) = 0.0f;
  Matrix q_tot, dq;
  QMixer::Cache cache;
  mixer.forward(q, s, q_tot, &cache);
  REQUIRE(cache.w2_raw.col(0).isZero());
  for (auto* p : mixer.parameters()) p->zero_grad();
  mixer.backward(cache, Matrix::Ones(N, 1), &dq);
  CHECK(dq.minCoeff() >= 0.0f);
  CHECK(dq.maxCoeff() > 0.0f);
  CHECK(mixer.hyper_w2_b.weight.grad.row(0).isZero(0));
  CHECK(mixer.hyper_w2_b.bias.grad(0, 0) == 0.0f);
  CHECK(mixer.hyper_w2_b.weight.grad.row(1).norm() > 0.0f);
}

TEST_CASE("nn: QMixer rejects wrong shapes") {
  QMixer mixer(3, 4, 2, 5);
  Matrix q_tot, dq;
  QMixer::Cache cache;
  CHECK_THROWS_WITH_AS(mixer.forward(Matrix::Zero(5, 2), Matrix::Zero(5, 4), q_tot),
                       doctest::Contains("q is 5x2, expected 5x3"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(mixer.forward(Matrix::Zero(5, 3), Matrix::Zero(4, 4), q_tot),
                       doctest::Contains("s is 4x4, expected 5x4"), std::invalid_argument);
  mixer.forward(Matrix::Zero(5, 3), Matrix::Zero(5, 4), q_tot, &cache);
  CHECK_THROWS_WITH_AS(mixer.backward(cache, Matrix::Zero(4, 1), &dq),
                       doctest::Contains("dq_tot is 4x1, expected 5x1"), std::invalid_argument);
}
