#pragma once
// Optimisers with PyTorch's numerics, gradient clipping, and their state for checkpoints.
//   Adam:    m = b1 m + (1-b1) g; v = b2 v + (1-b2) g^2;
//            p -= lr * (m / (1-b1^t)) / (sqrt(v / (1-b2^t)) + eps)      (torch.optim.Adam)
//   RMSprop: v = alpha v + (1-alpha) g^2; p -= lr * g / (sqrt(v) + eps)  (eps outside the sqrt)
#include <iosfwd>
#include <string>

#include "common/validity.hpp"
#include "nn/tensor.hpp"

namespace spd::nn {

struct AdamOptions : Validated<AdamOptions> {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8, weight_decay = 0.0;

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};
struct RMSpropOptions : Validated<RMSpropOptions> {
  double lr = 1e-2, alpha = 0.99, eps = 1e-8, weight_decay = 0.0;

 private:
  friend Validated;
  std::string first_problem() const;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual void step() = 0;
  void zero_grad();
  const ParameterList& parameters() const { return params_; }
  // Binary state (step count and moment buffers), checked against the parameter shapes on load.
  virtual void save_state(std::ostream& out) const = 0;
  virtual void load_state(std::istream& in) = 0;

 protected:
  explicit Optimizer(ParameterList params) : params_(std::move(params)) {}
  ParameterList params_;
};

class Adam final : public Optimizer {
 public:
  Adam(ParameterList params, const AdamOptions& options);
  void step() override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;
  long long step_count() const { return t_; }

 private:
  AdamOptions o_;
  long long t_ = 0;
  std::vector<Matrix> m_, v_;
};

class RMSprop final : public Optimizer {
 public:
  RMSprop(ParameterList params, const RMSpropOptions& options);
  void step() override;
  void save_state(std::ostream& out) const override;
  void load_state(std::istream& in) override;

 private:
  RMSpropOptions o_;
  std::vector<Matrix> v_;
};

// torch.nn.utils.clip_grad_norm_: total L2 norm over all gradients; when it exceeds max_norm the
// gradients are scaled by max_norm / (norm + 1e-6). Returns the norm before clipping.
double clip_grad_norm(const ParameterList& params, double max_norm);

// Parameters in a small binary format (name, shape, float32 data); load checks every name and
// shape and throws std::runtime_error naming the first mismatch.
void save_parameters(std::ostream& out, const ParameterList& params);
void load_parameters(std::istream& in, const ParameterList& params);
// Copies values (not gradients) from src to dst, e.g. for target networks; shapes must match.
void copy_parameters(const ParameterList& src, const ParameterList& dst);

}  // namespace spd::nn
