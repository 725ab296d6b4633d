#pragma once
// QMIX hyperparameters, defaults as in the SPD code (pymarl2 NQLearner; see docs/qmix.md and
// docs/reference-code.md, "Learner" and "Hyperparameters"). Plain data.
#include <string>

#include "common/validity.hpp"

namespace spd::marl {

enum class OptimizerKind { Adam, RMSprop };
// The mixing network: QMIX's monotone hypernetwork mixer (the SPD code's), or QPLEX's duplex
// dueling mixer (pymarl2's dmaq_qatten_learner with qplex.yaml; nn/duplex_mixer.hpp).
enum class MixerKind { Qmix, Qplex };
inline const char* learner_name(MixerKind m) { return m == MixerKind::Qplex ? "QPLEX" : "QMIX"; }

struct QmixConfig : Validated<QmixConfig> {
  // Networks
  int rnn_hidden_dim = 256;      // agent GRU width (pymarl: 64)
  MixerKind mixer = MixerKind::Qmix;
  int mixing_embed_dim = 32;     // QMIX only
  int hypernet_embed = 64;       // QMIX's hypernetworks; QPLEX's W and V
  int qplex_kernels = 4;         // QPLEX attention heads (pymarl2 num_kernel)
  int qplex_adv_layers = 2;      // layers of each head's networks, 1-3 (adv_hypernet_layers)
  int qplex_adv_embed = 64;      // their hidden width (adv_hypernet_embed)
  bool obs_last_action = true;   // agent input gets the one-hot last action
  bool obs_agent_id = true;      // agent input gets the one-hot agent id
  // Learning
  double gamma = 0.99;
  double td_lambda = 0.6;        // TD(lambda) targets; 0 gives one-step targets
  bool double_q = true;
  OptimizerKind optimizer = OptimizerKind::Adam;
  double lr = 1e-3;
  double adam_beta1 = 0.9, adam_beta2 = 0.999, adam_eps = 1e-8;
  double rmsprop_alpha = 0.99, rmsprop_eps = 1e-5;
  double grad_norm_clip = 10.0;
  int target_update_interval = 200;  // episodes between hard target copies
  // Replay
  int buffer_size = 5000;        // episodes
  int batch_size = 128;          // episodes per update
  // Exploration (linear in environment steps)
  double epsilon_start = 1.0, epsilon_finish = 0.05;
  int epsilon_anneal_time = 100000;
  // Time-limit ends: terminal as the reference stores them (false), or bootstrapped (true).
  bool bootstrap_time_limit = false;

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

}  // namespace spd::marl
