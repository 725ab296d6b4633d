#pragma once
// The one training loop of `train`, `pretrain` and `finetune`. The loop owns what every
// long-running command does the same way: thread settings, creating or resuming the run
// directory, the metrics-row, test and checkpoint cadence (run.log_interval, run.test_interval,
// run.checkpoint_interval), the progress display, SIGINT/SIGTERM (checkpoint, then exit 130),
// the models/ files, the loop-state part of a checkpoint (cli/loop_state.hpp) and the closing
// row and checkpoint. A command supplies a TrainingTask: its learner, one episode, its test
// phase and its metrics columns. docs/spd_app.md ("Run directories") describes the files.
#include <filesystem>
#include <functional>
#include <istream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

#include "cli/config.hpp"
#include "cli/logger.hpp"
#include "cli/metrics_writer.hpp"
#include "common/process_group.hpp"

namespace spd::cli {

// What one kind of run supplies to run_training_loop. The loop calls, in this order: (a fresh
// run) start; then per iteration run_test when test_due, append_row when a row is due,
// train_episode; at the end the closing test (closes_with_test) and a last append_row. State
// the task keeps between rows (statistics of a
// window of episodes) goes through save_loop / load_loop, so a resumed run writes the rows an
// uninterrupted one would.
class TrainingTask {
 public:
  virtual ~TrainingTask() = default;

  // The subcommand ("train", "pretrain", "finetune"): the resume hint names it.
  virtual std::string command() const = 0;
  // The progress display's label before the run directory's name, e.g. "pretrain spd".
  virtual std::string label() const = 0;
  virtual long long t_env() const = 0;
  virtual long long episodes() const = 0;

  // The learner's checkpoint blob: its name (e.g. "trainer.bin") and codec.
  virtual std::string state_blob() const = 0;
  virtual void save_state(std::ostream& out) const = 0;
  virtual void load_state(std::istream& in) = 0;
  // The task's fields of loop.json (written beside the loop's counters); load_loop throws on a
  // field that is missing or does not fit the run (e.g. another skill count).
  virtual void save_loop(nlohmann::json& j) const = 0;
  virtual void load_loop(const nlohmann::json& j) = 0;

  // A fresh run's first step (not on resume): describe the run in the log, load starting
  // weights, measure baselines.
  virtual void start(Logger& log) = 0;
  // Whether a test phase is due now (the task's cadence, run.test_interval).
  virtual bool test_due() const = 0;
  // Runs a test phase; true when the task wants a metrics row at once (its row holds the
  // test's results).
  virtual bool run_test(Logger& log) = 0;
  // Whether the run ends with a test phase (when the rows lag the last step or a test is due),
  // followed by the closing row; otherwise the closing row alone, when the rows lag.
  virtual bool closes_with_test() const { return true; }
  // One training episode; the value the progress display shows (nullopt keeps the last one).
  virtual std::optional<double> train_episode(Logger& log) = 0;
  // The task's columns of a metrics row, after "step" and "episode" and before "steps_per_s"
  // and "elapsed_s"; starts a new window of statistics.
  virtual void append_row(MetricsRow& row, Logger& log) = 0;
  // The files of models/ (url/model_files.hpp), rewritten with every checkpoint; none when
  // writes_models() is false.
  virtual bool writes_models() const { return false; }
  virtual void save_models(const std::filesystem::path& /*run_dir*/) {}
  // The last log line of a finished run (the loop prefixes nothing).
  virtual std::string done_line(double elapsed_s, const std::filesystem::path& run_dir) const = 0;
  // Collective work before each checkpoint, on every process (rank 0 gathering the state the
  // others hold); nothing for a task of one process.
  virtual void before_checkpoint() {}
};

// The usual task: one object that plays the episodes and learns (marl::QmixTrainer,
// url::Pretrainer, url::Finetuner), which answers the loop's questions about steps and state.
template <class Runner>
class RunnerTask : public TrainingTask {
 public:
  long long t_env() const override { return runner_.t_env(); }
  long long episodes() const override { return runner_.episodes(); }
  void save_state(std::ostream& out) const override { runner_.save(out); }
  void load_state(std::istream& in) override { runner_.load(in); }

 protected:
  template <class... Args>
  explicit RunnerTask(Args&&... args) : runner_(std::forward<Args>(args)...) {}
  Runner runner_;
};

// Called once the run directory exists (created, or opened for --resume).
using TaskFactory = std::function<std::unique_ptr<TrainingTask>()>;

// Runs the task to config.run.t_max in run_dir (created when resume is false: it must be absent
// or empty; continued from its newest checkpoint when true). Returns 0 when done (also when a
// resumed run had already reached t_max), 130 when interrupted (a checkpoint was saved first).
// processes: the group that runs the task together (null: this process alone). Every process
// runs the same loop; rank 0 alone owns run_dir (log, metrics, checkpoints, models) and hands the
// checkpoint it resumes from to the others; an interrupt anywhere stops all at the same step.
int run_training_loop(const AppConfig& config, const std::filesystem::path& run_dir, bool resume,
                      const TaskFactory& make_task, ProcessGroup* processes = nullptr);

}  // namespace spd::cli
