// Adam, RMSprop and clip_grad_norm against PyTorch; parameter and optimiser-state files.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <sstream>

#include "temp_dir.hpp"
#include "nn/gru.hpp"
#include "nn/layers.hpp"
#include "nn/optim.hpp"
#include "nn_test_util.hpp"

using spd::nn::Matrix;
using spd::nn::Parameter;
using spd::nn::ParameterList;

using namespace spd::test;

namespace {

// gen_nn_reference.py's optimiser_case: p0 = formula(2, 3, 1, 4), step t uses the gradient
// formula(2, 3, 1, 5 + t); `expected` holds p after each of the three steps.
void check_against_torch(const std::function<std::unique_ptr<spd::nn::Optimizer>(ParameterList)>& make,
                         const float* expected) {
  Parameter p{"p", formula(2, 3, 1.0, 4.0), Matrix::Zero(2, 3)};
  auto opt = make({&p});
  for (int t = 1; t <= 3; ++t) {
    CAPTURE(t);
    p.grad = formula(2, 3, 1.0, 5.0 + t);
    opt->step();
    CHECK(max_abs_diff(p.value, from_array(expected + 6 * (t - 1), 2, 3)) < 1e-5);
  }
}

// The factory check_against_torch takes: an Opt with `options` over the given parameters.
template <class Opt, class Options>
auto optimizer(const Options& options) {
  return [options](ParameterList ps) -> std::unique_ptr<spd::nn::Optimizer> {
    return std::make_unique<Opt>(std::move(ps), options);
  };
}

// A small model: a GRU over a short sequence and a linear head, loss = sum(y .* w).
struct Model {
  spd::nn::GRUCell gru{3, 4, "gru"};
  spd::nn::Linear head{4, 2, "head"};
  ParameterList parameters() {
    ParameterList out = gru.parameters();
    for (auto* p : head.parameters()) out.push_back(p);
    return out;
  }
  void gradients(int step) {
    const Matrix x = formula(6, 3, 1.0, 0.1 * step), w = formula(6, 2, 1.0, 0.3 + step);
    Matrix h, y, dh;
    spd::nn::GRUCell::Cache c;
    for (auto* p : parameters()) p->zero_grad();
    gru.forward_sequence(x, 3, 2, Matrix(), h, c);
    head.forward(h, y);
    head.backward(h, w, &dh);
    gru.backward_sequence(x, c, dh, nullptr);
  }
};

template <class Opt, class Options>
void check_resume(const Options& options) {
  std::mt19937_64 rng(9);
  Model a, b;
  a.gru.reset_parameters(rng);
  a.head.reset_parameters(rng);
  Opt opt_a(a.parameters(), options);
  for (int s = 0; s < 3; ++s) {
    a.gradients(s);
    opt_a.step();
  }
  std::stringstream params, state;
  spd::nn::save_parameters(params, a.parameters());
  opt_a.save_state(state);
  // b starts from other weights and a fresh optimiser; loading makes it a's exact continuation.
  b.gru.reset_parameters(rng);
  b.head.reset_parameters(rng);
  Opt opt_b(b.parameters(), options);
  spd::nn::load_parameters(params, b.parameters());
  opt_b.load_state(state);
  for (int s = 3; s < 7; ++s) {
    a.gradients(s);
    opt_a.step();
    b.gradients(s);
    opt_b.step();
  }
  const auto pa = a.parameters(), pb = b.parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    CAPTURE(pa[i]->name);
    CHECK(pa[i]->value == pb[i]->value);
  }
}

}  // namespace

