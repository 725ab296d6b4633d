#include "envs/actions_csv.hpp"

#include <algorithm>
#include <charconv>

namespace spd::envs {

namespace {

std::string_view trim(std::string_view s, std::string_view blanks) {
  const auto first = s.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(blanks) - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line, std::string_view blanks) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                             : comma - start),
                          blanks));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool is_name(std::string_view field) {
  if (field.empty()) return false;
  const char c = field.front();
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

}  // namespace

ActionsCsv parse_actions_csv(std::string_view text, std::size_t agents, int num_actions,
                             std::string_view blanks) {
  ActionsCsv out;
  ActionsCsvError& e = out.error;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool first_content_line = true;
  while (pos <= text.size()) {
    const auto nl = text.find('\n', pos);
    const std::string_view raw =
        text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string_view line = trim(raw, blanks);
    if (line.empty()) continue;
    const auto fields = split_fields(line, blanks);
    e.line = line_no;
    e.fields = fields.size();
    const bool header = first_content_line && std::all_of(fields.begin(), fields.end(), is_name);
    first_content_line = false;
    if (header) {
      if (fields.size() != agents) {
        e.problem = ActionsCsvProblem::HeaderWidth;
        return out;
      }
      continue;
    }
    e.step = out.rows.size() + 1;
    if (fields.size() != agents) {
      e.problem = ActionsCsvProblem::RowWidth;
      return out;
    }
    std::vector<int> row(agents);
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const std::string_view f = fields[k];
      e.column = k;
      int v = 0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || end != f.data() + f.size()) {
        e.problem = ActionsCsvProblem::NotInteger;
        e.field = f;
        return out;
      }
      if (v < 0 || v >= num_actions) {
        e.problem = ActionsCsvProblem::OutOfRange;
        e.value = v;
        return out;
      }
      row[k] = v;
    }
    out.rows.push_back(std::move(row));
  }
  e = {};
  return out;
}

}  // namespace spd::envs
