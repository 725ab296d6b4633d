#pragma once
// QMIX sizes small enough for loop tests (pretraining, fine-tuning): a batch after two episodes,
// target copies every five.
#include "marl/qmix_config.hpp"

namespace spd::test {

inline marl::QmixConfig tiny_qmix() {
  marl::QmixConfig c;
  c.rnn_hidden_dim = 8;
  c.mixing_embed_dim = 4;
  c.hypernet_embed = 8;
  c.batch_size = 2;
  c.buffer_size = 20;
  c.target_update_interval = 5;
  return c;
}

}  // namespace spd::test
