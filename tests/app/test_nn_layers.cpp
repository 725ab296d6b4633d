// Linear, ReLU and ELU: values against PyTorch, gradients against finite differences.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <random>

#include "nn/layers.hpp"
#include "nn_test_util.hpp"

using spd::nn::Linear;
using spd::nn::Matrix;

using namespace spd::test;


TEST_CASE("nn: Linear forward and backward match PyTorch") {
  // Reference values: tests/app/data/gen_nn_reference.py (torch 1.13), linear_case().
  constexpr float kLinearY[] = {0.870759726f, 0.2357063f, -0.512001872f, 1.04274619f, -0.196930826f,
      0.648406744f, 0.138988152f, -0.0272538811f, -0.492540151f, -0.183125645f, 1.27418935f,
      -0.341925204f, 0.873624802f, 0.243765667f, -0.523004532f, 1.04579604f, -0.210171968f,
      0.644269228f, 0.156406969f, -0.0407039672f};
  constexpr float kLinearDW[] = {-0.0144956559f, 1.0491569f, 1.61937475f, -0.794871211f,
      0.293227822f, 1.24341726f, -1.20140636f, -0.600610971f, 0.282661289f, -1.04290128f,
      -1.21197307f, -0.811034799f};
  constexpr float kLinearDb[] = {-0.186282694f, 0.26990822f, 0.599157035f, 0.646612942f};
  constexpr float kLinearDx[] = {-0.031519834f, -0.00250305235f, 0.027690975f, 0.125750795f,
      0.0698772892f, -0.0188605841f, -0.20545058f, -0.12917687f, 0.00785076246f, 0.261409461f,
      0.173549354f, 0.00406630244f, -0.287161082f, -0.197867259f, -0.0155134387f};

  Linear lin(3, 4, "fc");
  lin.weight.value = formula(4, 3, 0.5, 0.1);
  lin.bias.value = formula(1, 4, 0.3, 0.2);
  const Matrix x = formula(5, 3, 1.0, 0.3);
  Matrix y, dx;
  lin.forward(x, y);
  CHECK(max_abs_diff(y, from_array(kLinearY, 5, 4)) < 1e-6);
  lin.backward(x, formula(5, 4, 1.0, 0.4), &dx);
  CHECK(max_abs_diff(lin.weight.grad, from_array(kLinearDW, 4, 3)) < 1e-5);
  CHECK(max_abs_diff(lin.bias.grad, from_array(kLinearDb, 1, 4)) < 1e-5);
  CHECK(max_abs_diff(dx, from_array(kLinearDx, 5, 3)) < 1e-5);

  // Gradients accumulate across backward calls; dx is overwritten.
  lin.backward(x, formula(5, 4, 1.0, 0.4), &dx);
  CHECK(max_abs_diff(lin.weight.grad, 2.0f * from_array(kLinearDW, 4, 3)) < 2e-5);
  CHECK(max_abs_diff(dx, from_array(kLinearDx, 5, 3)) < 1e-5);
  CHECK(lin.parameters().size() == 2);
  CHECK(lin.weight.name == "fc.weight");
  CHECK(lin.bias.name == "fc.bias");
}

TEST_CASE("nn: Linear backward matches finite differences") {
  std::mt19937_64 rng(7);
  Linear lin(4, 3, "fc");
  lin.reset_parameters(rng);
  Matrix x = formula(6, 4, 1.0, 0.9);
  const Matrix w = formula(6, 3, 1.0, 2.1);
  Matrix y, dx;
  const auto loss = [&] {
    lin.forward(x, y);
    return weighted_sum(y, w);
  };
  lin.weight.zero_grad();
  lin.bias.zero_grad();
  lin.backward(x, w, &dx);  // dL/dy = w
  CHECK(gradient_mismatches(lin.weight.value, lin.weight.grad, loss) == 0);
  CHECK(gradient_mismatches(lin.bias.value, lin.bias.grad, loss) == 0);
  CHECK(gradient_mismatches(x, dx, loss) == 0);

  // The check is not vacuous: a gradient off in one entry by 0.05 is caught.
  Matrix wrong = lin.weight.grad;
  wrong(1, 2) += 0.05f;
  CHECK(gradient_mismatches(lin.weight.value, wrong, loss, false) == 1);
  Matrix wrong_dx = dx;
  wrong_dx(0, 0) += 0.05f;
  CHECK(gradient_mismatches(x, wrong_dx, loss, false) == 1);
}

