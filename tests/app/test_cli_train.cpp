// End to end: `spd_app train` killed with SIGKILL and resumed writes the same metrics as an
// uninterrupted run (timing columns aside), and the run directory is protected.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <thread>
#include <vector>

#include "temp_dir.hpp"

namespace fs = std::filesystem;
using spd::test::slurp;
using spd::test::TempDir;

namespace {

const std::vector<std::string> kRun = {
    "train", "--env", "mpe_tag", "run.t_max=24000", "run.checkpoint_interval=2000", "run.test_interval=4000",
    "run.test_nepisode=4", "run.log_interval=2000", "run.threads=1", "qmix.rnn_hidden_dim=16",
    "qmix.batch_size=8", "qmix.buffer_size=200", "qmix.epsilon_anneal_time=10000"};

pid_t spawn(std::vector<std::string> args, const fs::path& log) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::vector<char*> argv;
    static std::string exe = SPD_APP_EXE;
    argv.push_back(exe.data());
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!std::freopen(log.c_str(), "w", stderr)) std::_Exit(126);
    if (!std::freopen("/dev/null", "w", stdout)) std::_Exit(126);
    ::execv(exe.c_str(), argv.data());
    std::_Exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(std::vector<std::string> args, const fs::path& log) { return wait_exit(spawn(std::move(args), log)); }

std::vector<std::string> with_dir(const fs::path& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = kRun;
  a.insert(a.begin() + 3, {"--run-dir", dir.string()});
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// The CSV without the wall-clock columns, which legitimately differ between processes.
std::string without_timing(const std::string& csv) {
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
      for (const auto& name : cells) keep.push_back(name != "steps_per_s" && name != "elapsed_s");
      header = false;
    }
    for (std::size_t k = 0; k < cells.size() && k < keep.size(); ++k)
      if (keep[k]) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("cli: train killed with SIGKILL and resumed writes the same metrics as an uninterrupted run") {
  TempDir tmp("spd_train_e2e");
  const fs::path a = tmp.path / "a", b = tmp.path / "b";
  REQUIRE(run(with_dir(a), tmp.path / "a.log") == 0);
  const std::string reference = slurp(a / "metrics.csv");
  REQUIRE(reference.find("test_return_mean") != std::string::npos);

  const pid_t pid = spawn(with_dir(b), tmp.path / "b.log");
  // Kill as soon as a checkpoint exists (the run is then mid-way: 24000 steps, one every 2000).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(b / "checkpoints" / "latest") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  CHECK(wait_exit(pid) == 128 + SIGKILL);

  // A new run may not reuse the directory; --resume may not change the configuration.
  CHECK(run(with_dir(b), tmp.path / "b2.log") == 2);
  CHECK(run({"train", "--resume", "--run-dir", b.string(), "qmix.lr=0.1"}, tmp.path / "b3.log") == 2);
  CHECK(slurp(tmp.path / "b3.log").find("run.t_max") != std::string::npos);

  REQUIRE(run({"train", "--resume", "--run-dir", b.string()}, tmp.path / "b4.log") == 0);
  CHECK(without_timing(slurp(b / "metrics.csv")) == without_timing(reference));
  CHECK(slurp(b / "log.txt").find("resumed from checkpoint") != std::string::npos);

  // Extending a finished run continues it.
  REQUIRE(run({"train", "--resume", "--run-dir", b.string(), "run.t_max=26000"}, tmp.path / "b5.log") == 0);
  CHECK(slurp(b / "metrics.csv").find("\n26000,") != std::string::npos);
}
