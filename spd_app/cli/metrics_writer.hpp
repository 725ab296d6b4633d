#pragma once
// metrics.csv and metrics.jsonl of a run: the same rows in two formats, one row per write,
// flushed at once so a killed run keeps every row it wrote.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace spd::cli {

// Named values in column order, e.g. {{"step", 10000}, {"return", -3.5}}.
using MetricsRow = std::vector<std::pair<std::string, double>>;

class MetricsWriter {
 public:
  // Opens dir/metrics.csv and dir/metrics.jsonl, creating them when absent. Existing rows are
  // kept and the columns read back from the CSV header; a row torn by a crash (no final
  // newline, or present in only one of the two files) is dropped.
  explicit MetricsWriter(const std::filesystem::path& dir);

  // The first row ever written fixes the columns (its names, in its order). Later rows may
  // leave columns out (empty CSV cell, absent from the JSON object) but not add any: a name
  // outside the columns, a repeated name, or an empty name or one holding , " or a newline
  // throws std::invalid_argument. NaN and infinities are written as an empty cell / null.
  void write(const MetricsRow& row);
  // Data rows in the files (the header not counted).
  std::size_t rows() const { return rows_; }
  const std::vector<std::string>& columns() const { return columns_; }
  // Keeps the first data_rows rows of both files and drops the rest: on --resume, the rows
  // written after the checkpoint being resumed from. Throws std::invalid_argument when the
  // files hold fewer rows.
  void truncate(std::size_t data_rows);
  // Makes the rows written so far durable (fsync). Rows are flushed to the OS on every write,
  // which survives kill -9; call this before saving a checkpoint that records rows() so that
  // the rows also survive a power cut.
  void sync();

  const std::filesystem::path& csv_path() const { return csv_path_; }
  const std::filesystem::path& jsonl_path() const { return jsonl_path_; }

 private:
  void reopen();
  std::filesystem::path csv_path_, jsonl_path_;
  std::vector<std::string> columns_;
  std::size_t rows_ = 0;
  std::ofstream csv_, jsonl_;
};

}  // namespace spd::cli
