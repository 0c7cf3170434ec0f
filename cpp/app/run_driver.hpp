#pragma once
// The `run` command: a scene advanced to its end time with the outputs of the run folder
// (docs/architecture.md), a progress line, and a clean stop on SIGINT / SIGTERM.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "io/case_schema.hpp"

namespace afloc::app {

/// Exit codes of the command line (README.md, docs/architecture.md).
namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int bad_input = 1;  ///< bad case file, option or checkpoint: refused before the run starts
inline constexpr int stopped = 2;    ///< stopped by SIGINT / SIGTERM, checkpoint written
inline constexpr int numerical = 3;  ///< numerical failure (non-finite state, divergence, solver failure)
inline constexpr int internal = 4;   ///< internal error (a bug, out of memory)
inline constexpr int io = 5;         ///< a file could not be read or written (disk full, permissions)
}  // namespace exit_code

/// Most output times of one kind a case may ask for (docs/case_files.md): time-series rows, and
/// snapshot, PSD and checkpoint writes.
inline constexpr Real kMaxTimeSeriesRows = 1e6;
inline constexpr Real kMaxSnapshotWrites = 1e4;

struct RunOptions {
  std::optional<std::string> output_directory;  ///< overrides &output directory
  std::optional<Real> end_time_s;               ///< overrides &run end_time_s
  std::vector<std::string> command_line;        ///< recorded in the manifest
  bool quiet = false;                           ///< no progress line (tests)
  /// Resume this run folder from its checkpoint (the case is the folder's case_resolved.nml).
  std::optional<std::string> restart_folder;
  /// Start a new run folder of this case from the state in that run folder's checkpoint (run
  /// CASE --from RUN: a branch; the case may differ from the one that wrote the checkpoint,
  /// and the differences are logged). Not with restart_folder.
  std::optional<std::string> branch_from;
  /// Stop (as if signalled: checkpoint, status 2) once the simulated time reaches this (tests).
  std::optional<Real> stop_at_s;
  /// Where failure diagnoses go (null: std::cerr).
  std::ostream* diagnostics = nullptr;
  /// Overrides &run threads (run --threads N; 0: every core).
  std::optional<int> threads;
};

/// Checks what the run asks for beyond the case schema, before anything is written: the end
/// time (finite), output intervals not shorter than the particle time step, at most
/// kMaxTimeSeriesRows rows and kMaxSnapshotWrites snapshots, PSDs and checkpoints, a progress
/// interval within std::chrono's reach. io::CaseError naming the key at fault, InputError for
/// the end time of the command line.
void check_run_request(const io::Case& c, Real end_time_s);

/// Runs a checked case. Input errors (InputError, io::CaseError) are thrown before the run
/// starts; once it has started every failure is handled here: the diagnosis goes to
/// options.diagnostics, the manifest records it, and the exit code is returned: exit_code::ok,
/// stopped, numerical, io (a checkpoint is written first, the state being sound) or internal.
int run_case(const io::Case& c, const RunOptions& options, std::ostream& log);

/// The run folder of the last run_case call in this process (for tests and messages).
const std::string& last_run_folder();

}  // namespace afloc::app
