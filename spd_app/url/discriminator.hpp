#pragma once
// The skill discriminator q_phi(z | s) of DIAYN and of the DSR metric (the reference's
// model.Discriminator): MLP inputs -> hidden -> hidden -> classes with ReLU, Xavier-uniform
// weights (gain 1) and zero biases, trained by Adam on the softmax cross-entropy
// -mean log q(z | s). Inputs are rows of a float matrix (rows = samples).
#include <iosfwd>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "nn/layers.hpp"
#include "nn/optim.hpp"
#include "nn/tensor.hpp"

namespace spd::url {

// log_softmax of each row, stable: x - max - log sum exp(x - max).
void log_softmax_rows(const nn::ConstMatrixRef& logits, nn::Matrix& out);

class Discriminator {
 public:
  Discriminator(int inputs, int classes, int hidden, double lr, std::mt19937_64& rng);
  // The optimiser holds pointers to the layers' parameters.
  Discriminator(const Discriminator&) = delete;
  Discriminator& operator=(const Discriminator&) = delete;

  int inputs() const { return l1_.in_features(); }
  int classes() const { return l3_.out_features(); }
  int hidden() const { return l1_.out_features(); }

  // -mean_i log q(labels_i | x_i), with the gradients written (not accumulated) into the
  // parameters' grad; no optimiser step.
  double loss_and_gradients(const nn::ConstMatrixRef& x, std::span<const int> labels);
  // One Adam step on the batch; returns the loss before the step.
  double fit_step(const nn::ConstMatrixRef& x, std::span<const int> labels);
  // `steps` fit steps, each on min(batch, rows) rows of (x, labels) drawn uniformly without
  // replacement (the DSR metric: 1000 steps of 200). Returns the last step's loss.
  double fit(const nn::ConstMatrixRef& x, std::span<const int> labels, int steps, int batch, std::mt19937_64& rng);

  // log q(. | x_i) for every row: rows x classes.
  void log_probs(const nn::ConstMatrixRef& x, nn::Matrix& out) const;
  // log q(labels_i | x_i) for every row.
  std::vector<double> log_prob(const nn::ConstMatrixRef& x, std::span<const int> labels) const;

  nn::ParameterList parameters();
  long long steps_taken() const { return opt_->step_count(); }

  // Parameters and Adam state; load() checks every shape and throws std::runtime_error.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  void check_batch(const nn::ConstMatrixRef& x, std::span<const int> labels, const char* where) const;
  void forward(const nn::ConstMatrixRef& x, nn::Matrix& h1, nn::Matrix& h2, nn::Matrix& logits) const;
  nn::Linear l1_, l2_, l3_;
  std::unique_ptr<nn::Adam> opt_;
  nn::Matrix h1_, h2_, logits_, dlogits_, dh2_, dh1_;  // scratch of the training pass
};

}  // namespace spd::url
