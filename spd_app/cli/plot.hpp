#pragma once
// Learning curves of one or more runs on one figure: metrics.csv in, SVG out (and PNG when
// rsvg-convert is on PATH). No plotting library: the SVG is written directly.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace spd::cli {

// A numeric CSV as MetricsWriter writes it: a header, comma-separated cells, no quoting.
// Empty or non-numeric cells are NaN; a last line without its newline (a run still writing)
// is ignored.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::optional<std::size_t> find(std::string_view column) const;
};
// Throws UsageError "<origin>: line N has K fields, the header has M" for a ragged row.
CsvTable parse_csv(std::string_view text, const std::string& origin);
CsvTable read_csv(const std::filesystem::path& file);

// Axis ticks at 1, 2 or 5 times a power of ten covering [lo, hi] with about `target` ticks;
// lo/hi are the rounded-out axis ends, step the spacing, values the ticks from lo to hi.
struct Ticks {
  double lo = 0, hi = 1, step = 1;
  std::vector<double> values;
};
Ticks nice_ticks(double lo, double hi, int target = 6);
// A tick label with as many decimals as step needs; on an axis reaching `magnitude` of 1e4 or
// more, in thousands ("150k"), of 1e6 or more in millions ("1.5M").
std::string format_tick(double value, double step, double magnitude);

struct Series {
  std::string name;
  std::vector<double> x, y;  // the points where both are finite
};
struct PlotStyle {
  std::string title, x_label, y_label;
  int width = 800, height = 480;
};
// A standalone SVG document: axes with ticks and grid, one <path> per series that has points
// (<path> is used for nothing else), a legend with every series' name.
std::string render_svg(const std::vector<Series>& series, const PlotStyle& style);

// The x/y columns of a run (a run directory, or a metrics.csv file). Throws UsageError for a
// missing run or file, and for a missing column (listing the available ones).
Series load_series(const std::filesystem::path& run, const std::string& x, const std::string& y);

// The mean of several runs' curves: on the x values of the run with the most points, each run
// linearly interpolated inside its own x range (never extrapolated), averaged over the runs
// that cover that x. Named `name`.
Series mean_series(const std::vector<Series>& runs, const std::string& name);

struct PlotRequest {
  // Run directories or metrics.csv files; LABEL:RUN puts a run in a group, and every group is
  // drawn as one curve, the mean of its runs (its legend says how many).
  std::vector<std::filesystem::path> runs;
  std::string x = "step", y = "test_return_mean", title;
  std::filesystem::path out;  // a .svg file; empty: <y>.svg in the current directory
  bool force = false;         // replace existing output files
};
struct PlotReport {
  std::filesystem::path svg;
  std::optional<std::filesystem::path> png;
  std::vector<std::string> notes;  // what the user should hear: skipped runs, the PNG's fate
};
// Throws UsageError when an output file exists and force is off, or when no run has a point.
PlotReport plot_runs(const PlotRequest& request);

// The executable's path when `program` is found in a directory of $PATH.
std::optional<std::filesystem::path> find_on_path(std::string_view program);

}  // namespace spd::cli
