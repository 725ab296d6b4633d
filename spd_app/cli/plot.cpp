#include "cli/plot.hpp"

#include "cli/evaluate_command.hpp"

#include "cli/svg_text.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include "cli/atomic_file.hpp"
#include "cli/errors.hpp"

extern char** environ;

namespace spd::cli {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto at = line.find(sep, start);
    parts.push_back(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

double parse_cell(std::string_view cell) {
  while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
  while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
  double v = kNaN;
  const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  return ec == std::errc() && ptr == cell.data() + cell.size() ? v : kNaN;
}

// 1, 2, 5 or 10 times a power of ten near x (rounded, or the next one up).
double nice_number(double x, bool round) {
  const double exponent = std::floor(std::log10(x));
  const double fraction = x / std::pow(10.0, exponent);
  double nice;
  if (round) nice = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  else nice = fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 5 ? 5 : 10;
  return nice * std::pow(10.0, exponent);
}

std::string run_name(const fs::path& run) {
  fs::path p = run.filename() == "metrics.csv" ? run.parent_path() : run;
  if (p.filename().empty()) p = p.parent_path();  // "runs/a/"
  if (p.empty() || p.filename() == "." || p.filename() == "..") {
    std::error_code ec;
    const fs::path absolute = fs::weakly_canonical(p.empty() ? fs::path(".") : p, ec);
    if (!ec && !absolute.filename().empty()) return absolute.filename().string();
  }
  return p.filename().string();
}

}  // namespace

std::optional<std::size_t> CsvTable::find(std::string_view column) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == column) return i;
  return std::nullopt;
}

CsvTable parse_csv(std::string_view text, const std::string& origin) {
  CsvTable table;
  std::size_t line_number = 0, start = 0;
  for (std::size_t nl = text.find('\n'); nl != std::string_view::npos; nl = text.find('\n', start)) {
    std::string_view line = text.substr(start, nl - start);
    start = nl + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number == 1) {
      for (const auto name : split(line, ',')) table.columns.emplace_back(name);
      continue;
    }
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    if (cells.size() != table.columns.size())
      throw UsageError(origin + ": line " + std::to_string(line_number) + " has " + std::to_string(cells.size()) +
                       " fields, the header has " + std::to_string(table.columns.size()));
    std::vector<double> row;
    row.reserve(cells.size());
    for (const auto cell : cells) row.push_back(parse_cell(cell));
    table.rows.push_back(std::move(row));
  }
  return table;
}

CsvTable read_csv(const fs::path& file) {
  std::string text;
  try {
    text = read_file(file);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  return parse_csv(text, file.string());
}

Ticks nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument("nice_ticks: the range must be finite (got " + std::to_string(lo) + ", " +
                                std::to_string(hi) + ")");
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {  // one value: a unit-wide axis around it
    const double half = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= half;
    hi += half;
  }
  target = std::max(target, 2);
  Ticks t;
  const double range = nice_number(hi - lo, false);
  t.step = nice_number(range / (target - 1), true);
  t.lo = std::floor(lo / t.step) * t.step;
  t.hi = std::ceil(hi / t.step) * t.step;
  const auto count = static_cast<long long>(std::llround((t.hi - t.lo) / t.step));
  for (long long i = 0; i <= count; ++i) {
    const double v = t.lo + static_cast<double>(i) * t.step;
    t.values.push_back(std::abs(v) < t.step * 1e-9 ? 0.0 : v);  // no -0 or 1e-17 labels
  }
  return t;
}

std::string format_tick(double value, double step, double magnitude) {
  if (value == 0) return "0";
  double scale = 1;
  const char* suffix = "";
  if (magnitude >= 1e6) {
    scale = 1e6;
    suffix = "M";
  } else if (magnitude >= 1e4) {
    scale = 1e3;
    suffix = "k";
  }
  // As many decimals as the step needs to be exact (2.5k steps need one), at most six.
  const double scaled_step = step / scale;
  int decimals = 0;
  for (double p = 1; decimals < 6; ++decimals, p *= 10) {
    const double shifted = scaled_step * p;
    if (std::abs(shifted - std::round(shifted)) < 1e-6 * std::max(1.0, shifted)) break;
  }
  char text[48];
  std::snprintf(text, sizeof text, "%.*f%s", decimals, value / scale, suffix);
  return text;
}

