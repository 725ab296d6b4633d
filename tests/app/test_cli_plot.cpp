// Learning-curve plots: nice ticks, CSV parsing, a well-formed SVG with one curve per run, the
// plot command's refusals and its PNG step.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"
#include "xml_check.hpp"
#include "cli/errors.hpp"
#include "cli/metrics_writer.hpp"
#include "cli/plot.hpp"

namespace fs = std::filesystem;
using namespace spd::cli;

using namespace spd::test;  // the tests' own helpers (temp_dir.hpp, kill_resume.hpp)

namespace {

void write_run(const fs::path& dir, const std::vector<std::pair<double, double>>& points) {
  fs::create_directories(dir);
  MetricsWriter m(dir);
  // A row without y (as training rows lack test returns): skipped, not drawn at 0 or 1e9.
  m.write({{"step", 1e9}, {"test_return_mean", std::nan("")}, {"loss", 2.0}});
  for (const auto& [x, y] : points) m.write({{"step", x}, {"test_return_mean", y}, {"loss", 1.0}});
}

bool nice_step(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  return std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9;
}

}  // namespace

TEST_CASE("cli: nice ticks cover the range at 1-2-5 steps") {
  const Ticks unit = nice_ticks(0, 1);
  CHECK(unit.step == doctest::Approx(0.2));
  CHECK(unit.values.size() == 6);
  CHECK(unit.values.front() == 0.0);
  CHECK(unit.values.back() == doctest::Approx(1.0));

  const Ticks steps = nice_ticks(0, 200000, 7);
  CHECK(steps.step == 50000);
  CHECK(steps.values == std::vector<double>{0, 50000, 100000, 150000, 200000});

  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{
           {-3.7, 12.2}, {0.001, 0.0013}, {-250, -20}, {1e6, 7.5e6}, {17, 18}, {-1e-3, 1e-3}}) {
    CAPTURE(lo);
    CAPTURE(hi);
    const Ticks t = nice_ticks(lo, hi);
    CHECK(t.lo <= lo);
    CHECK(t.hi >= hi);
    CHECK(nice_step(t.step));
    CHECK(t.values.size() >= 3);
    CHECK(t.values.size() <= 11);
    CHECK(t.hi - t.lo < 3 * (hi - lo));  // covering, not swamping
    for (std::size_t i = 1; i < t.values.size(); ++i) CHECK(t.values[i] - t.values[i - 1] == doctest::Approx(t.step));
  }
  const Ticks flat = nice_ticks(5, 5);
  CHECK(flat.lo < 5);
  CHECK(flat.hi > 5);
  const Ticks zero = nice_ticks(0, 0);
  CHECK(zero.lo < 0);
  CHECK(zero.hi > 0);
  CHECK(nice_ticks(3, 1).lo <= 1);  // reversed ends are sorted
  CHECK_THROWS_AS(nice_ticks(0, std::numeric_limits<double>::infinity()), std::invalid_argument);
  CHECK_THROWS_AS(nice_ticks(std::nan(""), 1), std::invalid_argument);
  // Ticks crossing zero land exactly on it (no -2.8e-17 label).
  const Ticks across = nice_ticks(-0.3, 0.3);
  CHECK(std::find(across.values.begin(), across.values.end(), 0.0) != across.values.end());
}

TEST_CASE("cli: tick labels") {
  CHECK(format_tick(150000, 50000, 200000) == "150k");
  CHECK(format_tick(0, 50000, 200000) == "0");
  CHECK(format_tick(1500000, 500000, 3e6) == "1.5M");
  CHECK(format_tick(2000000, 500000, 3e6) == "2.0M");
  CHECK(format_tick(12500, 2500, 20000) == "12.5k");
  CHECK(format_tick(5000, 5000, 20000) == "5k");
  CHECK(format_tick(0.25, 0.05, 1) == "0.25");
  CHECK(format_tick(0.1 + 0.2, 0.1, 1) == "0.3");
  CHECK(format_tick(2, 1, 5) == "2");
  CHECK(format_tick(-20, 10, 40) == "-20");
  CHECK(format_tick(-0.0, 0.1, 1) == "0");
  CHECK(format_tick(2500, 500, 2500) == "2500");
}

