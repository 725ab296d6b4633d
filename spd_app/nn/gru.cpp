#include "nn/gru.hpp"

#include <cmath>
#include <stdexcept>

#include "nn/detail.hpp"

namespace spd::nn {

namespace {

using Arr = Eigen::Map<Eigen::ArrayXf>;
using CArr = Eigen::Map<const Eigen::ArrayXf>;
using Index = Eigen::Index;

// Below this many elements a parallel region costs more than the loop it splits (two cores).
constexpr Index kParallelElements = 65536;

// The gate nonlinearities of `rows` sequences for one step, one contiguous row at a time.
// gates: on entry W_i x + b_i (r, z, n blocks of H), on exit r, z, n. gh: W_h h + b_h.
// hn (may be null) receives the n block of gh; h = (1 - z) n + z hprev may alias hprev.
void gates_forward(Index rows, Index H, float* gates, const float* gh, const float* hprev,
                   Index hprev_stride, float* hn, float* h, Index h_stride) {
#pragma omp parallel for schedule(static) if (rows * H > kParallelElements)
  for (Index i = 0; i < rows; ++i) {
    float* g = gates + i * 3 * H;
    const float* a = gh + i * 3 * H;
    Arr r(g, H), z(g + H, H), n(g + 2 * H, H);
    const CArr hn_i(a + 2 * H, H);
    r = (r + CArr(a, H)).logistic();
    z = (z + CArr(a + H, H)).logistic();
    n = (n + r * hn_i).tanh();
    if (hn != nullptr) Arr(hn + i * H, H) = hn_i;
    const CArr hp(hprev + i * hprev_stride, H);
    Arr(h + i * h_stride, H) = n + z * (hp - n);
  }
}

// Gate gradients of one step. carry holds dL/dh_t from the later steps on entry and the direct
// part z * dh_t of dL/dh_{t-1} on exit (the caller adds dgh W_hh). dgh = dL/d(W_h h + b_h);
// dL/d(W_i x + b_i) equals dgh in the r and z blocks and is dan in the n block.
void gates_backward(Index rows, Index H, const float* gates, const float* hn, const float* hprev,
                    const float* dh, Index dh_stride, float* carry, float* dgh, float* dan) {
#pragma omp parallel for schedule(static) if (rows * H > kParallelElements)
  for (Index i = 0; i < rows; ++i) {
    const float* g = gates + i * 3 * H;
    const CArr r(g, H), z(g + H, H), n(g + 2 * H, H);
    const CArr hn_i(hn + i * H, H), hp(hprev + i * H, H);
    Arr c(carry + i * H, H);
    c += CArr(dh + i * dh_stride, H);
    Arr an(dan + i * H, H);
    an = c * (1.0f - z) * (1.0f - n.square());
    float* d = dgh + i * 3 * H;
    Arr(d, H) = an * hn_i * r * (1.0f - r);
    Arr(d + H, H) = c * (hp - n) * z * (1.0f - z);
    Arr(d + 2 * H, H) = an * r;
    c *= z;
  }
}

}  // namespace

GRUCell::GRUCell(int input_size, int hidden_size, const std::string& name) {
  if (input_size <= 0 || hidden_size <= 0)
    throw std::invalid_argument("GRUCell '" + name + "': input_size and hidden_size must be > 0");
  detail::init_parameter(weight_ih, name + ".weight_ih", 3 * hidden_size, input_size);
  detail::init_parameter(weight_hh, name + ".weight_hh", 3 * hidden_size, hidden_size);
  detail::init_parameter(bias_ih, name + ".bias_ih", 1, 3 * hidden_size);
  detail::init_parameter(bias_hh, name + ".bias_hh", 1, 3 * hidden_size);
}

void GRUCell::reset_parameters(std::mt19937_64& rng) {
  const float bound = 1.0f / std::sqrt(static_cast<float>(hidden_size()));
  for (Parameter* p : parameters()) detail::fill_uniform(p->value, bound, rng);
}

int GRUCell::input_size() const { return static_cast<int>(weight_ih.value.cols()); }
int GRUCell::hidden_size() const { return static_cast<int>(weight_hh.value.cols()); }

void GRUCell::step(const ConstMatrixRef& x, const ConstMatrixRef& h, Matrix& h_out) const {
  const Index N = x.rows(), H = hidden_size();
  detail::check_shape("GRUCell::step", "x", x.rows(), x.cols(), N, input_size());
  detail::check_shape("GRUCell::step", "h", h.rows(), h.cols(), N, H);
  // Acting calls this every environment step; per-thread buffers keep it allocation-free.
  thread_local Matrix gates, gh;
  gates.resize(N, 3 * H);
  gates.rowwise() = bias_ih.value.row(0);
  gates.noalias() += x * weight_ih.value.transpose();
  gh.resize(N, 3 * H);
  gh.rowwise() = bias_hh.value.row(0);
  gh.noalias() += h * weight_hh.value.transpose();
  // h is fully read into gh above; the gate loop reads each h element before writing it.
  const float* hprev = h.data();
  const Index hprev_stride = h.outerStride();
  h_out.resize(N, H);
  gates_forward(N, H, gates.data(), gh.data(), hprev, hprev_stride, nullptr, h_out.data(), H);
}

void GRUCell::forward_sequence(const ConstMatrixRef& x, int steps, int batch, const Matrix& h0,
                               Matrix& h_all, Cache& cache) const {
  forward_sequence(x, steps, batch, h0, cache);
  h_all = outputs(cache);
}

void GRUCell::forward_sequence(const ConstMatrixRef& x, int steps, int batch, const Matrix& h0,
                               Cache& cache) const {
  if (steps <= 0 || batch <= 0)
    throw std::invalid_argument("GRUCell::forward_sequence: steps and batch must be > 0");
  const Index T = steps, N = batch, TN = T * N, H = hidden_size();
  detail::check_shape("GRUCell::forward_sequence", "x", x.rows(), x.cols(), TN, input_size());
  if (h0.size() != 0) detail::check_shape("GRUCell::forward_sequence", "h0", h0.rows(), h0.cols(), N, H);
  cache.steps = steps;
  cache.batch = batch;
  cache.h.resize((T + 1) * N, H);
  cache.gates.resize(TN, 3 * H);
  cache.hn.resize(TN, H);
  cache.work.resize(N, 3 * H);
  if (h0.size() == 0)
    cache.h.topRows(N).setZero();
  else
    cache.h.topRows(N) = h0;
  cache.gates.rowwise() = bias_ih.value.row(0);
  cache.gates.noalias() += x * weight_ih.value.transpose();
  for (Index t = 0; t < T; ++t) {
    cache.work.rowwise() = bias_hh.value.row(0);
    cache.work.noalias() += cache.h.middleRows(t * N, N) * weight_hh.value.transpose();
    gates_forward(N, H, cache.gates.row(t * N).data(), cache.work.data(),
                  cache.h.row(t * N).data(), H, cache.hn.row(t * N).data(),
                  cache.h.row((t + 1) * N).data(), H);
  }
}

void GRUCell::backward_sequence(const ConstMatrixRef& x, const Cache& cache,
                                const ConstMatrixRef& dh_all, Matrix* dx) {
  backward_sequence(x, cache, dh_all, dx, nullptr);
}

void GRUCell::backward_sequence(const ConstMatrixRef& x, const Cache& cache,
                                const ConstMatrixRef& dh_all, Matrix* dx, Matrix* dh0) {
  const Index T = cache.steps, N = cache.batch, TN = T * N, H = hidden_size();
  if (T <= 0 || N <= 0 || cache.h.rows() != (T + 1) * N || cache.gates.rows() != TN ||
      cache.gates.cols() != 3 * H || cache.hn.rows() != TN)
    throw std::invalid_argument("GRUCell::backward_sequence: cache does not come from a forward_sequence of this cell");
  detail::check_shape("GRUCell::backward_sequence", "x", x.rows(), x.cols(), TN, input_size());
  detail::check_shape("GRUCell::backward_sequence", "dh_all", dh_all.rows(), dh_all.cols(), TN, H);
  for (Parameter* p : parameters()) detail::ensure_grad(*p);

  Matrix& dgh = scratch_.dgh;
  Matrix& dan = scratch_.dan;
  Matrix& carry = scratch_.carry;
  dgh.resize(TN, 3 * H);
  dan.resize(TN, H);
  carry.setZero(N, H);
  for (Index t = T - 1; t >= 0; --t) {
    gates_backward(N, H, cache.gates.row(t * N).data(), cache.hn.row(t * N).data(),
                   cache.h.row(t * N).data(), dh_all.data() + t * N * dh_all.outerStride(),
                   dh_all.outerStride(), carry.data(), dgh.row(t * N).data(),
                   dan.row(t * N).data());
    // The recurrent part of dL/dh_{t-1}; after step 0 it is dL/dh0, wanted only on request.
    if (t > 0 || dh0 != nullptr) carry.noalias() += dgh.middleRows(t * N, N) * weight_hh.value;
  }
  if (dh0 != nullptr) *dh0 = carry;

  weight_hh.grad.noalias() += dgh.transpose() * cache.h.topRows(TN);
  weight_ih.grad.topRows(2 * H).noalias() += dgh.leftCols(2 * H).transpose() * x;
  weight_ih.grad.bottomRows(H).noalias() += dan.transpose() * x;
  Matrix& bsum = scratch_.bias_sum;
  bsum.setZero(1, 3 * H);
  detail::add_column_sums(dgh, bsum.data());
  bias_hh.grad += bsum;
  bias_ih.grad.leftCols(2 * H) += bsum.leftCols(2 * H);
  detail::add_column_sums(dan, bias_ih.grad.data() + 2 * H);
  if (dx != nullptr) {
    dx->resize(TN, input_size());
    dx->noalias() = dgh.leftCols(2 * H) * weight_ih.value.topRows(2 * H);
    dx->noalias() += dan * weight_ih.value.bottomRows(H);
  }
}

ParameterList GRUCell::parameters() { return {&weight_ih, &weight_hh, &bias_ih, &bias_hh}; }

}  // namespace spd::nn
