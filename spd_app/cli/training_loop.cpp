#include "cli/training_loop.hpp"

#include <omp.h>
#include <unistd.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "cli/errors.hpp"
#include "marl/binary_io.hpp"
#include "cli/loop_state.hpp"
#include "cli/progress.hpp"
#include "cli/run_dir.hpp"
#include "url/model_files.hpp"

namespace spd::cli {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }

// While alive, SIGINT and SIGTERM set g_interrupted instead of killing the process, so the loop
// can save a checkpoint and stop cleanly.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted.store(false);
    old_int_ = std::signal(SIGINT, on_interrupt);
    old_term_ = std::signal(SIGTERM, on_interrupt);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  static bool interrupted() { return g_interrupted.load(); }

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

double wall_seconds() {  // monotonic
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void apply_threads(const RunConfig& run) {
  if (run.threads > 0) {
    omp_set_num_threads(run.threads);
    Eigen::setNbThreads(run.threads);
  }
}

// The newest checkpoint that loads, as blobs, saying which newer ones were damaged and skipped
// (CheckpointStore::load_newest_valid); nullopt when the run has none yet (then the metrics rows
// written so far are dropped: they are regenerated).
std::optional<std::pair<long long, CheckpointBlobs>> read_latest(RunDirectory& dir, const TrainingTask& task) {
  const std::optional<NewestCheckpoint> found = dir.checkpoints().load_newest_valid();
  if (!found) {
    dir.metrics().truncate(0);
    dir.log().log("resume: no checkpoint yet, starting from the beginning");
    return std::nullopt;
  }
  for (const std::string& why : found->skipped) dir.log().log("resume: skipped the damaged checkpoint " + why);
  const std::string step = "step_" + std::to_string(found->step);
  for (const std::string& name : {task.state_blob(), std::string("loop.json")})
    if (found->blobs.find(name) == found->blobs.end()) throw std::runtime_error("checkpoint " + step + " lacks " + name);
  return std::make_pair(found->step, found->blobs);
}

// What rank 0 read, for the other processes: nothing, or the step and the two blobs.
std::string encode_restored(const std::optional<std::pair<long long, CheckpointBlobs>>& found, const TrainingTask& task) {
  std::ostringstream out;
  marl::bin::write<std::int64_t>(out, found ? found->first : -1);
  if (found)
    for (const std::string& name : {task.state_blob(), std::string("loop.json")})
      marl::bin::write_string(out, found->second.at(name));
  return out.str();
}
std::optional<std::pair<long long, CheckpointBlobs>> decode_restored(const std::string& bytes, const TrainingTask& task) {
  std::istringstream in(bytes);
  const auto step = marl::bin::read<std::int64_t>(in, "the shared checkpoint's step");
  if (step < 0) return std::nullopt;
  CheckpointBlobs blobs;
  for (const std::string& name : {task.state_blob(), std::string("loop.json")})
    blobs[name] = marl::bin::read_string(in, "a shared checkpoint blob");
  return std::make_pair(static_cast<long long>(step), std::move(blobs));
}

}  // namespace

