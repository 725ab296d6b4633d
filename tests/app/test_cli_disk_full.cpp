// End to end: `spd_app train` whose run directory lies on a file system that fills up during a
// checkpoint write (a 5 MB tmpfs; the checkpoints of this run grow past it) stops with an error
// that says so, keeps the previous checkpoint, and once space is back (the tmpfs remounted
// larger) resumes to the same metrics and models as a run that never ran out of space.
// Mounting needs root with CAP_SYS_ADMIN: where the machine refuses, the test says so and does
// nothing else (docs/reliability.md).
#include <doctest/doctest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "kill_resume.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {

// Shorter than the train tests' run: the 5 MB disk fills during one of its checkpoints.
std::vector<std::string> in_dir(const fs::path& dir) {
  return small_train_run(dir, {"run.t_max=8000", "run.test_nepisode=2"});
}

bool shell(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }

struct Tmpfs {
  fs::path at;
  bool mounted = false;
  explicit Tmpfs(fs::path where) : at(std::move(where)) {
    fs::create_directories(at);
    mounted = shell("mount -t tmpfs -o size=5m tmpfs '" + at.string() + "'");
  }
  ~Tmpfs() {
    if (mounted) shell("umount '" + at.string() + "'");
  }
};

}  // namespace

TEST_CASE("cli: a full disk during a checkpoint stops the run clearly; it resumes once space is back") {
  TempDir tmp("spd_disk_full");
  Tmpfs disk(tmp.path / "small_disk");
  if (!disk.mounted) {
    MESSAGE("skipped: cannot mount a tmpfs here (needs root with CAP_SYS_ADMIN)");
    return;
  }
  const fs::path ref = tmp.path / "ref", run = disk.at / "run";
  REQUIRE(run_app(in_dir(ref), tmp.path / "ref.log") == 0);

  CHECK(run_app(in_dir(run), tmp.path / "full.log") != 0);
  const std::string err = slurp(tmp.path / "full.log");
  CHECK(err.find("No space left on device") != std::string::npos);
  // The checkpoints before the failed one are intact; the partial one is gone.
  REQUIRE(fs::exists(run / "checkpoints" / "step_4000" / "MANIFEST"));
  for (const auto& e : fs::directory_iterator(run / "checkpoints"))
    CHECK(e.path().filename().string().rfind(".tmp-", 0) != 0);

  REQUIRE(shell("mount -o remount,size=64m '" + disk.at.string() + "'"));
  REQUIRE(run_app({"train", "--resume", "--run-dir", run.string()}, tmp.path / "resume.log") == 0);
  CHECK(slurp(run / "log.txt").find("resumed from checkpoint") != std::string::npos);
  check_same_outputs(ref, run, {});  // train writes no models/: its state is the last checkpoint's
  CHECK(slurp(run / "checkpoints" / "step_8000" / "trainer.bin") == slurp(ref / "checkpoints" / "step_8000" / "trainer.bin"));
}