TEST_CASE("nn: Adam and RMSprop steps match PyTorch") {
  // Reference values: tests/app/data/gen_nn_reference.py (torch 1.13), optimiser_cases().
  constexpr float kAdamDefault[] = {-0.746802509f, -1.00992322f, -0.782764494f, -0.192162514f,
      0.484113365f, 0.947999954f, -0.751029491f, -1.01934874f, -0.792748213f, -0.20085381f,
      0.482388407f, 0.955984414f, -0.758122027f, -1.02890861f, -0.800591826f, -0.203244552f,
      0.486847371f, 0.964865088f};
  constexpr float kAdamDecay[] = {-0.706802666f, -1.04992306f, -0.822764456f, -0.232162461f,
      0.444113433f, 0.888002634f, -0.724021554f, -1.0968399f, -0.87260896f, -0.274282455f,
      0.433797657f, 0.926050365f, -0.759451807f, -1.14418817f, -0.907059848f, -0.280090809f,
      0.457388133f, 0.970260143f};
  constexpr float kRmspropDefault[] = {-0.656802535f, -1.09992325f, -0.872764468f, -0.282162488f,
      0.394113362f, 1.03799987f, -0.748896301f, -1.19252479f, -0.941856086f, -0.31355691f,
      0.447399259f, 1.1376406f, -0.830147922f, -1.24548817f, -0.943868756f, -0.260981411f,
      0.529414356f, 1.20823061f};
  constexpr float kRmspropDecay[] = {-0.693563223f, -1.06316316f, -0.836007714f, -0.245405972f,
      0.430871099f, 1.00117481f, -0.750496805f, -1.12266743f, -0.880641699f, -0.265582919f,
      0.463266224f, 1.06438494f, -0.802576303f, -1.15689766f, -0.879527211f, -0.229327112f,
      0.515880108f, 1.1100601f};

  using spd::nn::Adam, spd::nn::AdamOptions, spd::nn::RMSprop, spd::nn::RMSpropOptions;
  // (Fields set one by one: the options derive from Validated, so designated initializers
  // would leave the base to -Wmissing-field-initializers.)
  AdamOptions adam_default, adam_decay;
  adam_default.lr = 0.01;
  adam_decay.lr = 0.05;
  adam_decay.beta1 = 0.8;
  adam_decay.beta2 = 0.95;
  adam_decay.eps = 1e-6;
  adam_decay.weight_decay = 0.1;
  RMSpropOptions rms_default, rms_decay;
  rms_default.lr = 0.01;
  rms_default.alpha = 0.99;
  rms_default.eps = 1e-8;
  rms_decay.lr = 0.02;
  rms_decay.alpha = 0.9;
  rms_decay.eps = 1e-5;
  rms_decay.weight_decay = 0.05;
  check_against_torch(optimizer<Adam>(adam_default), kAdamDefault);
  check_against_torch(optimizer<Adam>(adam_decay), kAdamDecay);
  check_against_torch(optimizer<RMSprop>(rms_default), kRmspropDefault);
  check_against_torch(optimizer<RMSprop>(rms_decay), kRmspropDecay);

  Parameter p{"p", Matrix::Zero(1, 2), Matrix::Ones(1, 2)};
  spd::nn::Adam adam({&p}, spd::nn::AdamOptions{});
  CHECK(adam.step_count() == 0);
  adam.step();
  adam.step();
  CHECK(adam.step_count() == 2);
  adam.zero_grad();
  CHECK(p.grad.isZero());
  p.grad.resize(0, 0);
  CHECK_THROWS_WITH_AS(adam.step(), doctest::Contains("gradient of 'p' is 0x0"), std::runtime_error);
}

