#pragma once
// The discriminator success rate (DSR) of Table 1 on the greedy samples, as the reference scores
// it, and a held-out accuracy beside it (docs/evaluation.md).
#include <cstdint>
#include <string>
#include <vector>

#include "common/validity.hpp"
#include "url/greedy_play.hpp"

namespace spd::url {

struct DsrOptions : Validated<DsrOptions> {
  int steps = 1000;      // discriminator updates
  int batch = 200;       // samples per update, drawn without replacement
  int hidden = 256;      // MLP in-hidden-hidden-Z
  double lr = 3e-4;      // Adam
  double heldout_fraction = 0.2;  // episodes of each skill kept out of the held-out fit
  std::uint64_t seed = 0;

 private:
  friend Validated;  // is_valid() and validate() (common/validity.hpp)
  std::string first_problem() const;
};

struct DsrResult {
  // The reference's score: a fresh discriminator fit on all samples, then
  // exp(mean over the same samples of log q(z_true | s)), a geometric-mean probability.
  double dsr = 0.0;
  double fit_accuracy = 0.0;  // argmax accuracy of that discriminator on the same samples
  // Ours: a second fresh discriminator fit on (1 - heldout_fraction) of each skill's episodes,
  // scored on the other episodes; NaN when a skill has fewer than 2 episodes.
  double heldout_accuracy = 0.0;
  double heldout_dsr = 0.0;   // the geometric-mean probability on the held-out samples
  int samples = 0, heldout_samples = 0;
  std::vector<double> per_skill_dsr;               // exp(mean log q(z | s)) over skill z's samples
  std::vector<double> per_skill_heldout_accuracy;  // over skill z's held-out samples
};

// Features are the concatenated node positions (the reference's 8-D input in MPE). Throws
// std::invalid_argument when the data is unusable (fewer than 2 skills, a skill without samples).
DsrResult discriminator_success_rate(const EvaluationData& data, const DsrOptions& options);

}  // namespace spd::url
