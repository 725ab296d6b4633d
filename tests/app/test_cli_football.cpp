// End to end on football: pretraining (beta_r 10 by default), fine-tuning on another map style
// from its mixer and Adam state too, the pitch renders, and replay; plain QMIX (train) and QMIX
// from scratch through finetune (the Fig. 3 baseline).
#include <doctest/doctest.h>

#include <string>

#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {
std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("cli: football pretraining, fine-tuning on a downstream map style, renders and replay") {
  TempDir tmp("spd_football");
  const fs::path pre = tmp.path / "pre";
  const std::string small =
      spd::test::kTinyRun + " run.checkpoint_interval=400 run.test_interval=300 run.log_interval=300";
  std::string err;
  REQUIRE(run_exe("pretrain --env football --algo spd --skills 2 --run-dir " + pre.string() +
                      " run.t_max=600 url.t_start=200" + small,
                  &err) == 0);
  CHECK(has(slurp(pre / "config.toml"), "beta_r = 10"));  // the reference's football scale
  CHECK(has(slurp(pre / "config.toml"), "map_style = 6"));

  const fs::path ft = tmp.path / "ft";
  REQUIRE(run_exe("finetune --env football --map-style 0 --from " + pre.string() + " --run-dir " + ft.string() +
                      " run.t_max=600 finetune.judge_t=300 run.threads=1 qmix.batch_size=2 qmix.buffer_size=20"
                      " run.test_nepisode=2 run.test_interval=300 run.log_interval=300",
                  &err) == 0);
  const std::string log = slurp(ft / "log.txt");
  CHECK(has(log, "loaded 2 pretrained skill(s)"));
  CHECK(has(log, "(agent, mixer, optimiser state)"));
  CHECK(has(log, "win rate"));
  CHECK(has(slurp(ft / "config.toml"), "map_style = 0"));
  const std::string metrics = slurp(ft / "metrics.csv");
  CHECK(has(metrics.substr(0, metrics.find('\n')), "test_win_rate"));

  CHECK(run_exe("finetune --env mpe_tag --from " + pre.string() + " --run-dir " + (tmp.path / "bad").string(), &err) == 2);
  CHECK(has(err, "were pretrained on football"));
  CHECK(run_exe("finetune --env football --map-style 9 --run-dir " + (tmp.path / "bad").string(), &err) == 2);
  CHECK(has(err, "map_style"));

  const fs::path grid = tmp.path / "grid.svg";
  REQUIRE(run_exe("render " + pre.string() + " --grid --episodes 1 --out " + grid.string(), &err) == 0);
  const std::string svg = slurp(grid);
  CHECK(count(svg, "<g class=\"panel\"") == 2);
  CHECK(count(svg, "class=\"agent\"") == 2 * 3);  // one trail per controlled player and skill
  CHECK(has(svg, "map style 6"));

  const fs::path actions = tmp.write("actions.csv", "13,13,13\n5,5,5\n12,0,0\n");
  const fs::path trace = tmp.path / "trace.csv";
  REQUIRE(run_exe("replay --env football --map-style 0 --seed 3 --actions " + actions.string() + " --out " +
                      trace.string(),
                  &err) == 0);
  CHECK(slurp(trace).rfind("step,reward,done,end,", 0) == 0);
  CHECK(count(slurp(trace), "\n") == 1 + 4);  // header, the start state and 3 steps
  CHECK(run_exe("replay --env football --init x.json --actions " + actions.string() + " --out " + trace.string() +
                    " --force",
                &err) == 2);
}

TEST_CASE("cli: train --env football and finetune from scratch (the Fig. 3 baseline) on a downstream map") {
  TempDir tmp("spd_football_qmix");
  const std::string small =
      " run.t_max=600" + spd::test::kTinyRun + " run.test_interval=300 run.log_interval=300 run.checkpoint_interval=300";
  std::string err;
  const fs::path train = tmp.path / "train";
  REQUIRE(run_exe("train --env football --run-dir " + train.string() + " football.map_style=0" + small, &err) == 0);
  const std::string config = slurp(train / "config.toml");
  CHECK(has(config, "name = \"football\""));
  CHECK(has(config, "map_style = 0"));
  const std::string metrics = slurp(train / "metrics.csv");
  CHECK(metrics.rfind("step,episode,test_return_mean,test_return_std,test_win_rate,train_return_mean,train_win_rate,", 0) ==
        0);
  CHECK(has(slurp(train / "log.txt"), "win rate"));
  CHECK(has(slurp(train / "log.txt"), "done: "));

  const fs::path scratch = tmp.path / "scratch";
  REQUIRE(run_exe("finetune --env football --map-style 0 --run-dir " + scratch.string() + small, &err) == 0);
  const std::string log = slurp(scratch / "log.txt");
  CHECK(has(log, "QMIX from scratch"));
  CHECK_FALSE(has(log, "pretrained skill"));
  CHECK(has(slurp(scratch / "config.toml"), "map_style = 0"));
  const std::string ft = slurp(scratch / "metrics.csv");
  const std::string header = ft.substr(0, ft.find('\n'));
  CHECK(has(header, "test_win_rate"));
  CHECK_FALSE(has(header, "z0_score"));  // no selection phase without pretrained skills
  CHECK(has(slurp(scratch / "log.txt"), "done: "));
  CHECK(fs::exists(scratch / "models" / "policy.params"));
  // The fine-tuned team renders like any other.
  REQUIRE(run_exe("render " + scratch.string() + " --grid --episodes 1 --out " + (tmp.path / "t.svg").string(), &err) ==
          0);
  CHECK(has(slurp(tmp.path / "t.svg"), "map style 0"));
}
