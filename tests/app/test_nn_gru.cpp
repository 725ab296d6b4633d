// GRUCell: sequences against PyTorch's GRUCell, BPTT against finite differences, the fused
// (parallel) gate loops against small batches.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <random>

#include "nn/gru.hpp"
#include "nn_test_util.hpp"

using spd::nn::GRUCell;
using spd::nn::Matrix;

using namespace spd::test;

namespace {

GRUCell reference_cell() {
  GRUCell cell(3, 4, "gru");
  cell.weight_ih.value = formula(12, 3, 0.5, 1.0);
  cell.weight_hh.value = formula(12, 4, 0.5, 1.1);
  cell.bias_ih.value = formula(1, 12, 0.3, 1.2);
  cell.bias_hh.value = formula(1, 12, 0.3, 1.3);
  return cell;
}

}  // namespace

TEST_CASE("nn: GRU sequence matches PyTorch GRUCell (outputs, BPTT, dx, dh0)") {
  // Reference values: tests/app/data/gen_nn_reference.py (torch 1.13), gru_case().
  constexpr float kGruH[] = {-0.260716379f, 0.773310423f, -0.0405439138f, -0.141686514f,
      -0.041153878f, -0.596765101f, 0.609722137f, 0.101621903f, 0.22630392f, 0.593954325f,
      -0.0379767604f, 0.27624175f, -0.0554161705f, 0.572019339f, 0.41442132f, -0.136693388f,
      0.227464035f, 0.120810673f, 0.592184842f, 0.301918924f, 0.248701021f, 0.524888694f,
      0.0561635345f, 0.293958962f};
  constexpr float kGruGrads[] = {-0.00866673887f, 0.0180090331f, 0.0362148769f, -0.0379444584f,
      -0.0553227104f, -0.0466818288f, -0.0251552165f, 0.0188145824f, 0.0539355911f, -0.0333975255f,
      -0.0576950908f, -0.0548577532f, 0.283377886f, 0.023254944f, -0.247805148f, 0.032906197f,
      0.0307169482f, 0.0140810441f, -0.129727125f, -0.30487898f, -0.33664149f, -0.104142763f,
      -0.0376901291f, 0.0464887731f, 0.0814819932f, 0.576297164f, 0.800070643f, -0.327807754f,
      -0.133882433f, 0.12300992f, -0.303861707f, -0.365184516f, -0.254755437f, -0.712735116f,
      -0.725577235f, -0.397169083f, 0.0141068166f, 0.0177122336f, 0.00352442916f, 8.71835509e-05f,
      0.00273206132f, 0.0840404108f, -0.0273969769f, 0.0077238786f, 0.0170391612f, 0.0434260778f,
      0.000124405138f, -0.00999334361f, -0.0118603967f, -0.00284043048f, -0.0349941142f,
      0.0105070788f, 0.0708564892f, -0.140354395f, -0.0281747729f, -0.0168883856f, -0.0326268449f,
      0.000795891508f, 0.130062252f, 0.0702563152f, -0.156676903f, -0.204791814f, -0.23608005f,
      -0.0174818225f, 0.015890941f, 0.0683309808f, 0.0319881327f, -0.0249724668f, 0.213004202f,
      0.685561538f, -0.00555673987f, -0.179745466f, 0.207512677f, 0.625188589f, -0.0321746543f,
      0.0278857797f, 0.0658188388f, 0.361816287f, -0.268743098f, 0.0403191f, -0.0355842784f,
      0.205971226f, -0.2939592f, 0.00591839291f, -0.0858815014f, 0.13020128f, -0.0710535794f,
      -0.0389293879f, 0.279026121f, 0.302950621f, -0.0659219623f, 0.0290610306f, 0.701340914f,
      0.321784109f, -0.22180599f, -0.894622803f, -0.0858815014f, 0.13020128f, -0.0710535794f,
      -0.0389293879f, 0.279026121f, 0.302950621f, -0.0659219623f, 0.0290610306f, 0.696480572f,
      0.103981584f, -0.0534512401f, -0.585599244f};
  constexpr float kGruDx[] = {-0.0607654564f, -0.113293298f, -0.112537526f, 0.20967795f,
      0.0423208252f, -0.144940406f, -0.103123106f, 0.0360576957f, 0.158280015f, 0.0778004229f,
      0.046531152f, -0.00662243646f, -0.00831054803f, -0.0116604287f, -0.00952621456f,
      -0.0706429482f, -0.0151052447f, 0.0475366861f};
  constexpr float kGruDh0[] = {-0.0264696181f, 0.0743022561f, 0.135268912f, 0.0556866378f,
      -0.804928541f, -0.604839087f, -0.294225186f, 0.056340754f};

  GRUCell cell = reference_cell();
  const Matrix x = formula(6, 3, 1.0, 1.4), h0 = formula(2, 4, 0.5, 1.5);
  Matrix h_all, dx, dh0;
  GRUCell::Cache cache;
  cell.forward_sequence(x, 3, 2, h0, h_all, cache);
  CHECK(max_abs_diff(h_all, from_array(kGruH, 6, 4)) < 1e-5);
  cell.backward_sequence(x, cache, formula(6, 4, 1.0, 1.6), &dx, &dh0);
  CHECK(max_abs_diff(flat_grads(cell), from_array(kGruGrads, 1, 108)) < 1e-5);
  CHECK(max_abs_diff(dx, from_array(kGruDx, 6, 3)) < 1e-5);
  CHECK(max_abs_diff(dh0, from_array(kGruDh0, 2, 4)) < 1e-5);

  // step() is the same cell: feeding h back one step at a time reproduces the sequence,
  // also when the output overwrites the input state.
  Matrix h = h0;
  for (int t = 0; t < 3; ++t) {
    cell.step(x.middleRows(2 * t, 2), h, h);
    CHECK(max_abs_diff(h, h_all.middleRows(2 * t, 2)) < 1e-6);
  }
}

