// Run directories: refusal to reuse a non-empty directory, the lock, the log, the metrics files
// (columns, truncation on resume, crash repair), atomic files and the checkpoint store
// (keep-last-K, interrupted saves, corruption).
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "temp_dir.hpp"
#include "cli/run_dir.hpp"

namespace fs = std::filesystem;
using namespace spd::cli;

using spd::test::has;
using spd::test::slurp;
using spd::test::TempDir;

namespace {

void append(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::app | std::ios::binary) << text; }

std::size_t count_lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

template <class E, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "<no exception>";
}

}  // namespace

TEST_CASE("cli: write_file_atomic replaces the whole file and leaves no temporary") {
  TempDir tmp;
  const fs::path f = tmp.path / "a.txt";
  write_file_atomic(f, "first");
  write_file_atomic(f, "second, longer");
  CHECK(slurp(f) == "second, longer");
  write_file_atomic(f, "");
  CHECK(slurp(f).empty());
  CHECK(entries(tmp.path) == std::vector<std::string>{"a.txt"});
  const std::string m = error_of<std::runtime_error>([&] { write_file_atomic(tmp.path / "no" / "b.txt", "x"); });
  CHECK(m.find((tmp.path / "no").string()) != std::string::npos);
  CHECK(m.find("No such file or directory") != std::string::npos);
}

TEST_CASE("cli: a new run refuses a non-empty directory") {
  TempDir tmp;
  CHECK_NOTHROW(check_new_run_dir(tmp.path / "absent"));
  CHECK_NOTHROW(check_new_run_dir(tmp.path));  // empty
  std::ofstream(tmp.path / "notes.txt") << "mine";
  CHECK(error_of<UsageError>([&] { check_new_run_dir(tmp.path); }) ==
        "run directory '" + tmp.path.string() +
            "' already exists and is not empty; use --resume to continue that run, or --run-dir to choose another "
            "directory");
  CHECK(error_of<UsageError>([&] { check_new_run_dir(tmp.path / "notes.txt"); }) ==
        "'" + (tmp.path / "notes.txt").string() + "' exists and is not a directory");
  const AppConfig config;
  CHECK_THROWS_AS(RunDirectory::create(tmp.path, config), UsageError);
  CHECK(entries(tmp.path) == std::vector<std::string>{"notes.txt"});
  CHECK(slurp(tmp.path / "notes.txt") == "mine");
}

TEST_CASE("cli: default run directory names") {
  AppConfig c;
  c.run.name = "exp1";
  CHECK(default_run_dir(c) == fs::path("runs/exp1"));
  c.run.name.clear();
  const std::string name = default_run_dir(c).filename().string();
  CHECK(default_run_dir(c).parent_path() == fs::path("runs"));
  CHECK(name.rfind("mpe_tag-qmix-", 0) == 0);
  CHECK(name.size() == std::string("mpe_tag-qmix-20250101-120000").size());
}

TEST_CASE("cli: a run directory's layout, lock and resume") {
  TempDir tmp;
  const fs::path dir = tmp.path / "runs" / "r1";
  AppConfig config;
  config.qmix.lr = 0.0025;
  {
    RunDirectory run = RunDirectory::create(dir, config);
    CHECK(run.path() == dir);
    CHECK(entries(dir) == std::vector<std::string>{".lock", "checkpoints", "config.toml", "log.txt", "metrics.csv",
                                                   "metrics.jsonl"});
    CHECK(config_differences(resolve_config(read_config_file(dir / "config.toml")), config).empty());
    CHECK(slurp(dir / "log.txt").find("new run in ") != std::string::npos);
    // A second process (here: a second open file description) is refused while this one runs.
    const std::string m = error_of<UsageError>([&] { RunDirectory::open(dir, config); });
    CHECK(m == "run directory '" + dir.string() + "' is in use by another spd_app process (pid " +
                   std::to_string(::getpid()) + ")");
    RunDirectory moved = std::move(run);
    CHECK_THROWS_AS(RunDirectory::open(dir, config), UsageError);  // the lock moved with it
    moved.metrics().write({{"step", 1}});
  }
  // Creating again refuses (it is not empty); resuming works once the first one is gone.
  CHECK_THROWS_AS(RunDirectory::create(dir, config), UsageError);
  AppConfig extended = config;
  extended.run.t_max = 300000;
  {
    RunDirectory run = RunDirectory::open(dir, extended);
    CHECK(run.metrics().rows() == 1);
    CHECK(resolve_config(read_config_file(dir / "config.toml")).run.t_max == 300000);
    const std::string log = slurp(dir / "log.txt");
    CHECK(log.find("resuming run in ") != std::string::npos);
    CHECK(log.find("configuration changed on resume: run.t_max 200000 -> 300000") != std::string::npos);
    CHECK(log.find("new run in ") < log.find("resuming run in "));  // appended, not replaced
  }
  CHECK(error_of<UsageError>([&] { RunDirectory::open(tmp.path / "nope", config); }) ==
        "--resume: run directory '" + (tmp.path / "nope").string() + "' does not exist");
  CHECK(error_of<UsageError>([&] { RunDirectory::open(tmp.path, config); }) ==
        "--resume: '" + tmp.path.string() + "' is not a run directory (no config.toml)");
  AppConfig invalid;
  invalid.run.t_max = 0;
  CHECK_THROWS_AS(RunDirectory::create(tmp.path / "other", invalid), UsageError);
  CHECK(!fs::exists(tmp.path / "other"));
}

