// The shared training loop (cli/training_loop.hpp) driven by a scripted task, and its loop-state
// codec (cli/loop_state.hpp): row, test and checkpoint cadence, the closing row, resume from the
// newest checkpoint, an interrupt (checkpoint, status 130) resumed to the same rows, and the
// models/ files.
#include <doctest/doctest.h>

#include <csignal>
#include <limits>
#include <string>
#include <vector>

#include "cli/checkpoint_store.hpp"
#include "cli/loop_state.hpp"
#include "cli/training_loop.hpp"
#include "temp_dir.hpp"
#include "url/model_files.hpp"

namespace fs = std::filesystem;
using spd::cli::AppConfig;
using spd::cli::Logger;
using spd::cli::MetricsRow;
using spd::test::slurp;
using spd::test::TempDir;

namespace {

// What a task saw, kept past its life (the loop owns and ends it).
struct Seen {
  int starts = 0;
  long long t_env = -1;
};

// Episodes of 10 steps; a test phase every 40 steps asks for a row; the state is t_env and a
// sum of the episodes in the window, so rows written after a resume show whether it was restored.
class ScriptedTask final : public spd::cli::TrainingTask {
 public:
  ScriptedTask(Seen& seen, long long interrupt_at) : seen_(seen), interrupt_at_(interrupt_at) {}
  ~ScriptedTask() override { seen_.t_env = t_; }
  std::string command() const override { return "scripted"; }
  std::string label() const override { return "scripted"; }
  long long t_env() const override { return t_; }
  long long episodes() const override { return t_ / 10; }
  std::string state_blob() const override { return "scripted.bin"; }
  void save_state(std::ostream& out) const override { out << t_ << ' ' << last_test_; }
  void load_state(std::istream& in) override { in >> t_ >> last_test_; }
  void save_loop(nlohmann::json& j) const override { j["window_sum"] = window_sum_; }
  void load_loop(const nlohmann::json& j) override { window_sum_ = j.at("window_sum"); }
  void start(Logger& log) override {
    ++seen_.starts;
    log.log("scripted start");
  }
  bool test_due() const override { return t_ - last_test_ >= 40; }
  bool run_test(Logger&) override {
    last_test_ = t_;
    return true;
  }
  bool closes_with_test() const override { return false; }
  std::optional<double> train_episode(Logger&) override {
    t_ += 10;
    window_sum_ += double(t_);
    if (t_ == interrupt_at_) std::raise(SIGINT);
    return double(t_);
  }
  void append_row(MetricsRow& row, Logger&) override {
    row.push_back({"window_sum", window_sum_});
    window_sum_ = 0.0;
  }
  bool writes_models() const override { return true; }
  void save_models(const fs::path& run_dir) override {
    fs::create_directories(spd::url::model_files::dir(run_dir));
    std::ofstream(spd::url::model_files::team(run_dir)) << t_;
  }
  std::string done_line(double, const fs::path&) const override { return "scripted done at " + std::to_string(t_); }

 private:
  Seen& seen_;
  long long t_ = 0, last_test_ = 0, interrupt_at_;
  double window_sum_ = 0.0;
};

AppConfig loop_config(long long t_max) {
  AppConfig c;
  c.run.t_max = t_max;
  c.run.log_interval = 25;
  c.run.test_interval = 40;
  c.run.checkpoint_interval = 30;
  c.run.keep_checkpoints = 2;
  c.run.threads = 1;
  return c;
}

// The CSV's columns step and window_sum (the others are wall-clock times).
std::vector<std::string> rows_of(const fs::path& run) {
  std::vector<std::string> rows;
  std::istringstream in(slurp(run / "metrics.csv"));
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "step,episode,window_sum,steps_per_s,elapsed_s");
  while (std::getline(in, line)) {
    const std::size_t third = line.find(',', line.find(',', line.find(',') + 1) + 1);
    rows.push_back(line.substr(0, third));
  }
  return rows;
}

int run_scripted(const AppConfig& config, const fs::path& dir, bool resume, Seen& seen, long long interrupt_at = -1) {
  return spd::cli::run_training_loop(config, dir, resume,
                                     [&] { return std::make_unique<ScriptedTask>(seen, interrupt_at); });
}

}  // namespace

