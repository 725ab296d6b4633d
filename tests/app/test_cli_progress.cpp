// The progress display: formatting helpers, the terminal redraw throttle and the plain-line
// schedule, driven by a fake clock.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "cli/progress.hpp"

using namespace spd::cli;

namespace {

std::size_t count(const std::string& text, char c) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), c)); }

}  // namespace

TEST_CASE("cli: progress formatting helpers") {
  CHECK(format_eta(0) == "0:00");
  CHECK(format_eta(7.4) == "0:07");
  CHECK(format_eta(245) == "4:05");
  CHECK(format_eta(3599.6) == "1:00:00");
  CHECK(format_eta(3723) == "1:02:03");
  CHECK(format_eta(100 * 3600.0) == "100:00:00");
  CHECK(format_eta(-1) == "--:--");
  CHECK(format_eta(std::numeric_limits<double>::infinity()) == "--:--");
  CHECK(format_eta(std::nan("")) == "--:--");

  CHECK(rate(100, 4) == 25.0);
  CHECK(rate(100, 0) == 0.0);
  CHECK(rate(100, -1) == 0.0);

  CHECK(format_rate(8.53) == "8.5");
  CHECK(format_rate(950) == "950");
  CHECK(format_rate(999.4) == "999");
  CHECK(format_rate(999.6) == "1.0k");
  CHECK(format_rate(12345) == "12.3k");
  CHECK(format_rate(1.25e6) == "1.25M");
  CHECK(format_rate(-1) == "?");

  ProgressState s;
  s.label = "train";
  s.step = 100;
  s.total = 200;
  s.steps_per_second = 10;
  s.eta_seconds = 10;
  s.recent_return = -1.5;
  CHECK(format_progress_line(s, true) ==
        "train [############------------]  50.0%  100/200 steps  10 steps/s  ETA 0:10  return -1.50");
  CHECK(format_progress_line(s, false) == "train:  50.0%  100/200 steps  10 steps/s  ETA 0:10  return -1.50");
  s.steps_per_second = 0;
  s.eta_seconds = -1;
  s.recent_return.reset();
  s.step = 250;  // past the end: the bar and percentage stay full
  CHECK(format_progress_line(s, true) == "train [########################] 100.0%  250/200 steps  -- steps/s  ETA --:--");
}

TEST_CASE("cli: progress on a terminal redraws in place about 4 times a second") {
  std::ostringstream out;
  double now = 0;
  {
    Progress p(1000, "train", out, true, 0, [&] { return now; });
    p.update(10, 1.0);  // first update draws at once
    CHECK(count(out.str(), '\r') == 1);
    for (int i = 1; i <= 20; ++i) {  // 20 updates within 0.2 s: no redraw
      now += 0.01;
      p.update(10 + i);
    }
    CHECK(count(out.str(), '\r') == 1);
    now = 0.3;
    p.update(300);
    CHECK(count(out.str(), '\r') == 2);
    CHECK(count(out.str(), '\n') == 0);
    // 300 steps in 0.3 s: 1000 steps/s, 0.7 s left; the return shown is the last one given.
    const std::string last = out.str().substr(out.str().rfind('\r') + 1);
    CHECK(last == "train [#######-----------------]  30.0%  300/1000 steps  1.0k steps/s  ETA 0:01  return 1.00\x1b[K");

    p.print_above("a log line");
    CHECK(out.str().find("\r\x1b[Ka log line\n\rtrain [") != std::string::npos);  // the bar comes back under it

    now = 1.0;
    p.update(1000, 2.0);
    p.finish();
    p.finish();  // once only
    p.update(1000);
  }
  const std::string text = out.str();
  const std::string summary = "\x1b[K\ntrain: done, 1000 steps in 0:01\n";
  CHECK(text.substr(text.size() - summary.size()) == summary);
  CHECK(count(text, '\n') == 3);  // the log line, the end of the bar, the summary
}

TEST_CASE("cli: progress elsewhere prints a plain line per 10% or per 30 s") {
  std::ostringstream out;
  double now = 0;
  Progress p(100, "train", out, false, 0, [&] { return now; });
  for (int step = 1; step <= 100; ++step) {
    now += 0.01;
    p.update(step);
  }
  CHECK(count(out.str(), '\r') == 0);
  CHECK(count(out.str(), '\n') == 10);  // at 10%, 20%, ..., 100%
  CHECK(out.str().find("train:  10.0%  10/100 steps") == 0);
  p.finish();  // 100% is out already: only the summary follows
  CHECK(count(out.str(), '\n') == 11);
  CHECK(out.str().substr(out.str().rfind("train:")) == "train: done, 100 steps in 0:01\n");

  std::ostringstream slow;
  now = 0;
  Progress q(1000, "train", slow, false, 0, [&] { return now; });
  q.update(1);
  CHECK(slow.str().empty());
  now = 31;
  q.update(2);  // same decile, but 30 s of silence
  CHECK(count(slow.str(), '\n') == 1);
  now = 40;
  q.update(3);
  CHECK(count(slow.str(), '\n') == 1);
  q.finish();  // the last state (step 3) was not shown yet
  CHECK(count(slow.str(), '\n') == 3);
  CHECK(slow.str().find("train:   0.3%  3/1000 steps") != std::string::npos);
  CHECK(slow.str().substr(slow.str().rfind("train:")) == "train: done, 3 steps in 0:40\n");
}

TEST_CASE("cli: progress of a resumed run counts only this process's steps") {
  std::ostringstream out;
  double now = 0;
  Progress p(1000, "train", out, false, 500, [&] { return now; });
  now = 10;
  p.update(550);  // still in the 50% decile of where it started: no line
  CHECK(out.str().empty());
  now = 20;
  p.update(600);
  // 100 steps in 20 s = 5 steps/s; 400 left: 80 s.
  CHECK(out.str() == "train:  60.0%  600/1000 steps  5.0 steps/s  ETA 1:20\n");
}
