#include "nn/optim.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "nn/binary_io.hpp"

namespace spd::nn {

namespace {

constexpr char kAdamMagic[9] = "SPDADAM_";
constexpr char kRmspropMagic[9] = "SPDRMSP_";
constexpr std::uint32_t kStateVersion = 1;

std::string field_message(const char* type, const char* field, const char* rule, double value) {
  std::ostringstream s;
  s << type << "." << field << " must be " << rule << " (got " << value << ")";
  return s.str();
}

void check_params(const ParameterList& params, const char* where) {
  for (const Parameter* p : params)
    if (p == nullptr) throw std::invalid_argument(std::string(where) + ": null parameter");
}

std::vector<Matrix> zero_buffers(const ParameterList& params) {
  std::vector<Matrix> out;
  out.reserve(params.size());
  for (const Parameter* p : params) out.push_back(Matrix::Zero(p->value.rows(), p->value.cols()));
  return out;
}

void check_grad(const Parameter& p, const char* where) {
  if (p.grad.rows() != p.value.rows() || p.grad.cols() != p.value.cols())
    throw std::runtime_error(std::string(where) + ": the gradient of '" + p.name + "' is " +
                             std::to_string(p.grad.rows()) + "x" + std::to_string(p.grad.cols()) +
                             ", the parameter " + std::to_string(p.value.rows()) + "x" +
                             std::to_string(p.value.cols()));
}

// Writes the moment buffers after the header; each is tagged with its parameter's name and
// shape so that a state is never loaded into a different model.
void write_buffers(detail::BinaryWriter& w, const ParameterList& params,
                   const std::vector<const std::vector<Matrix>*>& buffers) {
  w.number<std::uint64_t>(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) {
    w.string(params[i]->name);
    w.shape(params[i]->value);
    for (const auto* b : buffers) w.data((*b)[i]);
  }
}

constexpr detail::TableWords kStateWords{"state", "optimiser", "the state of"};

}  // namespace

std::string AdamOptions::first_problem() const {
  if (!(lr > 0.0 && std::isfinite(lr))) return field_message("AdamOptions", "lr", "> 0 and finite", lr);
  if (!(beta1 >= 0.0 && beta1 < 1.0)) return field_message("AdamOptions", "beta1", "in [0, 1)", beta1);
  if (!(beta2 >= 0.0 && beta2 < 1.0)) return field_message("AdamOptions", "beta2", "in [0, 1)", beta2);
  if (!(eps > 0.0)) return field_message("AdamOptions", "eps", "> 0", eps);
  if (!(weight_decay >= 0.0 && std::isfinite(weight_decay)))
    return field_message("AdamOptions", "weight_decay", ">= 0 and finite", weight_decay);
  return {};
}

std::string RMSpropOptions::first_problem() const {
  if (!(lr > 0.0 && std::isfinite(lr))) return field_message("RMSpropOptions", "lr", "> 0 and finite", lr);
  if (!(alpha >= 0.0 && alpha < 1.0)) return field_message("RMSpropOptions", "alpha", "in [0, 1)", alpha);
  if (!(eps > 0.0)) return field_message("RMSpropOptions", "eps", "> 0", eps);
  if (!(weight_decay >= 0.0 && std::isfinite(weight_decay)))
    return field_message("RMSpropOptions", "weight_decay", ">= 0 and finite", weight_decay);
  return {};
}

void Optimizer::zero_grad() {
  for (Parameter* p : params_) p->zero_grad();
}

Adam::Adam(ParameterList params, const AdamOptions& options)
    : Optimizer(std::move(params)), o_(options) {
  if (std::string e; !o_.is_valid(&e)) throw std::invalid_argument("Adam: " + e);
  check_params(params_, "Adam");
  m_ = zero_buffers(params_);
  v_ = zero_buffers(params_);
}

void Adam::step() {
  for (const Parameter* p : params_) check_grad(*p, "Adam::step");
  ++t_;
  // Scalars rounded to float where torch's kernels take them as float; the bias corrections
  // are computed in double as torch computes them in Python.
  const double bc1 = 1.0 - std::pow(o_.beta1, static_cast<double>(t_));
  const double bc2 = 1.0 - std::pow(o_.beta2, static_cast<double>(t_));
  const float b1 = static_cast<float>(o_.beta1), b2 = static_cast<float>(o_.beta2);
  const float one_b1 = static_cast<float>(1.0 - o_.beta1), one_b2 = static_cast<float>(1.0 - o_.beta2);
  const float neg_step = static_cast<float>(-(o_.lr / bc1));
  const float bc2_sqrt = static_cast<float>(std::sqrt(bc2));
  const float eps = static_cast<float>(o_.eps), wd = static_cast<float>(o_.weight_decay);
  for (std::size_t i = 0; i < params_.size(); ++i) {
    auto p = params_[i]->value.array();
    const auto g0 = params_[i]->grad.array();
    auto m = m_[i].array();
    auto v = v_[i].array();
    if (wd != 0.0f) {
      m = m * b1 + one_b1 * (g0 + wd * p);
      v = v * b2 + (one_b2 * (g0 + wd * p)) * (g0 + wd * p);
    } else {
      m = m * b1 + one_b1 * g0;
      v = v * b2 + (one_b2 * g0) * g0;
    }
    p += (neg_step * m) / (v.sqrt() / bc2_sqrt + eps);
  }
}

void Adam::save_state(std::ostream& out) const {
  detail::BinaryWriter w(out);
  w.header(kAdamMagic, kStateVersion);
  w.number<std::int64_t>(t_);
  write_buffers(w, params_, {&m_, &v_});
  w.finish("Adam::save_state");
}

void Adam::load_state(std::istream& in) {
  detail::BinaryReader r(in, "Adam::load_state");
  r.header(kAdamMagic, "an Adam state", kStateVersion);
  const auto t = r.number<std::int64_t>("the step count");
  if (t < 0) r.fail("negative step count " + std::to_string(t));
  auto mv = detail::read_parameter_table(r, params_, 2, kStateWords);
  t_ = t;
  m_ = std::move(mv[0]);
  v_ = std::move(mv[1]);
}

RMSprop::RMSprop(ParameterList params, const RMSpropOptions& options)
    : Optimizer(std::move(params)), o_(options) {
  if (std::string e; !o_.is_valid(&e)) throw std::invalid_argument("RMSprop: " + e);
  check_params(params_, "RMSprop");
  v_ = zero_buffers(params_);
}

void RMSprop::step() {
  for (const Parameter* p : params_) check_grad(*p, "RMSprop::step");
  const float alpha = static_cast<float>(o_.alpha), one_alpha = static_cast<float>(1.0 - o_.alpha);
  const float neg_lr = static_cast<float>(-o_.lr), eps = static_cast<float>(o_.eps);
  const float wd = static_cast<float>(o_.weight_decay);
  for (std::size_t i = 0; i < params_.size(); ++i) {
    auto p = params_[i]->value.array();
    const auto g0 = params_[i]->grad.array();
    auto v = v_[i].array();
    if (wd != 0.0f) {
      v = v * alpha + (one_alpha * (g0 + wd * p)) * (g0 + wd * p);
      p += (neg_lr * (g0 + wd * p)) / (v.sqrt() + eps);
    } else {
      v = v * alpha + (one_alpha * g0) * g0;
      p += (neg_lr * g0) / (v.sqrt() + eps);
    }
  }
}

void RMSprop::save_state(std::ostream& out) const {
  detail::BinaryWriter w(out);
  w.header(kRmspropMagic, kStateVersion);
  write_buffers(w, params_, {&v_});
  w.finish("RMSprop::save_state");
}

void RMSprop::load_state(std::istream& in) {
  detail::BinaryReader r(in, "RMSprop::load_state");
  r.header(kRmspropMagic, "an RMSprop state", kStateVersion);
  v_ = std::move(detail::read_parameter_table(r, params_, 1, kStateWords)[0]);
}

double clip_grad_norm(const ParameterList& params, double max_norm) {
  if (!(max_norm >= 0.0)) throw std::invalid_argument("clip_grad_norm: max_norm must be >= 0");
  double sq = 0.0;
  for (const Parameter* p : params) sq += p->grad.cast<double>().squaredNorm();
  const double total = std::sqrt(sq);
  const double coef = max_norm / (total + 1e-6);
  if (coef < 1.0) {
    const float c = static_cast<float>(coef);
    for (Parameter* p : params) p->grad *= c;
  }
  return total;
}

}  // namespace spd::nn