TEST_CASE("cli: loop_state round-trips the counters and keeps the task's fields beside them") {
  spd::cli::LoopCounters c;
  c.last_row_t = 120;
  c.last_ckpt_t = 100;
  c.metrics_rows = 7;
  c.elapsed_s = 3.25;
  const std::string text = spd::cli::encode_loop_state(c, {{"window", {1, 2}}, {"test", nullptr}});
  const nlohmann::json j = nlohmann::json::parse(text);
  CHECK(j.at("version") == 1);
  CHECK(j.at("window") == nlohmann::json({1, 2}));  // at the top level, as the commands wrote it before
  nlohmann::json seen;
  const spd::cli::LoopCounters back = spd::cli::decode_loop_state(text, [&](const nlohmann::json& o) { seen = o; });
  CHECK(back.last_row_t == 120);
  CHECK(back.last_ckpt_t == 100);
  CHECK(back.metrics_rows == 7);
  CHECK(back.elapsed_s == 3.25);
  CHECK(seen.at("test").is_null());

  CHECK_THROWS_WITH_AS(spd::cli::encode_loop_state(c, {{"elapsed_s", 1}}),
                       "encode_loop_state: the task may not write the field 'elapsed_s'", std::invalid_argument);
  const auto ignore = [](const nlohmann::json&) {};
  CHECK_THROWS_WITH_AS(spd::cli::decode_loop_state("{\"last_row_t\": 1", ignore),
                       doctest::Contains("checkpoint: loop.json is corrupt: "), std::runtime_error);
  CHECK_THROWS_WITH_AS(spd::cli::decode_loop_state("{\"last_row_t\": 1, \"last_ckpt_t\": 1, \"metrics_rows\": 1}", ignore),
                       doctest::Contains("elapsed_s"), std::runtime_error);
  CHECK_THROWS_WITH_AS(spd::cli::decode_loop_state(text, [](const nlohmann::json&) { throw std::runtime_error("skill count differs"); }),
                       "checkpoint: loop.json is corrupt: skill count differs", std::runtime_error);

  CHECK(spd::cli::json_number(std::numeric_limits<double>::quiet_NaN()).is_null());
  CHECK(spd::cli::json_number(-std::numeric_limits<double>::infinity()).is_null());
  CHECK(spd::cli::json_number(2.5) == 2.5);
  CHECK(std::isnan(spd::cli::number_or_nan(nullptr)));
  CHECK(spd::cli::number_or_nan(2.5) == 2.5);
}

TEST_CASE("cli: the training loop's cadence, closing row, checkpoints and models") {
  TempDir tmp("spd_training_loop");
  Seen seen;
  REQUIRE(run_scripted(loop_config(105), tmp.path / "a", false, seen) == 0);
  CHECK(seen.starts == 1);
  // Rows: a test phase (every 40 steps) asks for one at once, otherwise every 25 steps since the
  // last; the closing row at 110 (the loop stops at the first t_env >= t_max).
  CHECK(rows_of(tmp.path / "a") == std::vector<std::string>{"30,3,60", "40,4,40", "70,7,180", "80,8,80",
                                                            "110,11,300"});
  const spd::cli::CheckpointStore store(tmp.path / "a" / "checkpoints", 2);
  CHECK(store.latest() == 110);  // the closing checkpoint; checkpoints at 30, 60, 90 before it
  CHECK(slurp(spd::url::model_files::team(tmp.path / "a")) == "110");
  CHECK(slurp(tmp.path / "a" / "log.txt").find("scripted done at 110") != std::string::npos);

  SUBCASE("a resumed finished run says so and does not start again") {
    Seen again;
    REQUIRE(run_scripted(loop_config(105), tmp.path / "a", true, again) == 0);
    CHECK(again.starts == 0);
    CHECK(again.t_env == 110);
    CHECK(slurp(tmp.path / "a" / "log.txt").find("already reached run.t_max = 105 (t_env 110)") != std::string::npos);
  }
  SUBCASE("a damaged newest checkpoint is skipped, named, and the older one resumes to the same rows") {
    Seen first;
    CHECK(run_scripted(loop_config(105), tmp.path / "c", false, first, 70) == 130);  // checkpoints 30, 60, 70
    const fs::path newest = tmp.path / "c" / "checkpoints" / "step_70";
    REQUIRE(fs::is_directory(newest));
    std::ofstream(newest / "scripted.bin", std::ios::binary | std::ios::trunc) << "7";  // truncated
    Seen second;
    REQUIRE(run_scripted(loop_config(105), tmp.path / "c", true, second) == 0);
    const std::string log = slurp(tmp.path / "c" / "log.txt");
    CHECK(log.find("resume: skipped the damaged checkpoint step_70: checkpoint '") != std::string::npos);
    CHECK(log.find("blob 'scripted.bin' is corrupt") != std::string::npos);
    CHECK(log.find("resumed from checkpoint step_60 at t_env 60") != std::string::npos);
    CHECK(rows_of(tmp.path / "c") == rows_of(tmp.path / "a"));
  }
  SUBCASE("an interrupt saves a checkpoint; resuming writes the uninterrupted rows") {
    Seen first;
    CHECK(run_scripted(loop_config(105), tmp.path / "b", false, first, 50) == 130);
    CHECK(first.t_env == 50);
    CHECK(slurp(tmp.path / "b" / "log.txt").find("interrupted at t_env 50: checkpoint saved; continue with "
                                                 "`spd_app scripted --resume") != std::string::npos);
    Seen second;
    REQUIRE(run_scripted(loop_config(105), tmp.path / "b", true, second) == 0);
    CHECK(second.starts == 0);
    CHECK(second.t_env == 110);
    CHECK(rows_of(tmp.path / "b") == rows_of(tmp.path / "a"));
    CHECK(slurp(tmp.path / "b" / "log.txt").find("resumed from checkpoint step_50 at t_env 50 (2 metrics rows kept)") !=
          std::string::npos);
  }
}
