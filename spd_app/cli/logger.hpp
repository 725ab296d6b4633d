#pragma once
// The run's log.txt: timestamped lines, appended (a resumed run continues the same file),
// flushed per line so that a killed run keeps everything it logged.
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

namespace spd::cli {

class Logger {
 public:
  // Throws std::runtime_error when the file cannot be opened for appending.
  explicit Logger(const std::filesystem::path& file, bool echo_stderr = false);

  // Writes "YYYY-MM-DD HH:MM:SS.mmm  message" to the file and, when echoing, the same line
  // (without the newline) to the echo. Safe to call from several threads.
  void log(std::string_view message);
  // Echo to std::cerr (true) or not at all (false).
  void set_echo_stderr(bool on);
  // Echo through a function instead, e.g. Progress::print_above, so log lines and a progress
  // bar share the terminal without tearing each other.
  void set_echo(std::function<void(std::string_view line)> echo);
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  std::function<void(std::string_view)> echo_;
  std::mutex mutex_;
};

// "YYYY-MM-DD HH:MM:SS.mmm" in local time.
std::string local_timestamp();

}  // namespace spd::cli
