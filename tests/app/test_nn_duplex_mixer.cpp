// DuplexMixer (QPLEX): values and gradients against a PyTorch rendering of pymarl2's DMAQer,
// every gradient against finite differences under the stopped advantage gradient.
#include <doctest/doctest.h>

#include <functional>
#include <random>

#include "nn/duplex_mixer.hpp"
#include "nn_test_util.hpp"

using spd::nn::DuplexMixer;
using spd::nn::DuplexMixerShape;
using spd::nn::Linear;
using spd::nn::Matrix;
using spd::nn::Mlp;

using namespace spd::test;

namespace {

DuplexMixerShape small_shape() {
  DuplexMixerShape sh;
  sh.n_agents = 3;
  sh.state_dim = 4;
  sh.n_actions = 2;
  sh.hypernet_embed = 5;
  sh.kernels = 2;
  sh.adv_layers = 2;
  sh.adv_embed = 3;
  return sh;
}

// u[r, i A + (r + i) % A] = 1: a different joint action in each row.
Matrix joint_actions(int N, int n, int A) {
  Matrix u = Matrix::Zero(N, n * A);
  for (int r = 0; r < N; ++r)
    for (int i = 0; i < n; ++i) u(r, i * A + (r + i) % A) = 1.0f;
  return u;
}

// Keeps every ReLU input of `m` on x, and its output when `abs_output`, clear of 0.
void clear_kinks(Mlp& m, const Matrix& x, bool abs_output, float margin) {
  for (std::size_t j = 0; j + 1 < m.layers.size(); ++j)
    clear_of_zero(m.layers[j], [&, j] {
      Matrix h = x, y;
      for (std::size_t l = 0; l <= j; ++l) {
        m.layers[l].forward(h, y);
        if (l < j) h = y.cwiseMax(0.0f);
      }
      return y;
    }, margin);
  if (abs_output)
    clear_of_zero(m.layers.back(), [&] {
      Matrix y;
      Mlp::Cache c;
      m.forward(x, y, c);
      return y;
    }, margin);
}

}  // namespace

