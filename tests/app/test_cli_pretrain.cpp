// End to end: `spd_app pretrain --resume` continues a finished run with a larger budget and
// rewrites models/ with the skills it trained further, byte-identical to an uninterrupted run.
#include <doctest/doctest.h>

#include <string>

#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {
const std::string kSmallPretrain =
    spd::test::kTinyRun + " run.checkpoint_interval=300 run.test_interval=300 run.log_interval=300 url.t_start=200";
std::string skill_file(const fs::path& run, int z, const char* ext) {
  return slurp(run / "models" / ("skill_" + std::to_string(z) + ext));
}
}  // namespace

TEST_CASE("cli: pretrain --resume extends a finished run and rewrites models/") {
  TempDir tmp("spd_pretrain");
  const fs::path run = tmp.path / "run", whole = tmp.path / "whole";
  std::string err;
  const std::string start = "pretrain --env mpe_tag --algo spd --skills 2 --run-dir ";
  REQUIRE(run_exe(start + run.string() + " run.t_max=600" + kSmallPretrain, &err) == 0);
  const std::string params0 = skill_file(run, 0, ".params"), learner1 = skill_file(run, 1, ".learner");
  REQUIRE(!params0.empty());
  // Rows before the first update show no TD loss ("-"), never "nan".
  CHECK(has(slurp(run / "log.txt"), "TD loss -"));
  CHECK_FALSE(has(slurp(run / "log.txt"), "nan"));

  // Finished: resuming without a larger budget says so and changes nothing.
  REQUIRE(run_exe("pretrain --resume --run-dir " + run.string(), &err) == 0);
  CHECK(has(slurp(run / "log.txt"), "already reached run.t_max = 600"));
  CHECK(skill_file(run, 0, ".params") == params0);

  REQUIRE(run_exe("pretrain --resume --run-dir " + run.string() + " run.t_max=900", &err) == 0);
  CHECK(has(slurp(run / "log.txt"), "resumed from checkpoint step_600"));
  CHECK(has(slurp(run / "metrics.csv"), "\n900,"));
  CHECK(skill_file(run, 0, ".params") != params0);  // trained further, and written
  CHECK(skill_file(run, 1, ".learner") != learner1);

  // The same seed and budget in one go gives the same models and metrics rows.
  REQUIRE(run_exe(start + whole.string() + " run.t_max=900" + kSmallPretrain, &err) == 0);
  for (int z = 0; z < 2; ++z) {
    CAPTURE(z);
    CHECK(skill_file(run, z, ".params") == skill_file(whole, z, ".params"));
    CHECK(skill_file(run, z, ".learner") == skill_file(whole, z, ".learner"));
  }
}
