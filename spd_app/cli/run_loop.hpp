#pragma once
// Pieces the long-running commands (train, pretrain, finetune) share: a wall clock, an interrupt
// flag set by SIGINT/SIGTERM so the loop can save a checkpoint and stop cleanly, restoring the
// newest checkpoint of a run directory, and writing a team's model files.
#include <atomic>
#include <filesystem>
#include <optional>
#include <string>

#include "cli/run_dir.hpp"
#include "marl/qmix_learner.hpp"

namespace spd::cli {

double wall_seconds();  // monotonic

// While alive, SIGINT and SIGTERM set interrupted() instead of killing the process.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  static bool interrupted();

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

// The newest complete checkpoint's blobs, checked to hold every name in `required`; nullopt when
// the run has none yet (then the metrics rows written so far are dropped: they are regenerated).
std::optional<CheckpointBlobs> restore_latest(RunDirectory& dir, std::initializer_list<const char*> required,
                                              long long* step = nullptr);

// A team's files in <run_dir>/models/, each written atomically: <stem>.params, its agent's
// parameters (what evaluate and render read), and <stem>.learner, the whole learner (agent,
// mixer, targets, Adam state: what finetune starts from). `agent` is learner.agent().
void save_team_models(const std::filesystem::path& run_dir, const std::string& stem, marl::RnnAgent& agent,
                      const marl::QmixLearner& learner);

}  // namespace spd::cli
