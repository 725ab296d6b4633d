// End to end: `spd_app finetune` from a (tiny) pretraining run, with the selection phase, one
// chosen skill, from scratch, resumed, and its errors for runs that do not fit.
#include <doctest/doctest.h>

#include <string>

#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {
const std::string kSmallFinetune = spd::test::kTinyRun + " run.checkpoint_interval=400";
}  // namespace

TEST_CASE("cli: finetune selects among pretrained skills, or fine-tunes one, or starts from scratch") {
  TempDir tmp("spd_finetune");
  const fs::path pre = tmp.path / "pre";
  std::string err;
  REQUIRE(run_exe("pretrain --env mpe_tag --algo spd --skills 3 --run-dir " + pre.string() +
                      " run.t_max=600 url.t_start=300 run.test_interval=600 run.log_interval=300" + kSmallFinetune,
                  &err) == 0);
  REQUIRE(fs::exists(pre / "models" / "skill_2.learner"));

  // The network shapes come from the pretraining run (no qmix.rnn_hidden_dim=8 given here).
  const fs::path ft = tmp.path / "ft";
  const std::string common = " run.threads=1 qmix.batch_size=2 qmix.buffer_size=20 run.test_nepisode=2"
                             " run.test_interval=200 run.log_interval=200 run.checkpoint_interval=400";
  REQUIRE(run_exe("finetune --env mpe_tag --from " + pre.string() + " --run-dir " + ft.string() +
                      " run.t_max=800 finetune.judge_t=400" + common,
                  &err) == 0);
  const std::string log = slurp(ft / "log.txt");
  CHECK(has(log, "loaded 3 pretrained skill(s)"));
  CHECK(has(log, "selection done at t_env 450"));  // the first turn of skill 0 at or after 400
  CHECK(has(slurp(ft / "config.toml"), "rnn_hidden_dim = 8"));
  const std::string metrics = slurp(ft / "metrics.csv");
  CHECK(has(metrics.substr(0, metrics.find('\n')), "z2_score"));
  CHECK(has(metrics, "\n800,"));

  // Resumed with a larger budget it continues from its checkpoint.
  REQUIRE(run_exe("finetune --resume --run-dir " + ft.string() + " run.t_max=1000", &err) == 0);
  CHECK(has(slurp(ft / "log.txt"), "resumed from checkpoint step_800"));
  CHECK(has(slurp(ft / "metrics.csv"), "\n1000,"));

  // The team is kept in models/ with every checkpoint; a finished run without it (from before
  // models/ was written) gets the same bytes back from its last checkpoint.
  const fs::path params = ft / "models" / "policy.params";
  REQUIRE(fs::exists(params));
  CHECK(fs::exists(ft / "models" / "policy.learner"));
  const std::string written = slurp(params);
  fs::remove_all(ft / "models");
  REQUIRE(run_exe("finetune --resume --run-dir " + ft.string() + " run.t_max=1000", &err) == 0);
  CHECK(has(slurp(ft / "log.txt"), "from the last checkpoint"));
  CHECK(slurp(params) == written);
  for (int z = 0; z < 3; ++z)  // trained since it was loaded
    CHECK(written != slurp(pre / "models" / ("skill_" + std::to_string(z) + ".params")));

  // render draws the fine-tuned team; evaluate, which compares skills, refuses it.
  const fs::path svg = tmp.path / "team.svg";
  REQUIRE(run_exe("render " + ft.string() + " --grid --episodes 1 --out " + svg.string(), &err) == 0);
  CHECK(has(slurp(svg), "fine-tuned team (1 greedy episode"));
  CHECK(run_exe("render " + ft.string() + " --skill 1 --out " + (tmp.path / "x.svg").string(), &err) == 2);
  CHECK(has(err, "one team"));
  CHECK(run_exe("evaluate " + ft.string(), &err) == 2);
  CHECK(has(err, "fine-tuning run"));

  const fs::path one = tmp.path / "one";
  REQUIRE(run_exe("finetune --from " + pre.string() + " --skill 1 --run-dir " + one.string() + " run.t_max=200" +
                      common,
                  &err) == 0);
  CHECK(has(slurp(one / "log.txt"), "finetune: pretrained skill 1"));

  const fs::path scratch = tmp.path / "scratch";
  REQUIRE(run_exe("finetune --run-dir " + scratch.string() + " run.t_max=200 qmix.rnn_hidden_dim=8" + common, &err) ==
          0);
  CHECK(has(slurp(scratch / "log.txt"), "QMIX from scratch"));
  // QPLEX from scratch, and a refusal to start QPLEX from QMIX-pretrained skills.
  const fs::path qplex = tmp.path / "qplex";
  REQUIRE(run_exe("finetune --run-dir " + qplex.string() + " run.t_max=200 qmix.rnn_hidden_dim=8 qmix.mixer=qplex" +
                      common,
                  &err) == 0);
  CHECK(has(slurp(qplex / "log.txt"), "QPLEX from scratch"));
  CHECK(has(slurp(qplex / "config.toml"), "mixer = \"qplex\""));
  CHECK(run_exe("finetune --from " + pre.string() + " --run-dir " + (tmp.path / "mixed").string() +
                    " run.t_max=200 qmix.mixer=qplex" + common,
                &err) == 2);
  CHECK(has(err, "qmix.mixer = qmix, this run qplex"));
  CHECK_FALSE(fs::exists(tmp.path / "mixed"));

  // Errors name the problem and leave no run directory behind.
  const fs::path bad = tmp.path / "bad";
  CHECK(run_exe("finetune --from " + (tmp.path / "nope").string() + " --run-dir " + bad.string(), &err) == 2);
  CHECK(has(err, "is not a directory"));
  CHECK(run_exe("finetune --from " + pre.string() + " --skill 3 --run-dir " + bad.string(), &err) == 2);
  CHECK(has(err, "not a skill"));
  CHECK(run_exe("finetune --from " + pre.string() + " --run-dir " + bad.string() + " qmix.rnn_hidden_dim=16", &err) == 2);
  CHECK(has(err, "network shapes must match"));
  CHECK(run_exe("finetune --from " + pre.string() + " --run-dir " + bad.string() + " env.preset=simple_tag_v2", &err) ==
        2);
  CHECK(has(err, "the downstream task"));
  CHECK(run_exe("finetune --run-dir " + bad.string() + " finetune.load_mixer=true", &err) == 2);
  CHECK(has(err, "finetune.load_mixer"));
  CHECK(run_exe("finetune --resume --run-dir " + ft.string() + " --skill 1", &err) == 2);
  CHECK_FALSE(fs::exists(bad));
}
