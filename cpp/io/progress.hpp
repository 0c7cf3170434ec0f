#pragma once
// Progress of a run for the person watching it. On a terminal: one line rewritten in place
// (carriage return) about 4 times per second. Otherwise (a log file, a batch job): a plain line
// every ~10 s of wall time, so logs stay short. update() only reads the clock and compares, so it
// may be called every few thousand steps; it never allocates.
#include <chrono>
#include <cstdint>
#include <iostream>
#include <string>

#include "core/real.hpp"

namespace afloc::io {

/// How Progress prints.
enum class ProgressStyle {
  automatic,  ///< terminal if os is std::cerr / std::clog and stderr is a terminal (isatty), else log
  terminal,   ///< one line rewritten with '\r'
  log         ///< one full line per report
};

/// Progress line of a run from simulated time 0 (or the first update) to end_time_s.
class Progress {
 public:
  /// Prints to os, in the style detected from stderr.
  explicit Progress(Real end_time_s, std::ostream& os = std::cerr);
  /// Explicit style and interval between reports (0: report every update; for tests).
  Progress(Real end_time_s, std::ostream& os, ProgressStyle style, std::chrono::milliseconds interval);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// Ends a pending terminal line with a newline (if finish() was not called).
  ~Progress();

  /// Reports simulated time and steps done so far, if the interval since the last report has passed.
  void update(Real sim_time_s, std::uint64_t steps_done);
  /// Text appended to every later report after a comma (for example the share of bodies on
  /// fine steps of the multi-rate integrator); empty: nothing.
  void set_detail(std::string detail) { detail_ = std::move(detail); }
  /// Prints the final report (terminal: then a newline). Calling it again does nothing.
  void finish();

  /// True if printing as a terminal line.
  bool terminal() const { return terminal_; }

 private:
  using Clock = std::chrono::steady_clock;
  void report(Clock::time_point now, bool final);

  Real end_time_s_;
  std::ostream& os_;
  std::string detail_;
  bool terminal_;
  Clock::duration interval_;
  Clock::time_point start_, last_report_;
  Real first_sim_time_s_ = 0, sim_time_s_ = 0;
  std::uint64_t first_steps_ = 0, steps_ = 0;
  bool have_update_ = false, finished_ = false, line_open_ = false;
  int last_length_ = 0;  // characters of the previous terminal line, to blank what is left of it
};

}  // namespace afloc::io