TEST_CASE("nn: DuplexMixer matches pymarl2's QPLEX mixer (DMAQer) in PyTorch") {
  // Reference values: tests/app/data/gen_nn_reference.py (torch 1.13), duplex_mixer_case().
  constexpr float kDuplexQtot[] = {-0.276443422f, -0.549832582f, 1.15922832f, -0.741052508f};
  constexpr float kDuplexDq[] = {-0.0359486789f, -0.00193709019f, -0.0183057822f, -0.255500168f,
      -0.103017703f, -0.283319473f, -0.824954212f, -0.205196783f, -0.202065796f, -0.406367868f,
      -0.10551744f, -0.404176056f};
  constexpr float kDuplexGrads[] = {-0.338687897f, -0.0120405769f, 0.320269585f, 0.501951993f,
      -0.194079176f, -0.0573438592f, 0.106361173f, 0.220042884f, 0.132326484f, 0.0049450933f,
      -0.124762043f, -0.195791647f, 0.000616604986f, -0.00907331891f, -0.0144959195f, -0.0131008625f,
      0.0812863484f, -0.0677337199f, -0.184897572f, -0.215101197f, -0.511806905f, 0.2669985f,
      0.199596718f, 0.014829128f, -0.217414871f, -0.968429208f, 0.21379891f, -0.127071381f,
      -0.00180844183f, 0.0803848431f, 1.18561256f, 0.590313613f, 0.159936994f, -0.00678980816f,
      0.0403395779f, 0.84518373f, -0.703172803f, 0.11758174f, -0.0121947071f, 0.0186780225f,
      -0.263733834f, 1.73401904f, 0.0259909034f, -0.0525704995f, 0.00088232354f, 0.0539201759f,
      0.0815985277f, -0.212585956f, -0.0180884022f, 0.184916422f, 0.300952137f, 0.269704849f,
      0.0100789778f, -0.254287183f, -0.399058133f, -0.299158752f, -0.122413792f, 0.111904278f,
      0.293592006f, 0.0f, 0.0f, 0.0f, 0.0f, -0.0836455524f, 0.327809036f, 0.406813532f, 0.341719121f,
      0.0f, -1.24700439f, -1.13370407f, -0.289283991f, -0.142620221f, 0.0f, -1.24700439f,
      -1.13370407f, -0.289283991f, -0.142620221f, 0.0f, -1.24700439f, -1.13370407f, -0.289283991f,
      -0.142620221f, 0.0f, -2.57209873f, -2.57209873f, -2.57209873f, -0.00371097121f,
      -0.000251065649f, 0.00332691986f, 0.00534020318f, -0.0148451421f, -0.00262205699f,
      0.0108342227f, 0.0191949978f, 0.0250238646f, 0.00169298891f, -0.0224341247f, -0.0360101201f,
      -0.00542577915f, 0.0212152712f, 0.0365871787f, -0.0751086622f, -0.0491185673f, -0.0297448486f,
      -0.156978339f, 0.00711331004f, 6.32474403e-05f, -0.00701656146f, -0.0107963718f,
      -0.0254440624f, -0.00474121282f, 0.0181915034f, 0.0325684734f, 0.0277295001f, 0.000246554671f,
      -0.027352348f, -0.0420870148f, 0.0110390102f, 0.0360574871f, 0.0430328809f, -0.0538374186f,
      -0.031576436f, -0.0343412235f, -0.174527392f, -0.000540193927f, -4.41553966e-05f,
      0.000472650077f, 0.000767160847f, 7.38951931e-05f, -6.15748722e-05f, -0.000168085331f,
      -0.000195542612f, -0.000639371923f, -2.11410043e-05f, 0.000607032795f, 0.000949709618f,
      -0.000778187125f, -0.000197645917f, -0.000968612498f, 0.000454017601f, 0.000553186925f,
      0.0010955896f, 0.000126974061f, 6.93829061e-05f, 0.000305370282f, 0.000142899706f,
      0.000523356139f, 0.000239282163f, 0.00461873924f, 0.0016132656f, 0.0050806962f,
      7.75197441e-06f, -0.000114070011f, -0.000182243093f, -0.000164704397f, 0.000399802288f,
      -0.000333144475f, -0.000909408205f, -0.001057963f, -0.00211898796f, -8.66380287e-06f,
      0.00210573501f, 0.00322977407f, 0.000186432197f, -0.00106934272f, -0.00330396742f,
      3.60812737e-05f, 0.000733679859f, 0.0042632767f, 1.25621973e-05f, 9.82170677e-05f,
      0.00127396802f, 0.000184544639f, 0.000692602247f, 0.00116582261f, 0.0201786757f,
      0.00653997529f, 0.0139819775f, -0.000603878871f, -0.000259689725f, 0.000206635552f,
      0.000575776852f, 2.00143222e-05f, 0.000690741406f, 0.000690741406f, 2.00143222e-05f,
      2.00143222e-05f, 0.000690741406f, 0.000225795084f, -0.000146827282f, -0.000450394524f,
      -0.000542134105f, 0.0f, -0.000552964688f, -0.000552964688f, 0.0f, 0.0f, -0.000552964688f,
      0.000849683245f, 0.000106524174f, -0.000686734915f, -0.00115701184f, 0.0f, -0.0012680036f,
      -0.0012680036f, 0.0f, 0.0f, -0.0012680036f, 0.000710755703f, -0.000552964688f, -0.0012680036f,
      0.000201715608f, 0.000302187575f, 0.000442342571f, 0.000255827297f, 0.000212929066f,
      8.20648565e-05f, 0.00134892517f, 0.00116586452f, 0.0005648816f, 0.0046527274f, 0.00150205637f,
      0.00441617798f, -0.000570493867f, -0.000233442348f, 0.000213400766f, 0.000559878128f, 0.0f,
      0.000651656243f, 0.000651656243f, 0.0f, 0.0f, 0.000651656243f, 0.00148605509f,
      -9.61874466e-05f, -0.00163319171f, -0.00240208022f, 0.0f, -0.00256609381f, -0.00256609381f,
      0.0f, 0.0f, -0.00256609381f, 0.000419988472f, -0.000349965063f, -0.00095532462f,
      -0.00111138006f, 0.0f, -0.00112333428f, -0.00112333428f, 0.0f, 0.0f, -0.00112333428f,
      0.000651656243f, -0.00256609381f, -0.00112333428f, 0.000378560013f, 0.00107077695f,
      0.00132562977f, 0.000489683822f, 0.000337865436f, 0.000146958628f, 0.00275165844f,
      0.00215248903f, 0.00120596495f, 0.0197192486f, 0.0059439321f, 0.0119811203f};

  const DuplexMixerShape sh = small_shape();
  const int n = sh.n_agents, N = 4;
  DuplexMixer mixer(sh);
  const auto params = mixer.parameters();
  REQUIRE(params.size() == 32);
  for (std::size_t i = 0; i < params.size(); ++i) {
    Matrix& v = params[i]->value;
    v = formula(static_cast<int>(v.rows()), static_cast<int>(v.cols()), 0.5, 2.0 + 0.1 * static_cast<double>(i));
  }
  const Matrix q = formula(N, n, 1.0, 3.0), s = formula(N, sh.state_dim, 1.0, 3.1);
  const Matrix u = joint_actions(N, n, sh.n_actions);
  const Matrix max_q = q + formula(N, n, 0.5, 3.3).cwiseAbs();
  Matrix q_tot, dq;
  DuplexMixer::Cache cache;
  mixer.forward(q, s, u, max_q, q_tot, &cache);
  CHECK(max_abs_diff(q_tot, from_array(kDuplexQtot, N, 1)) < 1e-5);
  mixer.backward(cache, formula(N, 1, 1.0, 3.2), &dq);
  CHECK(max_abs_diff(dq, from_array(kDuplexDq, N, n)) < 1e-5);
  const Matrix grads = flat_grads(mixer);
  REQUIRE(grads.cols() == Eigen::Index(std::size(kDuplexGrads)));
  CHECK(max_abs_diff(grads, from_array(kDuplexGrads, 1, int(grads.cols()))) < 1e-5);

  // The names follow pymarl2's state_dict, in its order.
  CHECK(params[0]->name == "mixer.hyper_w_final.0.weight");
  CHECK(params[7]->name == "mixer.V.2.bias");
  CHECK(params[8]->name == "mixer.si_weight.key_extractors.0.0.weight");
  CHECK(params[16]->name == "mixer.si_weight.agents_extractors.0.0.weight");
  CHECK(params[31]->name == "mixer.si_weight.action_extractors.1.2.bias");
  CHECK(mixer.action_extractors[0].in_features() == sh.state_dim + n * sh.n_actions);

  // Without a cache the values are the same.
  Matrix again;
  mixer.forward(q, s, u, max_q, again);
  CHECK(max_abs_diff(again, q_tot) == 0.0);
}