std::string render_svg(const std::vector<Series>& series, const PlotStyle& style) {
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  std::size_t longest_name = 0;
  for (const Series& s : series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
    }
    longest_name = std::max(longest_name, s.name.size());
  }
  if (!(xmin <= xmax)) xmin = 0, xmax = 1, ymin = 0, ymax = 1;  // nothing to draw: an empty frame
  const Ticks xt = nice_ticks(xmin, xmax, 7), yt = nice_ticks(ymin, ymax, 6);

  const double width = style.width, height = style.height;
  const double legend_width = std::min(260.0, 40.0 + 7.0 * static_cast<double>(longest_name));
  const double left = 72, right = 16 + legend_width, top = style.title.empty() ? 20 : 44, bottom = 56;
  const double pw = width - left - right, ph = height - top - bottom;
  auto px = [&](double x) { return left + (x - xt.lo) / (xt.hi - xt.lo) * pw; };
  auto py = [&](double y) { return top + ph - (y - yt.lo) / (yt.hi - yt.lo) * ph; };

  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + svg_num(width) + "\" height=\"" + svg_num(height) +
         "\" viewBox=\"0 0 " + svg_num(width) + " " + svg_num(height) +
         "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"12\">\n";
  svg += "<rect x=\"0\" y=\"0\" width=\"" + svg_num(width) + "\" height=\"" + svg_num(height) + "\" fill=\"white\"/>\n";
  if (!style.title.empty())
    svg += "<text x=\"" + svg_num(left + pw / 2) + "\" y=\"26\" text-anchor=\"middle\" font-size=\"15\">" +
           xml_escape(style.title) + "</text>\n";
  for (const double v : xt.values) {
    const double x = px(v);
    svg += "<line x1=\"" + svg_num(x) + "\" y1=\"" + svg_num(top) + "\" x2=\"" + svg_num(x) + "\" y2=\"" + svg_num(top + ph) +
           "\" stroke=\"#e5e5e5\"/>\n";
    svg += "<line x1=\"" + svg_num(x) + "\" y1=\"" + svg_num(top + ph) + "\" x2=\"" + svg_num(x) + "\" y2=\"" + svg_num(top + ph + 5) +
           "\" stroke=\"black\"/>\n";
    svg += "<text x=\"" + svg_num(x) + "\" y=\"" + svg_num(top + ph + 19) + "\" text-anchor=\"middle\">" +
           xml_escape(format_tick(v, xt.step, std::max(std::abs(xt.lo), std::abs(xt.hi)))) + "</text>\n";
  }
  for (const double v : yt.values) {
    const double y = py(v);
    svg += "<line x1=\"" + svg_num(left) + "\" y1=\"" + svg_num(y) + "\" x2=\"" + svg_num(left + pw) + "\" y2=\"" + svg_num(y) +
           "\" stroke=\"#e5e5e5\"/>\n";
    svg += "<line x1=\"" + svg_num(left - 5) + "\" y1=\"" + svg_num(y) + "\" x2=\"" + svg_num(left) + "\" y2=\"" + svg_num(y) +
           "\" stroke=\"black\"/>\n";
    svg += "<text x=\"" + svg_num(left - 8) + "\" y=\"" + svg_num(y + 4) + "\" text-anchor=\"end\">" +
           xml_escape(format_tick(v, yt.step, std::max(std::abs(yt.lo), std::abs(yt.hi)))) + "</text>\n";
  }
  svg += "<rect x=\"" + svg_num(left) + "\" y=\"" + svg_num(top) + "\" width=\"" + svg_num(pw) + "\" height=\"" + svg_num(ph) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  if (!style.x_label.empty())
    svg += "<text x=\"" + svg_num(left + pw / 2) + "\" y=\"" + svg_num(height - 14) + "\" text-anchor=\"middle\">" +
           xml_escape(style.x_label) + "</text>\n";
  if (!style.y_label.empty())
    svg += "<text x=\"18\" y=\"" + svg_num(top + ph / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 18 " +
           svg_num(top + ph / 2) + ")\">" + xml_escape(style.y_label) + "</text>\n";

  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const std::string colour = series_colour(k);
    // Past ten runs the colours repeat; a dash pattern keeps the curves apart.
    const std::string dash = k >= kSeriesColours ? " stroke-dasharray=\"6 3\"" : "";
    if (!s.x.empty()) {
      std::string d;
      for (std::size_t i = 0; i < s.x.size(); ++i) d += (i ? " L" : "M") + svg_num(px(s.x[i])) + " " + svg_num(py(s.y[i]));
      if (s.x.size() == 1) d += " h0";  // one point: the round cap draws a dot
      svg += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + colour +
             "\" stroke-width=\"1.8\" stroke-linejoin=\"round\" stroke-linecap=\"round\"" + dash + "/>\n";
    }
    const double ly = top + 10 + 18.0 * static_cast<double>(k);
    const double lx = left + pw + 12;
    svg += "<line x1=\"" + svg_num(lx) + "\" y1=\"" + svg_num(ly) + "\" x2=\"" + svg_num(lx + 22) + "\" y2=\"" + svg_num(ly) +
           "\" stroke=\"" + colour + "\" stroke-width=\"2.5\"" + dash + "/>\n";
    svg += "<text x=\"" + svg_num(lx + 28) + "\" y=\"" + svg_num(ly + 4) + "\">" +
           xml_escape(s.x.empty() ? s.name + " (no data)" : s.name) + "</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

Series load_series(const fs::path& run, const std::string& x, const std::string& y) {
  std::error_code ec;
  if (!fs::exists(run, ec)) throw UsageError("run '" + run.string() + "': no such directory or file");
  const fs::path csv = fs::is_directory(run, ec) ? run / "metrics.csv" : run;
  if (!fs::is_regular_file(csv, ec))
    throw UsageError("run '" + run.string() + "': no metrics.csv (is it a run directory?)");
  const CsvTable table = read_csv(csv);
  if (table.columns.empty()) throw UsageError("run '" + run.string() + "': " + csv.string() + " has no header yet");
  auto column = [&](const std::string& name) {
    if (const auto i = table.find(name)) return *i;
    std::string available;
    for (const auto& c : table.columns) available += (available.empty() ? "" : ", ") + c;
    throw UsageError("run '" + run.string() + "': no column '" + name + "' in " + csv.string() +
                     "; available columns: " + available);
  };
  const std::size_t xi = column(x), yi = column(y);
  Series s;
  s.name = run_name(run);
  for (const auto& row : table.rows)
    if (std::isfinite(row[xi]) && std::isfinite(row[yi])) {
      s.x.push_back(row[xi]);
      s.y.push_back(row[yi]);
    }
  return s;
}

std::optional<fs::path> find_on_path(std::string_view program) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  for (const auto dir : split(path, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : std::string(dir)) / std::string(program);
    std::error_code ec;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate, ec)) return candidate;
  }
  return std::nullopt;
}

