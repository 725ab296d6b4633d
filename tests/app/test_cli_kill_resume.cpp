// End to end: `spd_app pretrain` and `spd_app finetune` killed with SIGKILL after their first
// checkpoint and resumed write the same metrics (timing columns aside) and the same models/ as
// an uninterrupted run: a checkpoint holds everything the loops need to continue exactly (the
// same check as test_cli_train.cpp's for train).
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "kill_resume.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {

const std::vector<std::string> kSmallArgs = {
    "run.threads=1",          "qmix.rnn_hidden_dim=16",  "qmix.mixing_embed_dim=8", "qmix.hypernet_embed=16",
    "qmix.batch_size=4",      "qmix.buffer_size=50",     "run.test_nepisode=2",     "run.test_interval=2000",
    "run.log_interval=1000",  "run.checkpoint_interval=1000"};

std::vector<std::string> command(std::vector<std::string> head, const fs::path& dir, const std::vector<std::string>& tail) {
  head.insert(head.end(), {"--run-dir", dir.string()});
  head.insert(head.end(), tail.begin(), tail.end());
  head.insert(head.end(), kSmallArgs.begin(), kSmallArgs.end());
  return head;
}

// Runs `args` whole into a, and into b killed after its first checkpoint then resumed; checks
// that metrics and every model file agree.
void check_kill_and_resume(const std::string& name, const std::vector<std::string>& head,
                           const std::vector<std::string>& tail, const std::vector<std::string>& models,
                           const fs::path& root) {
  const fs::path a = root / (name + "_a"), b = root / (name + "_b");
  REQUIRE(run_app(command(head, a, tail), root / (name + "_a.log")) == 0);
  CHECK(kill_after_first_checkpoint(command(head, b, tail), b, root / (name + "_b.log")) == 128 + SIGKILL);
  REQUIRE(run_app({head[0], "--resume", "--run-dir", b.string()}, root / (name + "_b2.log")) == 0);
  CHECK(slurp(b / "log.txt").find("resumed from checkpoint") != std::string::npos);
  check_same_outputs(a, b, models);
}

}  // namespace

TEST_CASE("cli: pretrain and finetune killed with SIGKILL and resumed equal an uninterrupted run") {
  TempDir tmp("spd_kill_resume");
  SUBCASE("pretrain (SPD, reference numerics)") {
    check_kill_and_resume("pre", {"pretrain", "--env", "mpe_tag", "--algo", "spd", "--skills", "3"},
                          {"run.t_max=8000", "url.t_start=1000", "url.gw_numerics=reference"},
                          {"skill_0.params", "skill_1.learner", "skill_2.params"}, tmp.path);
  }
  SUBCASE("finetune (selection phase, then one team)") {
    const fs::path pre = tmp.path / "from";
    REQUIRE(run_app(command({"pretrain", "--env", "mpe_tag", "--algo", "diayn", "--skills", "2"}, pre,
                            {"run.t_max=2000", "url.t_start=500"}),
                    tmp.path / "from.log") == 0);
    // The selection ends at 3000, after the first checkpoint (1000): the kill interrupts it.
    check_kill_and_resume("ft", {"finetune", "--env", "mpe_tag", "--from", pre.string()},
                          {"run.t_max=8000", "finetune.judge_t=3000"}, {"policy.params", "policy.learner"},
                          tmp.path);
  }
}