TEST_CASE("nn: DuplexMixer backward matches finite differences with the advantage held constant") {
  DuplexMixerShape sh = small_shape();
  sh.kernels = 3;
  const int n = sh.n_agents, N = 6;
  DuplexMixer mixer(sh);
  std::mt19937_64 rng(5);
  mixer.reset_parameters(rng);
  Matrix q = formula(N, n, 1.5, 0.3);
  const Matrix s = formula(N, sh.state_dim, 1.0, 1.9), w = formula(N, 1, 1.0, 0.8);
  const Matrix u = joint_actions(N, n, sh.n_actions);
  Matrix sa(N, s.cols() + u.cols());
  sa << s, u;
  const float margin = 0.05f;
  clear_kinks(mixer.hyper_w_final, s, true, margin);
  clear_kinks(mixer.v, s, false, margin);
  for (int k = 0; k < sh.kernels; ++k) {
    clear_kinks(mixer.key_extractors[std::size_t(k)], s, true, margin);
    clear_kinks(mixer.agents_extractors[std::size_t(k)], s, false, margin);
    clear_kinks(mixer.action_extractors[std::size_t(k)], sa, false, margin);
  }
  // max_q = q + offset: moving q leaves A = w (q - max_q) as it is, the stopped gradient's
  // meaning, so finite differences in q and in the attention heads see what backward computes.
  // W enters A too: its check uses offset 0 (A = 0), where that path vanishes.
  for (const double offset_scale : {0.7, 0.0}) {
    CAPTURE(offset_scale);
    const Matrix offset = formula(N, n, offset_scale, 2.2).cwiseAbs();
    const auto loss = [&] {
      Matrix out;
      mixer.forward(q, s, u, q + offset, out);
      return weighted_sum(out, w);
    };
    Matrix q_tot, dq;
    DuplexMixer::Cache cache;
    for (auto* p : mixer.parameters()) p->zero_grad();
    mixer.forward(q, s, u, q + offset, q_tot, &cache);
    mixer.backward(cache, w, &dq);
    const bool heads = offset_scale > 0.0;
    for (auto* p : mixer.parameters()) {
      const bool head_param = p->name.find("si_weight") != std::string::npos;
      if (head_param != heads) continue;
      CAPTURE(p->name);
      CHECK(gradient_mismatches(p->value, p->grad, loss) == 0);
      if (!heads) continue;
      CHECK(p->grad.norm() > 0.0f);  // the advantage term reaches every head
    }
    CHECK(gradient_mismatches(q, dq, loss) == 0);
    // dQ_tot/dQ_i is w_i: the advantage term adds nothing to the agents' gradient.
    CHECK(max_abs_diff(dq, ((cache.w_raw.array().abs() + 1e-10f).colwise() * w.col(0).array()).matrix()) < 1e-6);
    if (heads) {
      // A gradient off by 0.05 in one head entry is caught.
      Matrix wrong = mixer.action_extractors[1].layers[0].weight.grad;
      wrong(1, 2) += 0.05f;
      CHECK(gradient_mismatches(mixer.action_extractors[1].layers[0].weight.value, wrong, loss, false) == 1);
    } else {
      for (int k = 0; k < sh.kernels; ++k)
        CHECK(mixer.key_extractors[std::size_t(k)].layers[0].weight.grad.isZero(0));  // A = 0
    }
  }
}

