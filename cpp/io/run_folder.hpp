#pragma once
// The run folder of docs/architecture.md ("Run folder contract"): a fresh, uniquely named folder
// per run with particles/, psd/ and fluid/, a manifest.json saying what ran, on what, built from
// which code, when and how it ended, and case_resolved.nml to re-run it.
#include <chrono>
#include <string>
#include <vector>

namespace afloc::io {

/// One run's output folder.
class RunFolder {
 public:
  /// Makes base_dir/<case_name>-<YYYYmmdd-HHMMSS> (UTC), or with -1, -2, ... appended if that
  /// exists: an existing folder is never reused or overwritten (mkdir is atomic, so two runs
  /// started in the same second get different folders). base_dir is created if missing.
  /// case_name must be non-empty without '/' (InputError); IoError if a folder cannot be made.
  static RunFolder create(const std::string& base_dir, const std::string& case_name);

  /// An existing run folder that a restarted run continues (InputError if it is not one); the
  /// temporaries a killed writer left in it are removed.
  static RunFolder resume(const std::string& path);
  /// The run folder, e.g. "runs/shear_a-20261213-094105".
  const std::string& path() const { return path_; }

  /// Writes case_resolved.nml and manifest.json with status "running" and the start time now.
  void write_manifest_start(const std::string& resolved_case_text, const std::vector<std::string>& command_line);
  /// Rewrites manifest.json with the end time, wall time and status
  /// ("completed", "interrupted", "failed: ..."). Without a prior start it records start = end.
  void write_manifest_end(const std::string& status);
  /// Threads the run uses (recorded in the manifest as "threads" when set).
  void set_threads(int n) { threads_ = n; }
  /// Why the run ended and at which simulated time: written as "end_reason" and
  /// "simulated_end_time_s" by write_manifest_end (omitted when never set).
  void set_end_details(const std::string& reason, double simulated_time_s) {
    end_reason_ = reason;
    simulated_end_time_s_ = simulated_time_s;
    has_end_details_ = true;
  }

 private:
  explicit RunFolder(std::string path) : path_(std::move(path)) {}
  void write_manifest(const std::string& status, bool ended) const;

  std::string path_;
  std::string resolved_case_;
  std::vector<std::string> command_line_;
  int threads_ = 0;
  std::chrono::system_clock::time_point start_time_, end_time_;
  std::chrono::steady_clock::time_point start_clock_, end_clock_;  // wall time immune to clock changes
  bool started_ = false;
  std::string end_reason_;
  double simulated_end_time_s_ = 0;
  bool has_end_details_ = false;
};

/// This machine's host name ("unknown" if it cannot be read).
std::string host_name();

}  // namespace afloc::io
