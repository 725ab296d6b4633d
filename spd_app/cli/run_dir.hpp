#pragma once
// A run directory and everything a run writes into it:
//   config.toml      the resolved configuration (rewritten atomically when --resume extends t_max)
//   log.txt          timestamped log, appended across resumes
//   metrics.csv      one row per log/test event; metrics.jsonl holds the same rows
//   checkpoints/     step_<N>/ (blobs + MANIFEST), `latest`
//   .lock            held (flock) while a process uses the directory
// A new run refuses a non-empty directory, so nothing a user already has is overwritten.
#include <filesystem>
#include <memory>
#include <string_view>

#include "cli/atomic_file.hpp"
#include "cli/checkpoint_store.hpp"
#include "cli/config.hpp"
#include "cli/logger.hpp"
#include "cli/metrics_writer.hpp"

namespace spd::cli {

// runs/<run.name>, or runs/<env.name>-<algorithm>-<YYYYMMDD-HHMMSS> when the name is empty.
std::filesystem::path default_run_dir(const AppConfig& config, std::string_view algorithm = "qmix");
// Throws UsageError when dir exists and is not an empty directory (naming --resume and
// --run-dir as the ways out).
void check_new_run_dir(const std::filesystem::path& dir);

class RunDirectory {
 public:
  // A new run: dir must be absent or empty. Creates it, writes config.toml, opens the log,
  // the metrics files and the checkpoint store (keeping config.run.keep_checkpoints).
  static RunDirectory create(const std::filesystem::path& dir, const AppConfig& config, bool log_to_stderr = false);
  // A resumed run: dir must hold config.toml. When config differs from the stored one (only
  // run.t_max may, see load_resume_config) config.toml is rewritten and the change logged.
  // The metrics keep their rows; truncate them to the checkpoint's row count.
  static RunDirectory open(const std::filesystem::path& dir, const AppConfig& config, bool log_to_stderr = false);

  RunDirectory(RunDirectory&&) noexcept;
  RunDirectory& operator=(RunDirectory&&) noexcept;
  ~RunDirectory();

  const std::filesystem::path& path() const { return dir_; }
  std::filesystem::path config_path() const { return dir_ / "config.toml"; }
  Logger& log() { return *log_; }
  MetricsWriter& metrics() { return *metrics_; }
  CheckpointStore& checkpoints() { return *checkpoints_; }

 private:
  RunDirectory(std::filesystem::path dir, int lock_fd);
  void open_members(const AppConfig& config, bool log_to_stderr);

  std::filesystem::path dir_;
  int lock_fd_ = -1;  // flock'ed .lock: a second process on the same directory is refused
  std::unique_ptr<Logger> log_;
  std::unique_ptr<MetricsWriter> metrics_;
  std::unique_ptr<CheckpointStore> checkpoints_;
};

}  // namespace spd::cli