TEST_CASE("cli: metrics CSV parsing") {
  const CsvTable t = parse_csv("step,a,b\n1,2,\n2,x,3.5\r\n\n3,1e-3,-4\n4,5", "m.csv");
  CHECK(t.columns == std::vector<std::string>{"step", "a", "b"});
  REQUIRE(t.rows.size() == 3);  // the last line has no newline: a row still being written
  CHECK(t.rows[0][1] == 2);
  CHECK(std::isnan(t.rows[0][2]));
  CHECK(std::isnan(t.rows[1][1]));  // not a number
  CHECK(t.rows[1][2] == 3.5);       // CRLF tolerated
  CHECK(t.rows[2][1] == 0.001);
  CHECK(t.find("b") == 2u);
  CHECK(!t.find("c"));
  try {
    parse_csv("a,b\n1,2\n1,2,3\n", "m.csv");
    FAIL("no error");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) == "m.csv: line 3 has 3 fields, the header has 2");
  }
  CHECK(parse_csv("", "m.csv").columns.empty());
}

TEST_CASE("cli: SVG has axes, a legend and one path per run") {
  std::vector<Series> series(3);
  series[0] = {"run <a> & \"b\"", {0, 1000, 2000}, {-5, 0, 12}};
  series[1] = {"second", {0, 500, 2500}, {1, 2, 3}};
  series[2] = {"single point", {1500}, {4}};
  PlotStyle style;
  style.title = "QMIX on mpe_tag";
  style.x_label = "step";
  style.y_label = "test_return_mean";
  const std::string svg = render_svg(series, style);
  std::string why;
  CHECK_MESSAGE(well_formed(svg, &why), why);
  CHECK(occurrences(svg, "<path ") == 3);
  CHECK(occurrences(svg, "stroke=\"#1f77b4\"") == 2);  // curve and legend sample of the first run
  CHECK(occurrences(svg, "stroke=\"#ff7f0e\"") == 2);
  CHECK(svg.find("run &lt;a&gt; &amp; &quot;b&quot;") != std::string::npos);
  CHECK(svg.find(">QMIX on mpe_tag</text>") != std::string::npos);
  CHECK(svg.find(">test_return_mean</text>") != std::string::npos);
  CHECK(svg.find(">3000</text>") != std::string::npos);  // x ticks past 2500
  CHECK(svg.find("h0\"") != std::string::npos);          // the single point is drawn as a dot

  // A series without points has a legend entry but no curve.
  series.push_back({"empty", {}, {}});
  const std::string with_empty = render_svg(series, style);
  CHECK(occurrences(with_empty, "<path ") == 3);
  CHECK(with_empty.find(">empty (no data)</text>") != std::string::npos);
  CHECK(well_formed(render_svg({}, style), &why));
}