TEST_CASE("nn: GRU BPTT matches finite differences (weights, biases, x, h0)") {
  std::mt19937_64 rng(3);
  const int in = 3, H = 5, T = 4, N = 3;
  GRUCell cell(in, H, "gru");
  cell.reset_parameters(rng);
  for (auto* p : cell.parameters()) p->value *= 2.0f;  // livelier gates than the default init
  Matrix x = formula(T * N, in, 1.0, 0.7);
  const Matrix w = formula(T * N, H, 1.0, 2.3);
  for (const bool zero_h0 : {true, false}) {
    CAPTURE(zero_h0);
    Matrix h0 = zero_h0 ? Matrix() : formula(N, H, 0.6, 0.2);
    Matrix h_all, dx, dh0;
    GRUCell::Cache cache;
    const auto loss = [&] {
      GRUCell::Cache c;
      Matrix out;
      cell.forward_sequence(x, T, N, h0, out, c);
      return weighted_sum(out, w);
    };
    for (auto* p : cell.parameters()) p->zero_grad();
    cell.forward_sequence(x, T, N, h0, h_all, cache);
    cell.backward_sequence(x, cache, w, &dx, &dh0);
    for (auto* p : cell.parameters()) {
      CAPTURE(p->name);
      CHECK(gradient_mismatches(p->value, p->grad, loss) == 0);
    }
    CHECK(gradient_mismatches(x, dx, loss) == 0);
    if (!zero_h0) CHECK(gradient_mismatches(h0, dh0, loss) == 0);
    CHECK(dh0.rows() == N);
    CHECK(dh0.cols() == H);
  }

  // A deliberately wrong entry in each block of weight_hh (r, z, n rows) is caught.
  for (auto* p : cell.parameters()) p->zero_grad();
  Matrix h_all;
  GRUCell::Cache cache;
  cell.forward_sequence(x, T, N, Matrix(), h_all, cache);
  cell.backward_sequence(x, cache, w, nullptr);
  const auto loss = [&] {
    GRUCell::Cache c;
    Matrix out;
    cell.forward_sequence(x, T, N, Matrix(), out, c);
    return weighted_sum(out, w);
  };
  for (int gate = 0; gate < 3; ++gate) {
    Matrix wrong = cell.weight_hh.grad;
    wrong(gate * H + 1, 2) += 0.05f;
    CHECK(gradient_mismatches(cell.weight_hh.value, wrong, loss, false) == 1);
  }
}