TEST_CASE("nn: ReLU and ELU values and gradients") {
  // Reference values: tests/app/data/gen_nn_reference.py (torch 1.13), elu_case().
  constexpr float kEluY[] = {0.958851099f, 1.86407816f, 1.89260018f, 1.03100276f, -0.270569623f,
      -0.779884934f, -0.864643931f, -0.786800921f, -0.305334628f, 0.988226712f};
  constexpr float kEluDx[] = {0.564642489f, 0.963558197f, 0.909297407f, 0.427379876f, -0.18639946f,
      -0.180115104f, -0.134836927f, -0.150420532f, -0.0577193312f, 0.578439772f};
  const Matrix x = formula(2, 5, 2.0, 0.5);
  Matrix y;
  spd::nn::elu(x, y);
  CHECK(max_abs_diff(y, from_array(kEluY, 2, 5)) < 1e-6);
  Matrix dy = formula(2, 5, 1.0, 0.6);
  spd::nn::elu_backward_inplace(x, y, dy);
  CHECK(max_abs_diff(dy, from_array(kEluDx, 2, 5)) < 1e-6);

  // Tiny negative inputs keep their relative accuracy (expm1, not exp - 1).
  Matrix tiny(1, 2);
  tiny << -1e-7f, 3.0f;
  spd::nn::elu(tiny, y);
  CHECK(y(0, 0) == doctest::Approx(-1e-7).epsilon(1e-5));
  CHECK(y(0, 1) == 3.0f);

  Matrix r = x;
  spd::nn::relu_inplace(r);
  for (Eigen::Index k = 0; k < x.size(); ++k) CHECK(r.data()[k] == std::max(0.0f, x.data()[k]));
  Matrix dr = Matrix::Ones(2, 5);
  spd::nn::relu_backward_inplace(r, dr);
  for (Eigen::Index k = 0; k < x.size(); ++k) CHECK(dr.data()[k] == (x.data()[k] > 0 ? 1.0f : 0.0f));

  // Both backward formulas against finite differences, inputs away from the kink at 0.
  Matrix xin = formula(3, 4, 1.5, 0.25);
  for (Eigen::Index k = 0; k < xin.size(); ++k)
    if (std::abs(xin.data()[k]) < 0.1f) xin.data()[k] = 0.3f;
  const Matrix w = formula(3, 4, 1.0, 1.7);
  Matrix out;
  const auto elu_loss = [&] {
    spd::nn::elu(xin, out);
    return weighted_sum(out, w);
  };
  spd::nn::elu(xin, out);
  Matrix g = w;
  spd::nn::elu_backward_inplace(xin, out, g);
  CHECK(gradient_mismatches(xin, g, elu_loss) == 0);
  const auto relu_loss = [&] {
    out = xin;
    spd::nn::relu_inplace(out);
    return weighted_sum(out, w);
  };
  relu_loss();
  g = w;
  spd::nn::relu_backward_inplace(out, g);
  CHECK(gradient_mismatches(xin, g, relu_loss) == 0);
  g(0, 0) += 0.05f;
  CHECK(gradient_mismatches(xin, g, relu_loss, false) == 1);
}

TEST_CASE("nn: Linear initialisation is U(-1/sqrt(in), 1/sqrt(in)) and reproducible") {
  Linear a(16, 64, "a"), b(16, 64, "b");
  CHECK(a.weight.value.isZero());  // nothing random until reset_parameters
  std::mt19937_64 r1(42), r2(42), r3(43);
  a.reset_parameters(r1);
  b.reset_parameters(r2);
  CHECK(a.weight.value == b.weight.value);
  CHECK(a.bias.value == b.bias.value);
  b.reset_parameters(r3);
  CHECK(a.weight.value != b.weight.value);
  const float bound = 0.25f;
  CHECK(a.weight.value.cwiseAbs().maxCoeff() <= bound);
  CHECK(a.bias.value.cwiseAbs().maxCoeff() <= bound);
  // 1024 draws cover the range: extremes near the bound, mean near 0.
  CHECK(a.weight.value.maxCoeff() > 0.9f * bound);
  CHECK(a.weight.value.minCoeff() < -0.9f * bound);
  CHECK(std::abs(a.weight.value.mean()) < 0.03f);
  CHECK(a.in_features() == 16);
  CHECK(a.out_features() == 64);
}

TEST_CASE("nn: Linear rejects wrong shapes") {
  Linear lin(3, 2, "fc");
  Matrix y, dx;
  CHECK_THROWS_WITH_AS(lin.forward(Matrix::Zero(4, 5), y), doctest::Contains("x is 4x5"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(lin.backward(Matrix::Zero(4, 3), Matrix::Zero(3, 2), &dx),
                       doctest::Contains("dy is 3x2, expected 4x2"), std::invalid_argument);
  CHECK_THROWS_AS(Linear(0, 2, "bad"), std::invalid_argument);
}
