#pragma once
// The `run` command: a scene advanced to its end time with the outputs of the run folder
// (docs/architecture.md), a progress line, and a clean stop on SIGINT / SIGTERM.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "io/case_schema.hpp"

namespace afloc::app {

struct RunOptions {
  std::optional<std::string> output_directory;  ///< overrides &output directory
  std::optional<Real> end_time_s;               ///< overrides &run end_time_s
  std::vector<std::string> command_line;        ///< recorded in the manifest
  bool quiet = false;                           ///< no progress line (tests)
  /// Resume this run folder from its checkpoint (the case is the folder's case_resolved.nml).
  std::optional<std::string> restart_folder;
  /// Stop (as if signalled: checkpoint, status 2) once the simulated time reaches this (tests).
  std::optional<Real> stop_at_s;
};

/// Runs a checked case. Returns 0 when completed, 2 when stopped by a signal, 3 on a numerical
/// failure (the diagnosis is printed and recorded in the manifest; what was written stays).
int run_case(const io::Case& c, const RunOptions& options, std::ostream& log);

/// The run folder of the last run_case call in this process (for tests and messages).
const std::string& last_run_folder();

}  // namespace afloc::app