namespace {

// Runs argv[0] (found on PATH) and waits; returns the exit status, or -1 when it did not start.
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs of one group log on the same schedule but a row lands a few steps after its boundary
// (an episode ends there), so their last points differ by a few steps: within a tenth of a
// run's median spacing of its ends, a point counts as the end rather than past it. Without
// this the group's last point is the mean of whichever run logged last, alone.
double end_slack(const Series& r) {
  if (r.x.size() < 2) return 0.0;
  std::vector<double> gaps;
  for (std::size_t i = 1; i < r.x.size(); ++i) gaps.push_back(r.x[i] - r.x[i - 1]);
  std::nth_element(gaps.begin(), gaps.begin() + std::ptrdiff_t(gaps.size() / 2), gaps.end());
  return 0.1 * gaps[gaps.size() / 2];
}

}  // namespace

Series mean_series(const std::vector<Series>& runs, const std::string& name) {
  Series out;
  out.name = name;
  const Series* grid = nullptr;
  for (const Series& r : runs)
    if (!grid || r.x.size() > grid->x.size()) grid = &r;
  if (!grid) return out;
  std::vector<double> slack;
  for (const Series& r : runs) slack.push_back(end_slack(r));
  for (const double x : grid->x) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const Series& r = runs[k];
      if (r.x.empty() || x < r.x.front() - slack[k] || x > r.x.back() + slack[k]) continue;
      const auto hi = std::lower_bound(r.x.begin(), r.x.end(), x);
      const std::size_t j = static_cast<std::size_t>(hi - r.x.begin());
      if (j == r.x.size()) {
        sum += r.y.back();
      } else if (r.x[j] == x || j == 0) {
        sum += r.y[j];
      } else {
        const double t = (x - r.x[j - 1]) / (r.x[j] - r.x[j - 1]);
        sum += r.y[j - 1] + t * (r.y[j] - r.y[j - 1]);
      }
      ++n;
    }
    if (n > 0) {
      out.x.push_back(x);
      out.y.push_back(sum / n);
    }
  }
  return out;
}