TEST_CASE("cli: logger lines are timestamped, appended and echoed") {
  TempDir tmp;
  std::vector<std::string> echoed;
  {
    Logger log(tmp.path / "log.txt");
    log.set_echo([&](std::string_view line) { echoed.emplace_back(line); });
    log.log("first");
  }
  Logger(tmp.path / "log.txt").log("second");
  const std::string text = slurp(tmp.path / "log.txt");
  REQUIRE(count_lines(text) == 2);
  // "YYYY-MM-DD HH:MM:SS.mmm  message"
  CHECK(text.size() > 25);
  CHECK(text[4] == '-');
  CHECK(text[10] == ' ');
  CHECK(text[19] == '.');
  CHECK(text.substr(23, 7) == "  first");
  CHECK(text.find("  second\n") != std::string::npos);
  REQUIRE(echoed.size() == 1);
  CHECK(echoed[0] == text.substr(0, text.find('\n')));
  CHECK_THROWS_AS(Logger(tmp.path / "missing" / "log.txt"), std::runtime_error);
}

TEST_CASE("cli: metrics columns are fixed by the first row") {
  TempDir tmp;
  MetricsWriter m(tmp.path);
  CHECK(m.rows() == 0);
  m.write({{"step", 100}, {"loss", 0.5}, {"test_return", std::nan("")}});
  m.write({{"step", 200}, {"test_return", -1.25}});          // loss left out
  m.write({{"test_return", 3}, {"step", 300}, {"loss", 1e-9}});  // any order
  CHECK(m.rows() == 3);
  CHECK(m.columns() == std::vector<std::string>{"step", "loss", "test_return"});
  CHECK(slurp(m.csv_path()) == "step,loss,test_return\n100,0.5,\n200,,-1.25\n300,1e-09,3\n");
  CHECK(slurp(m.jsonl_path()) ==
        "{\"step\":100,\"loss\":0.5,\"test_return\":null}\n{\"step\":200,\"test_return\":-1.25}\n"
        "{\"step\":300,\"loss\":1e-09,\"test_return\":3}\n");
  CHECK(error_of<std::invalid_argument>([&] { m.write({{"step", 1}, {"new", 2}}); }) ==
        "metrics: column 'new' is not among the columns fixed by the first row (step, loss, test_return)");
  CHECK(error_of<std::invalid_argument>([&] { m.write({{"step", 1}, {"step", 2}}); }) ==
        "metrics: column 'step' appears twice in one row");
  CHECK_THROWS_AS(m.write({{"a,b", 1}}), std::invalid_argument);
  CHECK(m.rows() == 3);  // rejected rows write nothing
  CHECK(count_lines(slurp(m.csv_path())) == 4);

  TempDir other;
  MetricsWriter first(other.path);
  CHECK(error_of<std::invalid_argument>([&] { first.write({{"x", 1}, {"x", 2}}); }) ==
        "metrics: column 'x' appears twice in one row");
  CHECK(first.columns().empty());
  CHECK(slurp(first.csv_path()).empty());
}

