// End to end: `spd_app train` killed with SIGKILL and resumed writes the same metrics as an
// uninterrupted run (timing columns aside), and the run directory is protected.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "kill_resume.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {

int run(std::vector<std::string> args, const fs::path& log) { return spd::test::run_app(std::move(args), log); }

std::vector<std::string> with_dir(const fs::path& dir, std::vector<std::string> extra = {}) {
  return small_train_run(dir, std::move(extra));
}

}  // namespace

TEST_CASE("cli: train killed with SIGKILL and resumed writes the same metrics as an uninterrupted run") {
  TempDir tmp("spd_train_e2e");
  const fs::path a = tmp.path / "a", b = tmp.path / "b";
  REQUIRE(run(with_dir(a), tmp.path / "a.log") == 0);
  const std::string reference = slurp(a / "metrics.csv");
  REQUIRE(reference.find("test_return_mean") != std::string::npos);

  // Killed as soon as a checkpoint exists (the run is then mid-way: 24000 steps, one every 2000).
  CHECK(spd::test::kill_after_first_checkpoint(with_dir(b), b, tmp.path / "b.log") == 128 + SIGKILL);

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