TEST_CASE("nn: GRU with a large batch (parallel gate loops) equals small batches") {
  // 300 x 256 elements per step exceeds the threshold of the parallel gate loops; 4 x 256
  // does not. Sequences are independent, so the rows of a sub-batch must agree.
  const int in = 5, H = 256, T = 3, N = 300, n = 4;
  std::mt19937_64 rng(11);
  GRUCell big(in, H, "gru");
  big.reset_parameters(rng);
  GRUCell small = big;
  const Matrix x = formula(T * N, in, 1.0, 0.1);
  const Matrix w = formula(T * N, H, 1.0, 0.5);
  Matrix xs(T * n, in), ws(T * n, H);
  for (int t = 0; t < T; ++t) {
    xs.middleRows(t * n, n) = x.middleRows(t * N, n);
    ws.middleRows(t * n, n) = w.middleRows(t * N, n);
  }
  Matrix hb, hs, dxb, dxs;
  GRUCell::Cache cb, cs;
  big.forward_sequence(x, T, N, Matrix(), hb, cb);
  small.forward_sequence(xs, T, n, Matrix(), hs, cs);
  for (int t = 0; t < T; ++t) CHECK(max_abs_diff(hs.middleRows(t * n, n), hb.middleRows(t * N, n)) < 1e-5);

  // Only the first n sequences carry a loss, so the big batch's gradients equal the small one's.
  Matrix wb = Matrix::Zero(T * N, H);
  for (int t = 0; t < T; ++t) wb.middleRows(t * N, n) = w.middleRows(t * N, n);
  big.backward_sequence(x, cb, wb, &dxb);
  small.backward_sequence(xs, cs, ws, &dxs);
  for (int t = 0; t < T; ++t) CHECK(max_abs_diff(dxs.middleRows(t * n, n), dxb.middleRows(t * N, n)) < 1e-5);
  CHECK(dxb.middleRows(N - 1, 1).isZero());
  auto pb = big.parameters(), ps = small.parameters();
  for (std::size_t i = 0; i < pb.size(); ++i) {
    CAPTURE(pb[i]->name);
    CHECK(max_abs_diff(pb[i]->grad, ps[i]->grad) < 1e-4);
    CHECK(ps[i]->grad.norm() > 1e-3);
  }

  // The big cell's backward buffers, sized for 300 sequences, serve a batch of 4 just as well.
  for (auto* p : big.parameters()) p->zero_grad();
  Matrix dx_again;
  big.backward_sequence(xs, cs, ws, &dx_again);
  CHECK(max_abs_diff(dx_again, dxs) == 0.0);
  for (std::size_t i = 0; i < pb.size(); ++i) CHECK(max_abs_diff(pb[i]->grad, ps[i]->grad) == 0.0);
}

TEST_CASE("nn: GRU backward accumulates; initialisation is U(-1/sqrt(H), 1/sqrt(H))") {
  GRUCell cell = reference_cell();
  const Matrix x = formula(6, 3, 1.0, 1.4), dh = formula(6, 4, 1.0, 1.6);
  Matrix h_all;
  GRUCell::Cache cache;
  cell.forward_sequence(x, 3, 2, Matrix(), h_all, cache);
  cell.backward_sequence(x, cache, dh, nullptr);
  const Matrix once = flat_grads(cell);
  CHECK(once.norm() > 0.1);
  cell.backward_sequence(x, cache, dh, nullptr);
  CHECK(max_abs_diff(flat_grads(cell), 2.0f * once) < 1e-6);

  GRUCell fresh(7, 16, "g");
  std::mt19937_64 rng(5);
  fresh.reset_parameters(rng);
  for (auto* p : fresh.parameters()) {
    CAPTURE(p->name);
    CHECK(p->value.cwiseAbs().maxCoeff() <= 0.25f);
    CHECK(p->value.cwiseAbs().maxCoeff() > 0.2f);
  }
  CHECK(fresh.weight_ih.value.rows() == 48);
  CHECK(fresh.weight_ih.name == "g.weight_ih");
  CHECK(fresh.bias_hh.name == "g.bias_hh");
  CHECK(fresh.input_size() == 7);
  CHECK(fresh.hidden_size() == 16);
}

TEST_CASE("nn: GRU rejects wrong shapes") {
  GRUCell cell(3, 4, "gru");
  Matrix h_all, h;
  GRUCell::Cache cache;
  CHECK_THROWS_WITH_AS(cell.forward_sequence(Matrix::Zero(5, 3), 3, 2, Matrix(), h_all, cache),
                       doctest::Contains("x is 5x3, expected 6x3"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(cell.forward_sequence(Matrix::Zero(6, 3), 3, 2, Matrix::Zero(3, 4), h_all, cache),
                       doctest::Contains("h0 is 3x4"), std::invalid_argument);
  CHECK_THROWS_AS(cell.step(Matrix::Zero(2, 3), Matrix::Zero(2, 5), h), std::invalid_argument);
  cell.forward_sequence(Matrix::Zero(6, 3), 3, 2, Matrix(), h_all, cache);
  CHECK_THROWS_WITH_AS(cell.backward_sequence(Matrix::Zero(6, 3), cache, Matrix::Zero(6, 3), nullptr),
                       doctest::Contains("dh_all is 6x3, expected 6x4"), std::invalid_argument);
  CHECK_THROWS_AS(cell.backward_sequence(Matrix::Zero(6, 3), GRUCell::Cache{}, Matrix::Zero(6, 4), nullptr),
                  std::invalid_argument);
}
