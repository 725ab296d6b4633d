#include "cli/progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace spd::cli {

namespace {

constexpr double kTtyInterval = 0.25;    // seconds between redraws on a terminal
constexpr double kPlainInterval = 30.0;  // longest silence in plain mode
constexpr int kBarWidth = 24;
constexpr const char* kClearToEnd = "\x1b[K";

int decile(long long step, long long total) {
  if (total <= 0) return 10;
  return static_cast<int>(std::clamp(10.0 * static_cast<double>(step) / static_cast<double>(total), 0.0, 10.0));
}

}  // namespace

std::string format_eta(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const auto total = static_cast<long long>(std::llround(seconds));
  const long long h = total / 3600, m = total / 60 % 60, s = total % 60;
  char text[48];
  if (h > 0)
    std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", h, m, s);
  else
    std::snprintf(text, sizeof text, "%lld:%02lld", m, s);
  return text;
}

double rate(long long steps, double seconds) {
  if (!(seconds > 0)) return 0.0;
  return static_cast<double>(steps) / seconds;
}

std::string format_rate(double v) {
  char text[32];
  if (!std::isfinite(v) || v < 0) return "?";
  if (v < 10) std::snprintf(text, sizeof text, "%.1f", v);
  else if (v < 999.5) std::snprintf(text, sizeof text, "%.0f", v);
  else if (v < 999500) std::snprintf(text, sizeof text, "%.1fk", v / 1e3);
  else std::snprintf(text, sizeof text, "%.2fM", v / 1e6);
  return text;
}

std::string format_progress_line(const ProgressState& s, bool with_bar) {
  const double fraction =
      s.total > 0 ? std::clamp(static_cast<double>(s.step) / static_cast<double>(s.total), 0.0, 1.0) : 1.0;
  std::string line = s.label;
  if (with_bar) {
    const int filled = static_cast<int>(fraction * kBarWidth);
    line += " [" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(kBarWidth - filled), '-') + "]";
  } else {
    line += ":";
  }
  char text[160];
  std::snprintf(text, sizeof text, " %5.1f%%  %lld/%lld steps  %s steps/s  ETA %s", 100.0 * fraction, s.step, s.total,
                s.steps_per_second > 0 ? format_rate(s.steps_per_second).c_str() : "--",
                format_eta(s.eta_seconds).c_str());
  line += text;
  if (s.recent_return) {
    std::snprintf(text, sizeof text, "  return %.2f", *s.recent_return);
    line += text;
  }
  return line;
}

Progress::Progress(long long total_steps, std::string label, std::ostream& out, bool is_tty, long long start_step,
                   Clock clock)
    : total_(total_steps),
      start_step_(start_step),
      label_(std::move(label)),
      out_(out),
      tty_(is_tty),
      clock_(std::move(clock)),
      step_(start_step) {
  if (!clock_)
    clock_ = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
  start_time_ = clock_();
  last_draw_ = start_time_;
  last_decile_ = decile(start_step, total_);
}

Progress::~Progress() {
  if (line_open_) out_ << '\n' << std::flush;
}

ProgressState Progress::state(double now) const {
  ProgressState s;
  s.label = label_;
  s.step = step_;
  s.total = total_;
  s.recent_return = recent_return_;
  s.steps_per_second = rate(step_ - start_step_, now - start_time_);
  if (s.steps_per_second > 0) s.eta_seconds = static_cast<double>(std::max(0LL, total_ - step_)) / s.steps_per_second;
  return s;
}

void Progress::draw(double now) {
  const std::string line = format_progress_line(state(now), tty_);
  if (tty_) {
    out_ << '\r' << line << kClearToEnd << std::flush;
    line_open_ = true;
  } else {
    out_ << line << '\n' << std::flush;
  }
  last_draw_ = now;
  last_drawn_step_ = step_;
}

void Progress::update(long long step, std::optional<double> recent_return) {
  if (finished_) return;
  step_ = step;
  if (recent_return) recent_return_ = recent_return;
  const double now = clock_();
  if (tty_) {
    if (now - last_draw_ >= kTtyInterval || !line_open_) draw(now);
    return;
  }
  const int d = decile(step, total_);
  if (d > last_decile_ || now - last_draw_ >= kPlainInterval) {
    last_decile_ = std::max(last_decile_, d);
    draw(now);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  const double now = clock_();
  if (tty_ || step_ != last_drawn_step_) draw(now);  // a plain line for 100% may be out already
  if (tty_) out_ << '\n' << std::flush;
  line_open_ = false;
  out_ << label_ << ": done, " << (step_ - start_step_) << " steps in " << format_eta(now - start_time_) << '\n'
       << std::flush;
}

void Progress::print_above(std::string_view line) {
  if (tty_ && line_open_) {
    out_ << '\r' << kClearToEnd << line << '\n';
    draw(clock_());
  } else {
    out_ << line << '\n' << std::flush;
  }
}

}  // namespace spd::cli
