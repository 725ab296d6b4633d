#pragma once
// Text pieces every SVG figure of spd_app shares (learning curves, skill renders), so that the
// figures read alike: coordinates with two decimals, XML 1.0 escapes, one colour palette.
#include <cstddef>
#include <string>
#include <string_view>

namespace spd::cli {

// A coordinate or length: two decimals.
std::string svg_num(double v);
// Escapes & < > " ' and drops the control characters XML 1.0 forbids (tab is kept).
std::string xml_escape(std::string_view text);
// The k-th colour of the palette (matplotlib's tab10), repeating after ten.
const char* series_colour(std::size_t k);
// The opening of a standalone figure: the <svg> element (width x height pixels, the shared font)
// and a white background.
std::string svg_open(double width, double height);
// A legend entry at (x, baseline y): a disc in `colour` and its label; advances x past it.
std::string legend_swatch(double& x, double y, const std::string& colour, const std::string& label);
constexpr std::size_t kSeriesColours = 10;

}  // namespace spd::cli