TEST_CASE("cli: metrics reopen, truncate to a checkpoint's rows, and repair a torn row") {
  TempDir tmp;
  {
    MetricsWriter m(tmp.path);
    for (int i = 1; i <= 5; ++i) m.write({{"step", i * 10.0}, {"r", i * 0.5}});
  }
  MetricsWriter m(tmp.path);
  CHECK(m.rows() == 5);
  CHECK(m.columns() == std::vector<std::string>{"step", "r"});
  m.truncate(3);
  CHECK(m.rows() == 3);
  CHECK(slurp(m.csv_path()) == "step,r\n10,0.5\n20,1\n30,1.5\n");
  CHECK(count_lines(slurp(m.jsonl_path())) == 3);
  m.write({{"step", 40}, {"r", 9}});
  m.sync();
  CHECK(slurp(m.csv_path()) == "step,r\n10,0.5\n20,1\n30,1.5\n40,9\n");
  CHECK(slurp(m.jsonl_path()).substr(slurp(m.jsonl_path()).rfind('{')) == "{\"step\":40,\"r\":9}\n");
  CHECK(error_of<std::invalid_argument>([&] { m.truncate(5); }) ==
        "metrics: cannot keep 5 rows, the files hold only 4");
  m.truncate(0);
  CHECK(slurp(m.csv_path()) == "step,r\n");  // the header stays: columns are still fixed
  CHECK(slurp(m.jsonl_path()).empty());

  // kill -9 between the two files, or in the middle of a line.
  TempDir crash;
  {
    MetricsWriter w(crash.path);
    w.write({{"step", 1}, {"r", 1}});
    w.write({{"step", 2}, {"r", 2}});
  }
  append(crash.path / "metrics.csv", "3,3\n4,");  // one full row the JSONL lacks, one torn
  append(crash.path / "metrics.jsonl", "{\"step\":3,");
  MetricsWriter w(crash.path);
  CHECK(w.rows() == 2);
  CHECK(slurp(w.csv_path()) == "step,r\n1,1\n2,2\n");
  CHECK(slurp(w.jsonl_path()) == "{\"step\":1,\"r\":1}\n{\"step\":2,\"r\":2}\n");
  w.write({{"step", 3}, {"r", 4}});
  CHECK(slurp(w.csv_path()) == "step,r\n1,1\n2,2\n3,4\n");
}

TEST_CASE("cli: checkpoint store saves atomically and keeps the last K") {
  TempDir tmp;
  const fs::path dir = tmp.path / "checkpoints";
  CheckpointStore store(dir, 2);
  CHECK(!store.latest());
  CHECK(store.steps().empty());
  std::string binary(300, '\0');
  for (std::size_t i = 0; i < binary.size(); ++i) binary[i] = static_cast<char>(i * 7);
  store.save(100, {{"trainer.bin", binary}, {"loop.json", "{}"}});
  CHECK(store.latest() == 100);
  CHECK(slurp(dir / "latest") == "step_100\n");
  store.save(200, {{"trainer.bin", "two"}});
  store.save(300, {{"trainer.bin", "three"}, {"empty", ""}});
  CHECK(store.steps() == std::vector<long long>{200, 300});  // step_100 deleted
  CHECK(store.latest() == 300);
  CHECK(slurp(dir / "latest") == "step_300\n");
  const CheckpointBlobs b = store.load(300);
  CHECK(b == CheckpointBlobs{{"trainer.bin", "three"}, {"empty", ""}});
  CHECK(store.load(200).at("trainer.bin") == "two");
  CHECK(entries(dir) == std::vector<std::string>{"latest", "step_200", "step_300"});

  // Saving a step again replaces it whole.
  store.save(300, {{"trainer.bin", "three again"}});
  CHECK(store.load(300) == CheckpointBlobs{{"trainer.bin", "three again"}});
  CHECK(entries(dir) == std::vector<std::string>{"latest", "step_200", "step_300"});

  // A binary blob survives byte for byte.
  CheckpointStore big(tmp.path / "big", 1);
  big.save(0, {{"b", binary}});
  CHECK(big.load(0).at("b") == binary);

  CHECK_THROWS_AS(store.save(-1, {}), std::invalid_argument);
  CHECK_THROWS_AS(store.save(1, {{"../x", "y"}}), std::invalid_argument);
  CHECK_THROWS_AS(store.save(1, {{"MANIFEST", "y"}}), std::invalid_argument);
  CHECK_THROWS_AS(store.save(1, {{".hidden", "y"}}), std::invalid_argument);
  CHECK_THROWS_AS(CheckpointStore(dir, 0), std::invalid_argument);
}

TEST_CASE("cli: an interrupted save is ignored and nothing else is deleted") {
  TempDir tmp;
  const fs::path dir = tmp.path / "checkpoints";
  CheckpointStore store(dir, 2);
  store.save(10, {{"a", "ten"}});
  store.save(20, {{"a", "twenty"}});
  // A crash while building step_30: blobs written, no MANIFEST yet.
  fs::create_directories(dir / ".tmp-step_30-12345");
  std::ofstream(dir / ".tmp-step_30-12345" / "a") << "thir";
  // Directories that look like checkpoints but are not complete ones, and files of the user.
  fs::create_directories(dir / "step_40");
  std::ofstream(dir / "step_40" / "a") << "no manifest";
  fs::create_directories(dir / "step_050");
  std::ofstream(dir / "notes.txt") << "mine";
  // A MANIFEST cut short (no "end") does not count either.
  fs::create_directories(dir / "step_45");
  std::ofstream(dir / "step_45" / "MANIFEST") << "spd_app checkpoint v1\nstep 45\nblob a 3 0\n";
  std::ofstream(dir / "step_45" / "a") << "abc";

  CHECK(store.latest() == 20);
  CHECK(store.steps() == std::vector<long long>{10, 20});
  CHECK(CheckpointStore(dir, 2).latest() == 20);  // a fresh store (a resumed process) agrees
  CHECK(error_of<std::runtime_error>([&] { store.load(40); }) ==
        "checkpoint '" + (dir / "step_40").string() + "' does not exist or is incomplete (no valid MANIFEST)");

  store.save(30, {{"a", "thirty"}});
  store.save(50, {{"a", "fifty"}});
  CHECK(store.steps() == std::vector<long long>{30, 50});
  // The interrupted temporary is gone; the incomplete and foreign entries are untouched.
  CHECK(entries(dir) ==
        std::vector<std::string>{"latest", "notes.txt", "step_050", "step_30", "step_40", "step_45", "step_50"});
  CHECK(slurp(dir / "notes.txt") == "mine");

  // A blob changed on disk (same size) is caught by the hash.
  std::ofstream(dir / "step_50" / "a", std::ios::binary | std::ios::trunc) << "FIFTY";
  CHECK(error_of<std::runtime_error>([&] { store.load(50); }) ==
        "checkpoint '" + (dir / "step_50").string() + "': blob 'a' is corrupt (size or hash differs from the MANIFEST)");
  // A truncated blob makes the checkpoint incomplete, and latest() falls back to the previous one.
  std::ofstream(dir / "step_50" / "a", std::ios::binary | std::ios::trunc) << "fif";
  CHECK(store.latest() == 30);
}

