#include "cli/logger.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <stdexcept>

namespace spd::cli {

std::string local_timestamp() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto millis =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm local{};
  localtime_r(&seconds, &local);
  char text[40];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &local);
  std::snprintf(text + n, sizeof text - n, ".%03d", static_cast<int>(millis));
  return text;
}

Logger::Logger(const std::filesystem::path& file, bool echo_stderr) : path_(file), out_(file, std::ios::app) {
  if (!out_) throw std::runtime_error("cannot open log file '" + file.string() + "' for appending");
  set_echo_stderr(echo_stderr);
}

void Logger::log(std::string_view message) {
  const std::string line = local_timestamp() + "  " + std::string(message);
  std::lock_guard lock(mutex_);
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write log file '" + path_.string() + "' (disk full?)");
  if (echo_) echo_(line);
}

void Logger::set_echo_stderr(bool on) {
  std::lock_guard lock(mutex_);
  if (on)
    echo_ = [](std::string_view line) { std::cerr << line << '\n' << std::flush; };
  else
    echo_ = nullptr;
}

void Logger::set_echo(std::function<void(std::string_view line)> echo) {
  std::lock_guard lock(mutex_);
  echo_ = std::move(echo);
}

}  // namespace spd::cli
