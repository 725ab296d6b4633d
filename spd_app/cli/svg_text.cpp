#include "cli/svg_text.hpp"

#include <cstdio>

namespace spd::cli {

std::string svg_num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t') out += c;
    }
  }
  return out;
}

const char* series_colour(std::size_t k) {
  static const char* const colours[kSeriesColours] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                      "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return colours[k % kSeriesColours];
}

std::string svg_open(double width, double height) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         svg_num(width) + "\" height=\"" + svg_num(height) + "\" viewBox=\"0 0 " + svg_num(width) + " " + svg_num(height) +
         "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"12\">\n<rect x=\"0\" y=\"0\" width=\"" +
         svg_num(width) + "\" height=\"" + svg_num(height) + "\" fill=\"white\"/>\n";
}

std::string legend_swatch(double& x, double y, const std::string& colour, const std::string& label) {
  std::string s = "<circle cx=\"" + svg_num(x + 6) + "\" cy=\"" + svg_num(y - 4) + "\" r=\"5\" fill=\"" + colour + "\"/>\n";
  s += "<text x=\"" + svg_num(x + 15) + "\" y=\"" + svg_num(y) + "\" font-size=\"11\">" + xml_escape(label) + "</text>\n";
  x += 24 + 6.5 * static_cast<double>(label.size());
  return s;
}

}  // namespace spd::cli
