#include "url/discriminator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "marl/binary_io.hpp"
#include "url/sampling.hpp"

namespace spd::url {

namespace bin = spd::marl::bin;

namespace {

// torch.nn.init.xavier_uniform_(gain 1): U(-a, a), a = sqrt(6 / (fan_in + fan_out)); uniform
// draws from the generator's top 24 bits, identical on every standard library.
void xavier_uniform(nn::Matrix& w, std::mt19937_64& rng) {
  const double a = std::sqrt(6.0 / double(w.rows() + w.cols()));
  for (Eigen::Index k = 0; k < w.size(); ++k) {
    const double u = double(rng() >> 40) * 0x1.0p-24;
    w.data()[k] = static_cast<float>(a * (2.0 * u - 1.0));
  }
}

void init_layer(nn::Linear& l, std::mt19937_64& rng) {
  xavier_uniform(l.weight.value, rng);
  l.bias.value.setZero();
}

}  // namespace

void log_softmax_rows(const nn::ConstMatrixRef& logits, nn::Matrix& out) {
  out.resize(logits.rows(), logits.cols());
  for (Eigen::Index i = 0; i < logits.rows(); ++i) {
    const float mx = logits.row(i).maxCoeff();
    // The sum in double: with many classes and a dominant logit the float sum loses the tail.
    double s = 0.0;
    for (Eigen::Index j = 0; j < logits.cols(); ++j) s += std::exp(double(logits(i, j)) - double(mx));
    const auto lse = static_cast<float>(double(mx) + std::log(s));
    out.row(i) = logits.row(i).array() - lse;
  }
}

Discriminator::Discriminator(int inputs, int classes, int hidden, double lr, std::mt19937_64& rng)
    : l1_(inputs, hidden, "disc.fc1"), l2_(hidden, hidden, "disc.fc2"), l3_(hidden, classes, "disc.fc3") {
  if (classes < 2) throw std::invalid_argument("Discriminator: needs at least 2 classes");
  init_layer(l1_, rng);
  init_layer(l2_, rng);
  init_layer(l3_, rng);
  nn::AdamOptions o;
  o.lr = lr;
  if (std::string why; !o.is_valid(&why)) throw std::invalid_argument("Discriminator: " + why);
  opt_ = std::make_unique<nn::Adam>(parameters(), o);
}

nn::ParameterList Discriminator::parameters() {
  nn::ParameterList p = l1_.parameters();
  for (auto* q : l2_.parameters()) p.push_back(q);
  for (auto* q : l3_.parameters()) p.push_back(q);
  return p;
}

void Discriminator::check_batch(const nn::ConstMatrixRef& x, std::span<const int> labels, const char* where) const {
  if (x.cols() != inputs() || x.rows() < 1 || labels.size() != static_cast<std::size_t>(x.rows()))
    throw std::invalid_argument(std::string(where) + ": " + std::to_string(x.rows()) + " x " +
                                std::to_string(x.cols()) + " inputs with " + std::to_string(labels.size()) +
                                " labels (the discriminator takes " + std::to_string(inputs()) + " features)");
  for (const int y : labels)
    if (y < 0 || y >= classes())
      throw std::invalid_argument(std::string(where) + ": label " + std::to_string(y) + " outside [0, " +
                                  std::to_string(classes()) + ")");
}

void Discriminator::forward(const nn::ConstMatrixRef& x, nn::Matrix& h1, nn::Matrix& h2, nn::Matrix& logits) const {
  l1_.forward(x, h1);
  nn::relu_inplace(h1);
  l2_.forward(h1, h2);
  nn::relu_inplace(h2);
  l3_.forward(h2, logits);
}

double Discriminator::loss_and_gradients(const nn::ConstMatrixRef& x, std::span<const int> labels) {
  check_batch(x, labels, "Discriminator::loss_and_gradients");
  forward(x, h1_, h2_, logits_);
  nn::Matrix logp;
  log_softmax_rows(logits_, logp);
  const auto n = x.rows();
  double loss = 0.0;
  // d(-mean log softmax_y)/d logits = (softmax - onehot(y)) / n.
  dlogits_ = logp.array().exp();
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto y = labels[static_cast<std::size_t>(i)];
    loss -= double(logp(i, y));
    dlogits_(i, y) -= 1.0f;
  }
  dlogits_ /= static_cast<float>(n);
  for (auto* p : parameters()) p->zero_grad();
  l3_.backward(h2_, dlogits_, &dh2_);
  nn::relu_backward_inplace(h2_, dh2_);
  l2_.backward(h1_, dh2_, &dh1_);
  nn::relu_backward_inplace(h1_, dh1_);
  l1_.backward(x, dh1_, nullptr);
  return loss / double(n);
}