TEST_CASE("nn: DuplexMixer is the sum of transformed utilities where every agent is greedy") {
  // With Q_i = max Q_i the advantage vanishes: Q_tot = sum_i (w_i Q_i + v_i), whatever lambda.
  DuplexMixerShape sh = small_shape();
  const int n = sh.n_agents, N = 5;
  DuplexMixer mixer(sh);
  std::mt19937_64 rng(3);
  mixer.reset_parameters(rng);
  const Matrix q = formula(N, n, 1.0, 0.2), s = formula(N, sh.state_dim, 1.0, 0.9);
  Matrix a, b;
  DuplexMixer::Cache cache;
  mixer.forward(q, s, joint_actions(N, n, sh.n_actions), q, a, &cache);
  const Matrix expect = ((cache.w_raw.array().abs() + 1e-10f) * q.array() + cache.v.array()).rowwise().sum().matrix();
  CHECK(max_abs_diff(a, expect) < 1e-6);
  mixer.forward(q, s, Matrix::Zero(N, n * sh.n_actions), q, b);
  CHECK(max_abs_diff(a, b) == 0.0);
}

TEST_CASE("nn: DuplexMixer names single- and three-layer heads like torch, rejects bad shapes") {
  DuplexMixerShape sh = small_shape();
  sh.adv_layers = 1;
  DuplexMixer one(sh);
  CHECK(one.key_extractors[0].layers.size() == 1);
  CHECK(one.parameters()[8]->name == "mixer.si_weight.key_extractors.0.weight");
  sh.adv_layers = 3;
  DuplexMixer three(sh);
  CHECK(three.key_extractors[1].parameters()[4]->name == "mixer.si_weight.key_extractors.1.4.weight");
  sh.adv_layers = 4;
  CHECK_THROWS_WITH_AS(DuplexMixer{sh}, doctest::Contains("adv_layers must be 1, 2 or 3"), std::invalid_argument);
  sh = small_shape();
  sh.kernels = 0;
  CHECK_THROWS_AS(DuplexMixer{sh}, std::invalid_argument);

  DuplexMixer mixer(small_shape());
  Matrix q_tot, dq;
  DuplexMixer::Cache cache;
  const Matrix q = Matrix::Zero(5, 3), s = Matrix::Zero(5, 4), u = Matrix::Zero(5, 6);
  CHECK_THROWS_WITH_AS(mixer.forward(q, s, Matrix::Zero(5, 5), q, q_tot), doctest::Contains("actions is 5x5, expected 5x6"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(mixer.forward(q, s, u, Matrix::Zero(4, 3), q_tot), doctest::Contains("max_q is 4x3, expected 5x3"),
                       std::invalid_argument);
  mixer.forward(q, s, u, q, q_tot, &cache);
  CHECK_THROWS_WITH_AS(mixer.backward(cache, Matrix::Zero(4, 1), &dq), doctest::Contains("dq_tot is 4x1, expected 5x1"),
                       std::invalid_argument);
}
