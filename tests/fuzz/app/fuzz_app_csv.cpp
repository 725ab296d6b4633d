// Fuzz target: the metrics / plot CSV reader (cli/plot.hpp, parse_csv). Either
// spd::cli::UsageError naming the ragged line, or a table whose every row has the header's
// number of cells; the curves of `spd_app plot` are then drawn from its first two columns
// (render_svg must take whatever values the table holds: NaN, inf, huge, equal).
#include <cmath>
#include <string>

#include "cli/errors.hpp"
#include "cli/plot.hpp"
#include "fuzz_app_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  spd::cli::CsvTable t;
  try {
    t = spd::cli::parse_csv(text, "metrics.csv");
  } catch (const spd::cli::UsageError&) {
    return 0;
  }
  for (const auto& row : t.rows) spd_fuzz::require(row.size() == t.columns.size(), "a row's size differs from the header's");
  if (t.columns.size() >= 2) {
    spd::cli::Series s;
    s.name = t.columns[1];
    for (const auto& row : t.rows)
      if (std::isfinite(row[0]) && std::isfinite(row[1])) {  // as load_series keeps them
        s.x.push_back(row[0]);
        s.y.push_back(row[1]);
      }
    spd::cli::PlotStyle style;
    style.title = "fuzz";
    const std::string svg = spd::cli::render_svg({s}, style);
    spd_fuzz::require(svg.rfind("<svg", 0) == 0 || svg.rfind("<?xml", 0) == 0, "render_svg did not write an SVG");
  }
  return 0;
}
