#include "cli/run_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

namespace spd::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLock = ".lock";

// The .lock file of a crashed process stays behind; it is not something the user made.
bool empty_but_lock(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename() != kLock) return false;
  return true;
}

int take_lock(const fs::path& dir) {
  const fs::path path = dir / kLock;
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create '" + path.string() + "': " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char pid[32] = {};
    const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
    ::close(fd);
    if (error == EWOULDBLOCK) {
      std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string("?");
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw UsageError("run directory '" + dir.string() + "' is in use by another spd_app process (pid " + holder +
                       ")");
    }
    throw std::runtime_error("cannot lock '" + path.string() + "': " + std::strerror(error));
  }
  const std::string pid = std::to_string(static_cast<long>(::getpid())) + "\n";
  // The pid only serves the message above, so failing to record it is not an error.
  const bool recorded =
      ::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size());
  static_cast<void>(recorded);
  return fd;
}

}  // namespace

fs::path default_run_dir(const AppConfig& config, std::string_view algorithm) {
  if (!config.run.name.empty()) return fs::path("runs") / config.run.name;
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  return fs::path("runs") / (config.env.name + "-" + std::string(algorithm) + "-" + stamp);
}

void check_new_run_dir(const fs::path& dir) {
  std::error_code ec;
  const auto status = fs::status(dir, ec);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) throw UsageError("'" + dir.string() + "' exists and is not a directory");
  if (!empty_but_lock(dir))
    throw UsageError("run directory '" + dir.string() +
                     "' already exists and is not empty; use --resume to continue that run, "
                     "or --run-dir to choose another directory");
}

RunDirectory::RunDirectory(fs::path dir, int lock_fd) : dir_(std::move(dir)), lock_fd_(lock_fd) {}

RunDirectory::RunDirectory(RunDirectory&& other) noexcept
    : dir_(std::move(other.dir_)),
      lock_fd_(std::exchange(other.lock_fd_, -1)),
      log_(std::move(other.log_)),
      metrics_(std::move(other.metrics_)),
      checkpoints_(std::move(other.checkpoints_)) {}

RunDirectory& RunDirectory::operator=(RunDirectory&& other) noexcept {
  if (this != &other) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    dir_ = std::move(other.dir_);
    lock_fd_ = std::exchange(other.lock_fd_, -1);
    log_ = std::move(other.log_);
    metrics_ = std::move(other.metrics_);
    checkpoints_ = std::move(other.checkpoints_);
  }
  return *this;
}

RunDirectory::~RunDirectory() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

void RunDirectory::open_members(const AppConfig& config, bool log_to_stderr) {
  log_ = std::make_unique<Logger>(dir_ / "log.txt", log_to_stderr);
  metrics_ = std::make_unique<MetricsWriter>(dir_);
  checkpoints_ = std::make_unique<CheckpointStore>(dir_ / "checkpoints", config.run.keep_checkpoints);
}

RunDirectory RunDirectory::create(const fs::path& dir, const AppConfig& config, bool log_to_stderr) {
  require_valid(config);
  check_new_run_dir(dir);
  fs::create_directories(dir);
  RunDirectory run(dir, take_lock(dir));
  // Again under the lock: another process may have started in the same directory meanwhile.
  check_new_run_dir(dir);
  write_file_atomic(run.config_path(), dump_toml(config));
  fs::create_directories(dir / "checkpoints");
  run.open_members(config, log_to_stderr);
  run.log().log("new run in " + fs::absolute(dir).string());
  return run;
}

namespace {

// The temporaries of write_file_atomic that a killed process left in the run directory or its
// models/ (found by scripts/kill-resume-random.py): with the lock held no other process writes
// there, so they are removed on resume (the checkpoint store's own, too).
void remove_stale_temporaries(const fs::path& dir) {
  for (const fs::path& d : {dir, dir / "models"}) {
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& entry : fs::directory_iterator(d, ec))
      if (is_temporary_name(entry.path().filename().string()) && entry.is_regular_file(ec)) fs::remove(entry.path(), ec);
  }
}

}  // namespace

RunDirectory RunDirectory::open(const fs::path& dir, const AppConfig& config, bool log_to_stderr) {
  require_valid(config);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw UsageError("--resume: run directory '" + dir.string() + "' does not exist");
  if (!fs::is_regular_file(dir / "config.toml", ec))
    throw UsageError("--resume: '" + dir.string() + "' is not a run directory (no config.toml)");
  RunDirectory run(dir, take_lock(dir));
  remove_stale_temporaries(dir);
  const AppConfig stored = resolve_config(read_config_file(run.config_path()));
  const std::vector<std::string> changed = config_differences(stored, config);
  run.open_members(config, log_to_stderr);
  run.checkpoints().remove_temporaries();
  run.log().log("resuming run in " + fs::absolute(dir).string());
  if (!changed.empty()) {
    std::string what;
    for (const std::string& key : changed) {
      const ConfigKey* k = find_key(key);
      what += (what.empty() ? "" : ", ") + key + " " + format_value(k->get(stored)) + " -> " +
              format_value(k->get(config));
    }
    write_file_atomic(run.config_path(), dump_toml(config));
    run.log().log("configuration changed on resume: " + what);
  }
  return run;
}

}  // namespace spd::cli