int run_training_loop(const AppConfig& config, const std::filesystem::path& run_dir, bool resume,
                      const TaskFactory& make_task, ProcessGroup* processes) {
  require_valid(config);
  apply_threads(config.run);
  const RunConfig& run = config.run;
  SingleProcess alone;
  ProcessGroup& group = processes ? *processes : alone;
  // Rank 0 owns the run directory; the other processes compute alongside and write nothing.
  const bool writer = group.rank() == 0;
  std::optional<RunDirectory> dir;
  if (writer) dir.emplace(resume ? RunDirectory::open(run_dir, config) : RunDirectory::create(run_dir, config));
  std::optional<Logger> quiet;
  if (!writer) quiet.emplace("/dev/null");
  Logger& log = writer ? dir->log() : *quiet;
  const std::filesystem::path& path = writer ? dir->path() : run_dir;
  const std::unique_ptr<TrainingTask> owned = make_task();
  TrainingTask& task = *owned;
  LoopCounters st;

  bool restored = false;
  if (resume) {
    std::optional<std::pair<long long, CheckpointBlobs>> found;
    if (writer) found = read_latest(*dir, task);
    if (group.size() > 1) found = decode_restored(group.broadcast(writer ? encode_restored(found, task) : std::string(), 0), task);
    if (found) {
      std::istringstream in(found->second.at(task.state_blob()));
      task.load_state(in);
      st = decode_loop_state(found->second.at("loop.json"), [&](const nlohmann::json& j) { task.load_loop(j); });
      if (writer) dir->metrics().truncate(st.metrics_rows);
      log.log("resumed from checkpoint step_" + std::to_string(found->first) + " at t_env " + std::to_string(task.t_env()) +
              " (" + std::to_string(st.metrics_rows) + " metrics rows kept)");
      restored = true;
    }
  }
  // A checkpoint at t_max is either the closing one (closing row written) or the one the loop
  // saves on reaching t_max, before the closing test and row: a run killed between the two
  // (found by scripts/kill-resume-random.py) still has its closing steps to do, below.
  const bool closing_done = st.last_row_t == task.t_env() && !(task.closes_with_test() && task.test_due());
  if (restored && task.t_env() >= run.t_max && closing_done) {
    log.log("the run already reached run.t_max = " + std::to_string(run.t_max) + " (t_env " +
            std::to_string(task.t_env()) + "); extend it with run.t_max=<more>");
    std::error_code ec;  // runs from before models/ was written get it from their last checkpoint
    if (writer && task.writes_models() && !std::filesystem::exists(url::model_files::dir(path), ec)) {
      task.save_models(path);
      log.log("wrote " + url::model_files::dir(path).string() + " from the last checkpoint");
    }
    return 0;
  }

  const bool tty = writer && ::isatty(STDERR_FILENO) != 0;
  std::ostream nowhere(nullptr);
  Progress progress(run.t_max, task.label() + " " + path.filename().string(), writer ? std::cerr : nowhere, tty,
                    task.t_env());
  if (writer) log.set_echo([&progress](std::string_view line) { progress.print_above(line); });
  if (!restored) task.start(log);

  const double t_start = wall_seconds(), elapsed0 = st.elapsed_s;
  const long long step0 = task.t_env();
  auto elapsed = [&] { return elapsed0 + (wall_seconds() - t_start); };

  auto save_checkpoint = [&] {
    task.before_checkpoint();
    st.last_ckpt_t = task.t_env();
    st.elapsed_s = elapsed();
    if (!writer) return;
    st.metrics_rows = dir->metrics().rows();
    dir->metrics().sync();  // the rows a checkpoint counts must survive a power loss with it
    std::ostringstream state;
    task.save_state(state);
    nlohmann::json fields = nlohmann::json::object();
    task.save_loop(fields);
    dir->checkpoints().save(task.t_env(), {{task.state_blob(), state.str()}, {"loop.json", encode_loop_state(st, fields)}});
    if (task.writes_models()) task.save_models(path);
  };
  auto write_row = [&] {
    MetricsRow row = {{"step", double(task.t_env())}, {"episode", double(task.episodes())}};
    task.append_row(row, log);
    row.push_back({"steps_per_s", rate(task.t_env() - step0, wall_seconds() - t_start)});
    row.push_back({"elapsed_s", elapsed()});
    if (writer) dir->metrics().write(row);
    st.last_row_t = task.t_env();
  };

  InterruptGuard interrupt;
  while (task.t_env() < run.t_max) {
    if (group.any(InterruptGuard::interrupted())) {  // every process stops at the same step
      save_checkpoint();
      log.log("interrupted at t_env " + std::to_string(task.t_env()) + ": checkpoint saved; continue with `spd_app " +
              task.command() + " --resume --run-dir " + path.string() + "`");
      return 130;
    }
    const bool row_now = task.test_due() && task.run_test(log);
    if (row_now || task.t_env() - st.last_row_t >= run.log_interval) write_row();
    const std::optional<double> shown = task.train_episode(log);
    progress.update(task.t_env(), shown);
    if (task.t_env() - st.last_ckpt_t >= run.checkpoint_interval) save_checkpoint();
  }
  bool closing_row = st.last_row_t != task.t_env();
  if (task.closes_with_test() && (closing_row || task.test_due())) {
    task.run_test(log);
    closing_row = true;
  }
  if (closing_row) write_row();
  save_checkpoint();
  progress.finish();
  log.log(task.done_line(elapsed(), path));
  return 0;
}

}  // namespace spd::cli