TEST_CASE("cli: resume's checkpoint is the newest that loads; each damaged newer one is named with its problem") {
  TempDir tmp;
  const fs::path dir = tmp.path / "checkpoints";
  CheckpointStore store(dir, 5);
  CHECK_FALSE(store.load_newest_valid().has_value());  // no checkpoint at all: start over
  for (const long long step : {10, 20, 30, 40, 50}) store.save(step, {{"a", "state " + std::to_string(step)}});
  const auto newest = store.load_newest_valid();
  REQUIRE(newest.has_value());
  CHECK(newest->step == 50);
  CHECK(newest->skipped.empty());

  // Every kind of damage, one per checkpoint from the newest down: each is skipped with its reason.
  std::ofstream(dir / "step_50" / "a", std::ios::binary | std::ios::trunc) << "sta";           // truncated
  std::ofstream(dir / "step_40" / "a", std::ios::binary | std::ios::trunc) << "STATE 40";      // altered
  std::ofstream(dir / "step_30" / "MANIFEST", std::ios::binary | std::ios::trunc) << "junk";   // MANIFEST
  fs::remove(dir / "step_20" / "a");                                                         // missing
  const auto found = store.load_newest_valid();
  REQUIRE(found.has_value());
  CHECK(found->step == 10);
  CHECK(found->blobs.at("a") == "state 10");
  REQUIRE(found->skipped.size() == 4);
  CHECK(found->skipped[0].rfind("step_50: ", 0) == 0);
  CHECK(has(found->skipped[0], "blob 'a' is corrupt"));
  CHECK(found->skipped[1].rfind("step_40: ", 0) == 0);
  CHECK(has(found->skipped[1], "blob 'a' is corrupt"));
  CHECK(found->skipped[2].rfind("step_30: ", 0) == 0);
  CHECK(has(found->skipped[2], "no valid MANIFEST"));
  CHECK(found->skipped[3].rfind("step_20: ", 0) == 0);

  // A MANIFEST naming a file outside its checkpoint (size and hash right) is damage, not a blob.
  {
    std::string manifest = spd::cli::read_file(dir / "step_10" / "MANIFEST");
    manifest.replace(manifest.find("step 10"), 7, "step 60");
    manifest.replace(manifest.find("blob a "), 7, "blob ../step_10/a ");
    fs::create_directory(dir / "step_60");
    std::ofstream(dir / "step_60" / "MANIFEST", std::ios::binary) << manifest;
    const auto past = store.load_newest_valid();
    REQUIRE(past.has_value());
    CHECK(past->step == 10);
    REQUIRE_FALSE(past->skipped.empty());
    CHECK(past->skipped[0].rfind("step_60: ", 0) == 0);
    CHECK(has(past->skipped[0], "no valid MANIFEST"));
    CHECK_THROWS_AS(store.load(60), std::runtime_error);
    fs::remove_all(dir / "step_60");
  }

  // None loads: an error naming each, and nothing deleted.
  std::ofstream(dir / "step_10" / "a", std::ios::binary | std::ios::trunc) << "x";
  const std::string why = error_of<std::runtime_error>([&] { (void)store.load_newest_valid(); });
  CHECK(has(why, "no checkpoint in '" + dir.string() + "' can be loaded (nothing was deleted)"));
  for (const char* step : {"step_10", "step_20", "step_30", "step_40", "step_50"}) {
    CAPTURE(step);
    CHECK(has(why, std::string("\n  ") + step + ": "));
    CHECK(fs::is_directory(dir / step));
  }
}