TEST_CASE("cli: plot reads runs, names missing columns, and never overwrites silently") {
  TempDir tmp;
  write_run(tmp.path / "runs" / "seed1", {{0, -10}, {100, -5}, {200, 3}});
  write_run(tmp.path / "runs" / "seed2", {{0, -8}, {100, -1}});
  const Series s = load_series(tmp.path / "runs" / "seed1", "step", "test_return_mean");
  CHECK(s.name == "seed1");
  CHECK(s.x == std::vector<double>{0, 100, 200});
  CHECK(s.y == std::vector<double>{-10, -5, 3});
  CHECK(load_series(tmp.path / "runs" / "seed2" / "metrics.csv", "step", "loss").name == "seed2");

  auto usage_error = [](auto&& f) {
    try {
      f();
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("<no UsageError>");
  };
  const fs::path run1 = tmp.path / "runs" / "seed1";
  CHECK(usage_error([&] { load_series(run1, "step", "test_return"); }) ==
        "run '" + run1.string() + "': no column 'test_return' in " + (run1 / "metrics.csv").string() +
            "; available columns: step, test_return_mean, loss");
  CHECK(usage_error([&] { load_series(tmp.path / "nope", "step", "y"); }) ==
        "run '" + (tmp.path / "nope").string() + "': no such directory or file");
  CHECK(usage_error([&] { load_series(tmp.path, "step", "y"); }) ==
        "run '" + tmp.path.string() + "': no metrics.csv (is it a run directory?)");

  PlotRequest request;
  request.runs = {tmp.path / "runs" / "seed1", tmp.path / "runs" / "seed2"};
  request.y = "test_return_mean";
  request.out = tmp.path / "plots" / "curves.svg";
  request.title = "two seeds";
  const PlotReport report = plot_runs(request);
  const std::string svg = slurp(report.svg);
  std::string why;
  CHECK_MESSAGE(well_formed(svg, &why), why);
  CHECK(occurrences(svg, "<path ") == 2);
  CHECK(svg.find(">seed1</text>") != std::string::npos);
  CHECK(svg.find(">seed2</text>") != std::string::npos);
  if (find_on_path("rsvg-convert")) {
    REQUIRE(report.png);
    CHECK(slurp(*report.png).substr(0, 8) == "\x89PNG\r\n\x1a\n");
  } else {
    CHECK(!report.png);
    REQUIRE(report.notes.size() == 1);
    CHECK(report.notes[0].find("rsvg-convert is not on PATH") == 0);
  }

  const std::string before = slurp(report.svg);
  request.runs = {tmp.path / "runs" / "seed2"};
  CHECK(usage_error([&] { plot_runs(request); }) ==
        "'" + request.out.string() + "' exists; use --force to replace it or --out to write elsewhere");
  CHECK(slurp(report.svg) == before);
  request.force = true;
  CHECK(occurrences(slurp(plot_runs(request).svg), "<path ") == 1);

  request.out = tmp.path / "x.png";
  CHECK(usage_error([&] { plot_runs(request); }) == "--out: '" + request.out.string() + "' must name a .svg file");
  request.out = tmp.path / "y.svg";
  request.y = "loss_of_nothing";
  CHECK(usage_error([&] { plot_runs(request); }).find("available columns: step, test_return_mean, loss") !=
        std::string::npos);
  CHECK(!fs::exists(request.out));
  request.y = "test_return_mean";
  request.x = "episode";
  CHECK(usage_error([&] { plot_runs(request); }).find("no column 'episode'") != std::string::npos);
}

TEST_CASE("cli: LABEL:RUN groups runs into one curve, their mean") {
  // Interpolated inside each run's range, on the densest run's x values, never extrapolated.
  const Series a{"a", {0, 100, 200, 300}, {0, 10, 20, 30}};
  const Series b{"b", {0, 150, 250}, {10, 25, 35}};
  const Series m = mean_series({a, b}, "mean");
  CHECK(m.name == "mean");
  CHECK(m.x == std::vector<double>{0, 100, 200, 300});
  REQUIRE(m.y.size() == 4);
  CHECK(m.y[0] == doctest::Approx(5));             // (0 + 10) / 2
  CHECK(m.y[1] == doctest::Approx((10 + 20) / 2.0));  // b at 100: 10 + 15 * 100 / 150 = 20
  CHECK(m.y[2] == doctest::Approx((20 + 30) / 2.0));  // b at 200: 25 + 10 * 50 / 100 = 30
  CHECK(m.y[3] == doctest::Approx(30));            // b ends at 250: only a
  CHECK(mean_series({}, "none").x.empty());
  // Ends a few steps apart (rows land just after their boundary) are the same end: the last
  // point averages both runs, b's last value held, instead of a alone.
  const Series c{"c", {0, 100, 200, 303}, {0, 10, 20, 40}};
  const Series d{"d", {0, 100, 200, 300}, {0, 10, 20, 20}};
  const Series e = mean_series({c, d}, "mean");
  REQUIRE(e.x.size() == 4);
  CHECK(e.x[3] == 303);
  CHECK(e.y[3] == doctest::Approx(30));  // (40 + 20) / 2

  TempDir tmp;
  write_run(tmp.path / "s1", {{0, 0}, {100, 10}});
  write_run(tmp.path / "s2", {{0, 2}, {100, 20}});
  write_run(tmp.path / "other", {{0, 5}, {100, 5}});
  PlotRequest request;
  request.runs = {"spd:" + (tmp.path / "s1").string(), (tmp.path / "other").string(), "spd:" + (tmp.path / "s2").string()};
  request.out = tmp.path / "grouped.svg";
  const std::string svg = slurp(plot_runs(request).svg);
  CHECK(occurrences(svg, "<path ") == 2);  // the spd mean and the ungrouped run
  CHECK(svg.find(">spd (mean of 2)</text>") != std::string::npos);
  CHECK(svg.find(">other</text>") != std::string::npos);
}

TEST_CASE("cli: plot without rsvg-convert writes the SVG and says so") {
  TempDir tmp;
  write_run(tmp.path / "a", {{0, 1}, {10, 2}});
  write_run(tmp.path / "b", {});
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", tmp.path.c_str(), 1);
  PlotRequest request;
  request.runs = {tmp.path / "a", tmp.path / "b"};
  request.y = "test_return_mean";
  request.out = tmp.path / "c.svg";
  const PlotReport report = plot_runs(request);
  ::setenv("PATH", saved.c_str(), 1);
  CHECK(!report.png);
  CHECK(!fs::exists(tmp.path / "c.png"));
  REQUIRE(report.notes.size() == 2);
  CHECK(report.notes[0] == "run '" + (tmp.path / "b").string() + "' has no rows with both step and test_return_mean");
  CHECK(report.notes[1].rfind("rsvg-convert is not on PATH", 0) == 0);
  CHECK(occurrences(slurp(report.svg), "<path ") == 1);

  // Same-named runs in different folders are told apart by path.
  write_run(tmp.path / "x" / "seed", {{0, 1}});
  write_run(tmp.path / "y" / "seed", {{0, 2}});
  request.runs = {tmp.path / "x" / "seed", tmp.path / "y" / "seed"};
  request.out = tmp.path / "d.svg";
  const std::string svg = slurp(plot_runs(request).svg);
  CHECK(svg.find(">" + (tmp.path / "x" / "seed").string() + "</text>") != std::string::npos);
  CHECK(svg.find(">" + (tmp.path / "y" / "seed").string() + "</text>") != std::string::npos);

  request.runs = {tmp.path / "b"};
  request.out = tmp.path / "e.svg";
  try {
    plot_runs(request);
    FAIL("no error");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) == "plot: no run has a row with both step and test_return_mean");
  }
  CHECK(!fs::exists(request.out));
}

