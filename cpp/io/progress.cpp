#include "io/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace afloc::io {

namespace {

bool is_stderr_terminal(const std::ostream& os) {
  return (&os == &std::cerr || &os == &std::clog) && ::isatty(STDERR_FILENO) == 1;
}

// "2h05m", "3m07s", "42s": wall-clock spans in the units a person reads.
void format_span(char* buffer, std::size_t size, double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) {
    std::snprintf(buffer, size, "?");
    return;
  }
  const auto s = static_cast<long long>(seconds + 0.5);
  if (s >= 3600)
    std::snprintf(buffer, size, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60)
    std::snprintf(buffer, size, "%lldm%02llds", s / 60, s % 60);
  else
    std::snprintf(buffer, size, "%llds", s);
}

}  // namespace

Progress::Progress(Real end_time_s, std::ostream& os)
    : Progress(end_time_s, os, ProgressStyle::automatic,
               std::chrono::milliseconds(is_stderr_terminal(os) ? 250 : 10000)) {}

Progress::Progress(Real end_time_s, std::ostream& os, ProgressStyle style, std::chrono::milliseconds interval)
    : end_time_s_(end_time_s),
      os_(os),
      terminal_(style == ProgressStyle::terminal || (style == ProgressStyle::automatic && is_stderr_terminal(os))),
      interval_(interval),
      start_(Clock::now()),
      last_report_(start_) {}

Progress::~Progress() {
  if (line_open_) os_ << '\n' << std::flush;
}

void Progress::update(Real sim_time_s, std::uint64_t steps_done) {
  if (!have_update_) {
    // Rates and time left count from the first update: a restarted run does not start at 0.
    have_update_ = true;
    first_sim_time_s_ = sim_time_s;
    first_steps_ = steps_done;
    start_ = Clock::now();
    last_report_ = start_;
  }
  sim_time_s_ = sim_time_s;
  steps_ = steps_done;
  const Clock::time_point now = Clock::now();
  if (now - last_report_ >= interval_) report(now, false);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  report(Clock::now(), true);
  if (terminal_) {
    os_ << '\n' << std::flush;
    line_open_ = false;
  }
}

void Progress::report(Clock::time_point now, bool final) {
  last_report_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done_sim = sim_time_s_ - first_sim_time_s_;
  const double percent = end_time_s_ > 0 ? 100.0 * std::clamp(sim_time_s_ / end_time_s_, 0.0, 1.0) : 100.0;
  const double steps_per_s = elapsed > 0 ? static_cast<double>(steps_ - first_steps_) / elapsed : 0.0;
  // Time left at the mean pace since the first update (simulated seconds per wall second).
  const double left = (done_sim > 0 && elapsed > 0) ? (end_time_s_ - sim_time_s_) * elapsed / done_sim : -1.0;

  char elapsed_text[32], left_text[32], line[384];
  format_span(elapsed_text, sizeof elapsed_text, elapsed);
  if (final)
    std::snprintf(left_text, sizeof left_text, "finished");
  else
    format_span(left_text, sizeof left_text, left);  // left < 0 (no pace yet) prints "?"
  int length = std::snprintf(line, sizeof line, "t = %.4g s of %.4g s (%5.1f%%), %.3g steps/s, elapsed %s, %s%s%s%.120s",
                             sim_time_s_, end_time_s_, percent, steps_per_s, elapsed_text, left_text,
                             final ? "" : " left", detail_.empty() ? "" : ", ", detail_.c_str());
  length = std::clamp(length, 0, static_cast<int>(sizeof line) - 1);
  if (terminal_) {
    // '\r' returns to the line start; blanks clear the tail of a longer previous line.
    os_ << '\r';
    os_.write(line, length);
    for (int i = length; i < last_length_; ++i) os_.put(' ');
    last_length_ = length;
    line_open_ = true;
  } else {
    os_ << "[progress] ";
    os_.write(line, length);
    os_ << '\n';
  }
  os_.flush();
}

}  // namespace afloc::io
