#include "cli/metrics_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "cli/atomic_file.hpp"
#include "cli/text_format.hpp"

namespace spd::cli {

namespace {

// Complete lines only: a last line without its newline was torn by a crash.
std::vector<std::string_view> complete_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  for (std::size_t nl = text.find('\n'); nl != std::string_view::npos; nl = text.find('\n', start)) {
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

std::string existing(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec) ? read_file(path) : std::string();
}

std::vector<std::string> split_header(std::string_view line) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    names.emplace_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return names;
}

// The first `keep` lines of text, each with its newline.
std::string first_lines(std::string_view text, std::size_t keep) {
  std::size_t end = 0;
  for (std::size_t i = 0; i < keep; ++i) end = text.find('\n', end) + 1;
  return std::string(text.substr(0, end));
}

}  // namespace

MetricsWriter::MetricsWriter(const std::filesystem::path& dir)
    : csv_path_(dir / "metrics.csv"), jsonl_path_(dir / "metrics.jsonl") {
  const std::string csv = existing(csv_path_);
  const std::string jsonl = existing(jsonl_path_);
  const auto csv_lines = complete_lines(csv);
  const auto jsonl_lines = complete_lines(jsonl);
  std::size_t csv_rows = 0;
  if (!csv_lines.empty()) {
    columns_ = split_header(csv_lines.front());
    csv_rows = csv_lines.size() - 1;
  }
  // The two files are written one after the other, so a crash can leave one a row ahead; the
  // rows both hold are the ones that were written completely.
  rows_ = std::min(csv_rows, jsonl_lines.size());
  const std::size_t header = columns_.empty() ? 0 : 1;
  if (csv.size() != first_lines(csv, rows_ + header).size() || csv_lines.size() != rows_ + header)
    write_file_atomic(csv_path_, first_lines(csv, rows_ + header));
  if (jsonl_lines.size() != rows_ || jsonl.size() != first_lines(jsonl, rows_).size())
    write_file_atomic(jsonl_path_, first_lines(jsonl, rows_));
  reopen();
}

void MetricsWriter::reopen() {
  csv_.close();
  jsonl_.close();
  csv_.clear();
  jsonl_.clear();
  csv_.open(csv_path_, std::ios::app | std::ios::binary);
  jsonl_.open(jsonl_path_, std::ios::app | std::ios::binary);
  if (!csv_) throw std::runtime_error("cannot open '" + csv_path_.string() + "' for appending");
  if (!jsonl_) throw std::runtime_error("cannot open '" + jsonl_path_.string() + "' for appending");
}

void MetricsWriter::write(const MetricsRow& row) {
  for (const auto& [name, value] : row) {
    if (name.empty() || name.find_first_of(",\"\n\r") != std::string::npos)
      throw std::invalid_argument("metrics: invalid column name '" + name + "' (empty, or holds , \" or a newline)");
  }
  const bool first = columns_.empty();
  std::vector<std::string> columns = columns_;
  if (first)
    for (const auto& entry : row) columns.push_back(entry.first);
  std::vector<std::optional<double>> cells(columns.size());
  for (const auto& [name, value] : row) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) {
      std::string list;
      for (const auto& c : columns_) list += (list.empty() ? "" : ", ") + c;
      throw std::invalid_argument("metrics: column '" + name + "' is not among the columns fixed by the first row (" +
                                  list + ")");
    }
    auto& cell = cells[static_cast<std::size_t>(it - columns.begin())];
    if (cell)
      throw std::invalid_argument("metrics: column '" + name + "' appears twice in one row");
    cell = value;
  }
  std::string csv_line, json_line = "{";
  if (first) {
    for (std::size_t i = 0; i < columns.size(); ++i) csv_line += (i ? "," : "") + columns[i];
    csv_line += '\n';
  }
  bool any = false;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) csv_line += ',';
    if (!cells[i]) continue;
    const double v = *cells[i];
    if (std::isfinite(v)) csv_line += format_double(v);
    if (any) json_line += ',';
    json_line += json_quote(columns[i]);
    json_line += ':';
    json_line += std::isfinite(v) ? format_double(v) : std::string("null");
    any = true;
  }
  csv_line += '\n';
  json_line += "}\n";
  csv_ << csv_line << std::flush;
  jsonl_ << json_line << std::flush;
  if (!csv_ || !jsonl_) throw std::runtime_error("cannot write metrics to '" + csv_path_.parent_path().string() + "'");
  columns_ = std::move(columns);
  ++rows_;
}

void MetricsWriter::sync() {
  csv_.flush();
  jsonl_.flush();
  for (const auto& path : {csv_path_, jsonl_path_}) {
    // fsync through any descriptor of the file flushes its data; the ofstream exposes none.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int error = errno;
      if (fd >= 0) ::close(fd);
      throw std::runtime_error("cannot fsync '" + path.string() + "': " + std::strerror(error));
    }
    ::close(fd);
  }
}

void MetricsWriter::truncate(std::size_t data_rows) {
  if (data_rows > rows_)
    throw std::invalid_argument("metrics: cannot keep " + std::to_string(data_rows) + " rows, the files hold only " +
                                std::to_string(rows_));
  if (data_rows == rows_) return;
  csv_.close();
  jsonl_.close();
  const std::size_t header = columns_.empty() ? 0 : 1;
  write_file_atomic(csv_path_, first_lines(read_file(csv_path_), data_rows + header));
  write_file_atomic(jsonl_path_, first_lines(read_file(jsonl_path_), data_rows));
  rows_ = data_rows;
  reopen();
}

}  // namespace spd::cli