PlotReport plot_runs(const PlotRequest& request) {
  if (request.runs.empty()) throw UsageError("plot: no runs given");
  PlotReport report;
  report.svg = request.out.empty() ? fs::path(request.y + ".svg") : request.out;
  if (report.svg.extension() != ".svg")
    throw UsageError("--out: '" + report.svg.string() + "' must name a .svg file");
  const fs::path png = fs::path(report.svg).replace_extension(".png");
  const auto converter = find_on_path("rsvg-convert");
  std::error_code ec;
  for (const fs::path& target : {report.svg, png}) {
    if (target == png && !converter) continue;
    if (fs::exists(target, ec) && !request.force)
      throw UsageError("'" + target.string() + "' exists; use --force to replace it or --out to write elsewhere");
  }

  // One legend entry per ungrouped run and per group (at its first run), in argument order.
  struct Entry {
    std::string name;
    fs::path path;         // the run (ungrouped) or the label
    std::vector<Series> runs;  // one for an ungrouped run; the group's members otherwise
    bool group = false;
  };
  std::vector<Entry> entries;
  std::map<std::string, int> seen;
  bool any_points = false;
  for (const fs::path& arg : request.runs) {
    const RunArgument a = parse_run_argument(arg.string());
    Series s = load_series(a.dir, request.x, request.y);
    if (s.x.empty())
      report.notes.push_back("run '" + a.dir.string() + "' has no rows with both " + request.x + " and " + request.y);
    any_points = any_points || !s.x.empty();
    if (a.label.empty()) {
      ++seen[s.name];
      entries.push_back(Entry{s.name, a.dir, {std::move(s)}, false});
      continue;
    }
    auto g = std::find_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.group && e.name == a.label; });
    if (g == entries.end()) g = entries.insert(entries.end(), Entry{a.label, a.label, {}, true});
    g->runs.push_back(std::move(s));
  }
  if (!any_points) throw UsageError("plot: no run has a row with both " + request.x + " and " + request.y);
  std::vector<Series> series;
  for (Entry& e : entries) {
    if (!e.group) {
      // Runs named alike (runs/a/seed1, runs/b/seed1) are labelled by path so the legend tells them apart.
      if (seen[e.name] > 1) e.runs.front().name = e.path.string();
      series.push_back(std::move(e.runs.front()));
    } else {
      const std::size_t n = e.runs.size();
      series.push_back(mean_series(e.runs, n == 1 ? e.name : e.name + " (mean of " + std::to_string(n) + ")"));
    }
  }

  PlotStyle style;
  style.title = request.title;
  style.x_label = request.x;
  style.y_label = request.y;
  if (report.svg.has_parent_path()) fs::create_directories(report.svg.parent_path());
  write_file_atomic(report.svg, render_svg(series, style));

  if (!converter) {
    report.notes.push_back("rsvg-convert is not on PATH; no PNG written (the SVG opens in any browser)");
    return report;
  }
  // Convert into a temporary and rename, so a failing converter leaves no half-written PNG.
  const fs::path tmp = temporary_path(png);
  const int status = run_program({converter->string(), "-f", "png", "-o", tmp.string(), report.svg.string()});
  if (status == 0 && fs::exists(tmp, ec)) {
    fs::rename(tmp, png);
    report.png = png;
  } else {
    fs::remove(tmp, ec);
    report.notes.push_back("rsvg-convert failed (status " + std::to_string(status) + "); no PNG written");
  }
  return report;
}

}  // namespace spd::cli
