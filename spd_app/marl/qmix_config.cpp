#include "marl/qmix_config.hpp"

#include <cmath>

namespace spd::marl {

std::string QmixConfig::first_problem() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (rnn_hidden_dim < 1) return "qmix.rnn_hidden_dim must be >= 1";
  if (mixing_embed_dim < 1) return "qmix.mixing_embed_dim must be >= 1";
  if (hypernet_embed < 1) return "qmix.hypernet_embed must be >= 1";
  if (qplex_kernels < 1) return "qmix.qplex_kernels must be >= 1";
  if (qplex_adv_layers < 1 || qplex_adv_layers > 3) return "qmix.qplex_adv_layers must be 1, 2 or 3";
  if (qplex_adv_embed < 1) return "qmix.qplex_adv_embed must be >= 1";
  if (mixer == MixerKind::Qplex && !double_q)
    return "qmix.mixer = qplex needs qmix.double_q = true (its targets use the online network's greedy actions, as pymarl2's)";
  if (!(gamma >= 0.0 && gamma <= 1.0)) return "qmix.gamma must be in [0, 1]";
  if (!(td_lambda >= 0.0 && td_lambda <= 1.0)) return "qmix.td_lambda must be in [0, 1]";
  if (!positive(lr)) return "qmix.lr must be a positive number";
  if (!(adam_beta1 >= 0.0 && adam_beta1 < 1.0)) return "qmix.adam_beta1 must be in [0, 1)";
  if (!(adam_beta2 >= 0.0 && adam_beta2 < 1.0)) return "qmix.adam_beta2 must be in [0, 1)";
  if (!positive(adam_eps)) return "qmix.adam_eps must be positive";
  if (!(rmsprop_alpha >= 0.0 && rmsprop_alpha < 1.0)) return "qmix.rmsprop_alpha must be in [0, 1)";
  if (!positive(rmsprop_eps)) return "qmix.rmsprop_eps must be positive";
  if (!(grad_norm_clip > 0.0)) return "qmix.grad_norm_clip must be positive (use a large value to disable)";
  if (target_update_interval < 1) return "qmix.target_update_interval must be >= 1 episode";
  if (buffer_size < 1) return "qmix.buffer_size must be >= 1 episode";
  if (batch_size < 1) return "qmix.batch_size must be >= 1 episode";
  if (batch_size > buffer_size) return "qmix.batch_size must not exceed qmix.buffer_size";
  if (!(epsilon_start >= 0.0 && epsilon_start <= 1.0)) return "qmix.epsilon_start must be in [0, 1]";
  if (!(epsilon_finish >= 0.0 && epsilon_finish <= 1.0)) return "qmix.epsilon_finish must be in [0, 1]";
  if (epsilon_anneal_time < 0) return "qmix.epsilon_anneal_time must be >= 0";
  return {};
}

}  // namespace spd::marl
