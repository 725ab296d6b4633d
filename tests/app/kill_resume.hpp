#pragma once
// Helpers of the kill-and-resume tests: run spd_app as a child process (so it can be killed
// with SIGKILL mid-run), wait for a checkpoint, and compare what two runs wrote without the
// columns that measure wall-clock time.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.hpp"

namespace spd::test {

// Runs exe with args as a child in a process group of its own (so a kill reaches everything it
// started, e.g. mpirun's ranks), stderr into log.
inline pid_t spawn_program(const std::string& exe, std::vector<std::string> args, const std::filesystem::path& log) {
  std::fflush(nullptr);  // or the child would write the parent's buffered output a second time
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::setpgid(0, 0);
    std::vector<char*> argv;
    std::string program = exe;
    argv.push_back(program.data());
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!std::freopen(log.c_str(), "w", stderr)) std::_Exit(126);
    if (!std::freopen("/dev/null", "w", stdout)) std::_Exit(126);
    ::execv(program.c_str(), argv.data());
    std::_Exit(127);
  }
  ::setpgid(pid, pid);  // also here, so a kill right after the fork finds the group
  return pid;
}

inline pid_t spawn_app(std::vector<std::string> args, const std::filesystem::path& log) {
  return spawn_program(SPD_APP_EXE, std::move(args), log);
}

inline int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline int run_app(std::vector<std::string> args, const std::filesystem::path& log) {
  return wait_exit(spawn_app(std::move(args), log));
}

// Kills the child's whole process group with SIGKILL as soon as run_dir's first checkpoint
// exists; returns the child's exit status (128 + SIGKILL when it was killed mid-run).
inline int kill_at_first_checkpoint(pid_t pid, const std::filesystem::path& run_dir) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!std::filesystem::exists(run_dir / "checkpoints" / "latest") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(-pid, SIGKILL);
  return wait_exit(pid);
}

// Starts a run and kills it with SIGKILL as soon as its first checkpoint exists; returns the
// child's exit status (128 + SIGKILL when it was killed mid-run).
inline int kill_after_first_checkpoint(std::vector<std::string> args, const std::filesystem::path& run_dir,
                                       const std::filesystem::path& log) {
  return kill_at_first_checkpoint(spawn_app(std::move(args), log), run_dir);
}

// The CSV without the wall-clock columns (every column named *_s: steps_per_s, elapsed_s and
// pretraining's env_s, act_s, reward_s, learn_s), which legitimately differ between processes.
inline std::string without_timing(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (header) {
      for (const auto& name : cells) keep.push_back(!(name.size() > 2 && name.compare(name.size() - 2, 2, "_s") == 0));
      header = false;
    }
    for (std::size_t k = 0; k < cells.size() && k < keep.size(); ++k)
      if (keep[k]) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}

// Checks that run b wrote what run a wrote: metrics.csv (timing columns aside) and each of the
// named files of models/. slurp is temp_dir.hpp's.
inline void check_same_outputs(const std::filesystem::path& a, const std::filesystem::path& b,
                               const std::vector<std::string>& models) {
  CAPTURE(b.string());
  CHECK(without_timing(slurp(b / "metrics.csv")) == without_timing(slurp(a / "metrics.csv")));
  for (const std::string& m : models) {
    CAPTURE(m);
    REQUIRE(std::filesystem::exists(a / "models" / m));
    CHECK(slurp(b / "models" / m) == slurp(a / "models" / m));
  }
}

// A small `spd_app train` run on mpe_tag (seconds) writing to run_dir, with overrides appended
// (a later key=value wins): the run the train end-to-end tests share.
inline std::vector<std::string> small_train_run(const std::filesystem::path& run_dir,
                                                std::vector<std::string> overrides = {}) {
  std::vector<std::string> a = {"train", "--env", "mpe_tag", "--run-dir", run_dir.string(), "run.t_max=24000",
                                "run.checkpoint_interval=2000", "run.test_interval=4000", "run.test_nepisode=4",
                                "run.log_interval=2000", "run.threads=1", "qmix.rnn_hidden_dim=16",
                                "qmix.batch_size=8", "qmix.buffer_size=200", "qmix.epsilon_anneal_time=10000"};
  a.insert(a.end(), overrides.begin(), overrides.end());
  return a;
}

}  // namespace spd::test