TEST_CASE("cli: spd_app plot and replay from the command line") {
  TempDir tmp;
  write_run(tmp.path / "r", {{0, 1}, {5, 2}});
  const fs::path out = tmp.path / "fig.svg";
  const std::string exe = SPD_APP_EXE;
  auto status_of = [](const std::string& command) {
    const int s = std::system((command + " >/dev/null 2>&1").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  CHECK(status_of(exe + " plot " + (tmp.path / "r").string() + " --out " + out.string()) == 0);
  CHECK(occurrences(slurp(out), "<path ") == 1);
  CHECK(status_of(exe + " plot " + (tmp.path / "r").string() + " --out " + out.string()) == 2);  // exists
  CHECK(status_of(exe + " plot " + (tmp.path / "r").string() + " --out " + out.string() + " --force") == 0);
  CHECK(status_of(exe + " plot " + (tmp.path / "r").string() + " --y nope --out " + (tmp.path / "n.svg").string()) == 2);
  CHECK(status_of(exe + " plot") == 2);

  std::ofstream(tmp.path / "state.json")
      << R"({"agents": [{"pos": [0, 0], "vel": [0, 0]}, {"pos": [0.5, 0], "vel": [0, 0]}], "landmarks": []})";
  std::ofstream(tmp.path / "actions.csv") << "1,0\n2,3\n";
  const fs::path trace = tmp.path / "trace.csv";
  const std::string replay = exe + " replay --env mpe_tag --init " + (tmp.path / "state.json").string() +
                             " --actions " + (tmp.path / "actions.csv").string() + " --out " + trace.string();
  CHECK(status_of(replay) == 0);
  CHECK(slurp(trace).rfind("step,entity,x,y,vx,vy,reward\n", 0) == 0);
  CHECK(status_of(replay) == 2);  // the trace exists
  CHECK(status_of(replay + " --force") == 0);
  CHECK(status_of(replay + " --force --prey 0") == 2);
  CHECK(status_of(replay + " --force --env atari") == 2);
  std::ofstream(tmp.path / "actions.csv") << "1,9\n";  // a bad action: a runtime failure, status 1
  CHECK(status_of(replay + " --force") == 1);
  CHECK(status_of(exe + " replay --init none.json --actions none.csv --out " + (tmp.path / "t2.csv").string()) == 2);
}
