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
constexpr std::size_t kSeriesColours = 10;

}  // namespace spd::cli
