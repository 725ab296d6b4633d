#pragma once
// GRUCell with PyTorch's equations and gate order (rows of weight_ih / weight_hh: r, z, n):
//   r = sigma(W_ir x + b_ir + W_hr h + b_hr)      z = sigma(W_iz x + b_iz + W_hz h + b_hz)
//   n = tanh(W_in x + b_in + r * (W_hn h + b_hn))  h' = (1 - z) * n + z * h
// Sequences are step-major: rows t*N .. t*N+N-1 of an input hold step t of the N sequences.
// The input projection of all steps is one matrix product; only the hidden projection runs
// step by step; backpropagation through time accumulates the weight gradients as one product
// per weight at the end.
#include <random>

#include "nn/tensor.hpp"

namespace spd::nn {

class GRUCell {
 public:
  GRUCell() = default;
  // Parameters are zero until reset_parameters; their names are name + ".weight_ih" etc.
  GRUCell(int input_size, int hidden_size, const std::string& name);
  // PyTorch default: every parameter ~ U(-1/sqrt(H), 1/sqrt(H)).
  void reset_parameters(std::mt19937_64& rng);
  int input_size() const;
  int hidden_size() const;

  // One step for acting: x N x in, h N x H -> h_out N x H (may alias h).
  void step(const ConstMatrixRef& x, const ConstMatrixRef& h, Matrix& h_out) const;

  // What forward_sequence keeps for backward_sequence.
  struct Cache {
    int steps = 0, batch = 0;
    Matrix h;      // (T+1)*N x H: h_0 (zeros or given) then h_1..h_T
    Matrix gates;  // T*N x 3H: r, z, n after their nonlinearities
    Matrix hn;     // T*N x H: W_hn h + b_hn (needed for dr)
    Matrix work;   // N x 3H: one step's hidden projection (scratch, kept to avoid reallocating)
  };
  // x: T*N x in (step-major). h0: N x H, or empty for zeros. Writes h_all: T*N x H (h_1..h_T).
  void forward_sequence(const ConstMatrixRef& x, int steps, int batch, const Matrix& h0,
                        Matrix& h_all, Cache& cache) const;
  // The same without copying the outputs out: they stay in the cache, see outputs().
  void forward_sequence(const ConstMatrixRef& x, int steps, int batch, const Matrix& h0, Cache& cache) const;
  // h_1..h_T of the last forward_sequence (T*N x H), a view into the cache.
  static auto outputs(const Cache& cache) {
    return cache.h.bottomRows(Eigen::Index(cache.steps) * cache.batch);
  }
  // dh_all: T*N x H, the loss gradient w.r.t. each output h_t (not counting the recurrence).
  // Accumulates parameter gradients; writes dx (T*N x in) when not null.
  void backward_sequence(const ConstMatrixRef& x, const Cache& cache, const ConstMatrixRef& dh_all,
                         Matrix* dx);
  // The same, and writes the loss gradient w.r.t. h0 (N x H) when dh0 is not null.
  void backward_sequence(const ConstMatrixRef& x, const Cache& cache, const ConstMatrixRef& dh_all,
                         Matrix* dx, Matrix* dh0);
  ParameterList parameters();
  Parameter weight_ih;  // 3H x in
  Parameter weight_hh;  // 3H x H
  Parameter bias_ih;    // 1 x 3H
  Parameter bias_hh;    // 1 x 3H

 private:
  // Backward's buffers (T*N x 3H gradients of the hidden projection, T*N x H of the input
  // projection's n part, the N x H recurrent gradient), kept so that equal-sized batches do
  // not reallocate. A copy of the cell (e.g. a target network) starts with empty ones.
  struct Scratch {
    Matrix dgh, dan, carry, bias_sum;
    Scratch() = default;
    Scratch(const Scratch&) {}
    Scratch& operator=(const Scratch&) { return *this; }
  };
  Scratch scratch_;
};

}  // namespace spd::nn