double Discriminator::fit_step(const nn::ConstMatrixRef& x, std::span<const int> labels) {
  const double loss = loss_and_gradients(x, labels);
  opt_->step();
  return loss;
}

double Discriminator::fit(const nn::ConstMatrixRef& x, std::span<const int> labels, int steps, int batch,
                          std::mt19937_64& rng) {
  check_batch(x, labels, "Discriminator::fit");
  if (steps < 0 || batch < 1) throw std::invalid_argument("Discriminator::fit: steps >= 0 and batch >= 1 needed");
  const int rows = static_cast<int>(x.rows()), b = std::min(batch, rows);
  nn::Matrix xb(b, x.cols());
  std::vector<int> yb(static_cast<std::size_t>(b));
  double loss = 0.0;
  for (int s = 0; s < steps; ++s) {
    const auto idx = sample_without_replacement(rng, rows, b);
    for (int i = 0; i < b; ++i) {
      xb.row(i) = x.row(idx[static_cast<std::size_t>(i)]);
      yb[static_cast<std::size_t>(i)] = labels[static_cast<std::size_t>(idx[static_cast<std::size_t>(i)])];
    }
    loss = fit_step(xb, yb);
  }
  return loss;
}

void Discriminator::log_probs(const nn::ConstMatrixRef& x, nn::Matrix& out) const {
  if (x.cols() != inputs())
    throw std::invalid_argument("Discriminator::log_probs: " + std::to_string(x.cols()) + " features, expected " +
                                std::to_string(inputs()));
  nn::Matrix h1, h2, logits;
  forward(x, h1, h2, logits);
  log_softmax_rows(logits, out);
}

std::vector<double> Discriminator::log_prob(const nn::ConstMatrixRef& x, std::span<const int> labels) const {
  check_batch(x, labels, "Discriminator::log_prob");
  nn::Matrix lp;
  log_probs(x, lp);
  std::vector<double> out(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) out[i] = double(lp(static_cast<Eigen::Index>(i), labels[i]));
  return out;
}

void Discriminator::save(std::ostream& out) const {
  bin::write_tag(out, "spd.url.discriminator.v1");
  bin::write<std::int32_t>(out, inputs());
  bin::write<std::int32_t>(out, hidden());
  bin::write<std::int32_t>(out, classes());
  // save_parameters takes a (non-const) list; saving reads the values only.
  auto& self = const_cast<Discriminator&>(*this);
  nn::save_parameters(out, self.parameters());
  opt_->save_state(out);
  if (!out) throw std::runtime_error("Discriminator::save: writing the stream failed");
}

void Discriminator::load(std::istream& in) {
  bin::expect_tag(in, "spd.url.discriminator.v1");
  const auto i = bin::read<std::int32_t>(in, "the discriminator's inputs");
  const auto h = bin::read<std::int32_t>(in, "the discriminator's hidden size");
  const auto c = bin::read<std::int32_t>(in, "the discriminator's classes");
  if (i != inputs() || h != hidden() || c != classes())
    throw std::runtime_error("discriminator checkpoint: " + std::to_string(i) + " -> " + std::to_string(h) + " -> " +
                             std::to_string(c) + " in the stream but " + std::to_string(inputs()) + " -> " +
                             std::to_string(hidden()) + " -> " + std::to_string(classes()) + " here");
  nn::load_parameters(in, parameters());
  opt_->load_state(in);
}

}  // namespace spd::url
