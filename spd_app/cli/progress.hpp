#pragma once
// The training progress display. On a terminal: one line redrawn in place (about 4 times a
// second) with a bar, steps/total, steps/s, ETA and the recent return. Elsewhere (a log file,
// a pipe): a plain line at every further 10% of the run or every 30 s, whichever comes first.
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace spd::cli {

// "0:07", "4:05", "1:02:03"; "--:--" when unknown (negative, NaN or infinite).
std::string format_eta(double seconds);
// Steps per second; 0 when no time has passed.
double rate(long long steps, double seconds);
// "8.5", "950", "12.3k", "1.25M" (steps per second, without the unit).
std::string format_rate(double per_second);

struct ProgressState {
  std::string label;
  long long step = 0, total = 0;
  double steps_per_second = 0.0;  // 0 when not known yet
  double eta_seconds = -1.0;      // negative when not known yet
  std::optional<double> recent_return;
};
// One status line; with_bar adds the [####----] bar of the terminal form.
std::string format_progress_line(const ProgressState& state, bool with_bar);

class Progress {
 public:
  using Clock = std::function<double()>;  // monotonic seconds; the default is steady_clock

  // start_step: where this process starts (a resumed run's checkpoint), so steps/s and the
  // ETA count only the steps done here.
  Progress(long long total_steps, std::string label, std::ostream& out, bool is_tty, long long start_step = 0,
           Clock clock = {});
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();  // ends an open terminal line, so an exception's message starts on its own line

  // Cheap to call every step: output is throttled.
  void update(long long step, std::optional<double> recent_return = std::nullopt);
  // Prints the final state once; later calls and updates do nothing.
  void finish();
  // A line (e.g. a log message) printed without tearing the terminal's progress line.
  void print_above(std::string_view line);

 private:
  ProgressState state(double now) const;
  void draw(double now);

  long long total_, start_step_;
  std::string label_;
  std::ostream& out_;
  bool tty_;
  Clock clock_;
  double start_time_ = 0.0, last_draw_ = -1.0;
  long long step_ = 0, last_drawn_step_ = -1;
  std::optional<double> recent_return_;
  int last_decile_ = 0;
  bool line_open_ = false, finished_ = false;
};

}  // namespace spd::cli