TEST_CASE("nn: clip_grad_norm scales like torch.nn.utils.clip_grad_norm_") {
  // Reference values: tests/app/data/gen_nn_reference.py (torch 1.13), clip_case().
  constexpr double kClipNorm = 3.24140573;
  constexpr float kClipGrads[] = {-0.0862019211f, 0.124899454f, 0.277258664f, 0.299218804f,
      0.180451661f, -0.023184726f, -0.112397194f, 0.30487588f, 0.578761041f, 0.580445886f};
  Parameter a{"a", Matrix::Zero(2, 3), formula(2, 3, 1.0, 6.0)};
  Parameter b{"b", Matrix::Zero(1, 4), formula(1, 4, 2.0, 6.1)};
  const double expected_norm = std::sqrt(a.grad.cast<double>().squaredNorm() + b.grad.cast<double>().squaredNorm());
  const Matrix a0 = a.grad, b0 = b.grad;
  const double norm = spd::nn::clip_grad_norm({&a, &b}, 1.0);
  CHECK(norm == doctest::Approx(expected_norm).epsilon(1e-12));
  CHECK(norm == doctest::Approx(kClipNorm).epsilon(1e-7));
  const float coef = static_cast<float>(1.0 / (expected_norm + 1e-6));
  CHECK(max_abs_diff(a.grad, a0 * coef) < 1e-7);
  CHECK(max_abs_diff(b.grad, b0 * coef) < 1e-7);
  CHECK(max_abs_diff(a.grad, from_array(kClipGrads, 2, 3)) < 1e-6);
  CHECK(max_abs_diff(b.grad, from_array(kClipGrads + 6, 1, 4)) < 1e-6);

  // Below the threshold nothing changes (not even by a factor 1 - 1e-7).
  const Matrix a1 = a.grad;
  CHECK(spd::nn::clip_grad_norm({&a, &b}, 10.0) == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(a.grad == a1);
  CHECK_THROWS_AS(spd::nn::clip_grad_norm({&a}, -1.0), std::invalid_argument);
}

TEST_CASE("nn: saving and loading parameters and optimiser state resumes training exactly") {
  spd::nn::AdamOptions adam;
  adam.lr = 0.01;
  adam.weight_decay = 0.01;
  check_resume<spd::nn::Adam>(adam);
  spd::nn::RMSpropOptions rms;
  rms.lr = 0.005;
  rms.eps = 1e-5;
  check_resume<spd::nn::RMSprop>(rms);

  Model a, b;
  std::mt19937_64 rng(1);
  a.gru.reset_parameters(rng);
  spd::nn::copy_parameters(a.parameters(), b.parameters());
  CHECK(a.gru.weight_hh.value == b.gru.weight_hh.value);
}

TEST_CASE("nn: loading rejects other models, truncated streams and bad headers") {
  Model m;
  std::stringstream good;
  spd::nn::save_parameters(good, m.parameters());
  const std::string bytes = good.str();

  spd::nn::Linear other_name(3, 2, "fc");
  Model target;
  const auto load = [](const std::string& data, const ParameterList& ps) {
    std::istringstream in(data);
    spd::nn::load_parameters(in, ps);
  };
  CHECK_THROWS_WITH_AS(load(bytes, other_name.parameters()),
                       doctest::Contains("holds 6 parameters, the model has 2"), std::runtime_error);
  ParameterList swapped = target.parameters();
  std::swap(swapped[0], swapped[1]);
  CHECK_THROWS_WITH_AS(load(bytes, swapped),
                       doctest::Contains("parameter 0 is 'gru.weight_ih' in the stream but 'gru.weight_hh'"),
                       std::runtime_error);
  ParameterList reshaped = target.parameters();
  Parameter wide{"head.weight", Matrix::Zero(2, 5), Matrix::Zero(2, 5)};
  reshaped[4] = &wide;
  CHECK_THROWS_WITH_AS(load(bytes, reshaped),
                       doctest::Contains("'head.weight' is 2x4 in the stream but 2x5 here"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(load(bytes.substr(0, bytes.size() - 3), target.parameters()),
                       doctest::Contains("truncated stream while reading the values of 'head.bias'"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(load("", target.parameters()), doctest::Contains("truncated"), std::runtime_error);
  CHECK_THROWS_WITH_AS(load("XXXXXXXXXXXXXXXX", target.parameters()), doctest::Contains("bad magic"),
                       std::runtime_error);
  // A failed load leaves the model untouched.
  target.head.bias.value.setConstant(7.0f);
  CHECK_THROWS(load(bytes.substr(0, bytes.size() - 3), target.parameters()));
  CHECK(target.head.bias.value.isConstant(7.0f));
  load(bytes, target.parameters());
  CHECK(target.head.bias.value.isZero());

  // Optimiser states: the same checks against the optimiser's parameters.
  spd::nn::Adam adam(m.parameters(), spd::nn::AdamOptions{});
  m.gradients(0);
  adam.step();
  std::stringstream state;
  adam.save_state(state);
  const std::string sbytes = state.str();
  const auto load_state = [](spd::nn::Optimizer& opt, const std::string& data) {
    std::istringstream in(data);
    opt.load_state(in);
  };
  spd::nn::Adam smaller(other_name.parameters(), spd::nn::AdamOptions{});
  CHECK_THROWS_WITH_AS(load_state(smaller, sbytes), doctest::Contains("holds 6 parameters, the optimiser has 2"),
                       std::runtime_error);
  spd::nn::Adam misshapen(reshaped, spd::nn::AdamOptions{});
  CHECK_THROWS_WITH_AS(load_state(misshapen, sbytes), doctest::Contains("'head.weight' is 2x4 in the stream but 2x5"),
                       std::runtime_error);
  spd::nn::Adam resumed(target.parameters(), spd::nn::AdamOptions{});
  CHECK_THROWS_WITH_AS(load_state(resumed, sbytes.substr(0, sbytes.size() - 1)),
                       doctest::Contains("truncated stream while reading the state of 'head.bias'"),
                       std::runtime_error);
  CHECK(resumed.step_count() == 0);  // untouched by the failed load
  load_state(resumed, sbytes);
  CHECK(resumed.step_count() == 1);
  spd::nn::RMSprop rms(target.parameters(), spd::nn::RMSpropOptions{});
  CHECK_THROWS_WITH_AS(load_state(rms, sbytes), doctest::Contains("not an RMSprop state (bad magic)"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(load_state(resumed, bytes), doctest::Contains("not an Adam state"), std::runtime_error);

  CHECK_THROWS_WITH_AS(spd::nn::copy_parameters(m.parameters(), other_name.parameters()),
                       doctest::Contains("6 source and 2 destination"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(spd::nn::copy_parameters(target.parameters(), reshaped),
                       doctest::Contains("'head.weight' is 2x4 but 'head.weight' is 2x5"),
                       std::invalid_argument);
}

TEST_CASE("nn: invalid optimiser options are rejected with the field's name") {
  spd::nn::AdamOptions adam;
  CHECK(spd::test::problem_of(adam).empty());
  const auto adam_error = [](auto edit) {
    spd::nn::AdamOptions o;
    edit(o);
    return spd::test::problem_of(o);
  };
  CHECK(adam_error([](auto& o) { o.lr = 0.0; }).find("lr") != std::string::npos);
  CHECK(adam_error([](auto& o) { o.lr = std::nan(""); }).find("lr") != std::string::npos);
  CHECK(adam_error([](auto& o) { o.beta1 = 1.0; }).find("beta1") != std::string::npos);
  CHECK(adam_error([](auto& o) { o.beta2 = -0.1; }).find("beta2") != std::string::npos);
  CHECK(adam_error([](auto& o) { o.eps = 0.0; }).find("eps") != std::string::npos);
  CHECK(adam_error([](auto& o) { o.weight_decay = -1.0; }).find("weight_decay") != std::string::npos);
  CHECK(adam_error([](auto& o) { o.beta1 = 0.0; }).empty());

  spd::nn::RMSpropOptions rms;
  CHECK(spd::test::problem_of(rms).empty());
  rms.alpha = 1.5;
  CHECK(spd::test::problem_of(rms).find("alpha") != std::string::npos);
  rms.alpha = 0.99;
  rms.eps = -1.0;
  CHECK(spd::test::problem_of(rms).find("eps") != std::string::npos);
  rms.eps = 1e-5;
  rms.lr = -1.0;
  CHECK(spd::test::problem_of(rms).find("lr") != std::string::npos);

  Parameter p{"p", Matrix::Zero(1, 1), Matrix::Zero(1, 1)};
  spd::nn::AdamOptions bad;
  bad.beta2 = 1.0;
  CHECK_THROWS_WITH_AS(spd::nn::Adam({&p}, bad), doctest::Contains("AdamOptions.beta2 must be in [0, 1)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(spd::nn::RMSprop({&p}, rms), doctest::Contains("RMSpropOptions.lr must be > 0"),
                       std::invalid_argument);
}
