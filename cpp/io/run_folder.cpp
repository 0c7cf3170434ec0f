#include "io/run_folder.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/build_info.hpp"
#include "io/json.hpp"
#include "io/number_format.hpp"

namespace afloc::io {

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof buffer - 1) != 0 || buffer[0] == '\0') return "unknown";
  return buffer;
}

namespace {

std::string timestamp_for_folder(std::chrono::system_clock::time_point t) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(t);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", &utc);
  return buffer;
}

// True if made, false if it exists already; IoError otherwise.
bool make_folder(const std::string& path) {
  if (::mkdir(path.c_str(), 0777) == 0) return true;
  if (errno == EEXIST) return false;
  throw afloc::IoError("cannot create run folder '" + path + "': " + std::strerror(errno));
}

}  // namespace

RunFolder RunFolder::create(const std::string& base_dir, const std::string& case_name) {
  if (case_name.empty() || case_name.find('/') != std::string::npos || case_name[0] == '.')
    throw afloc::InputError("invalid case name for a run folder: '" + case_name + "'");
  std::error_code ec;
  std::filesystem::create_directories(base_dir, ec);
  if (ec) throw afloc::IoError("cannot create output folder '" + base_dir + "': " + ec.message());

  const std::string stem =
      (base_dir.empty() ? std::string() : base_dir + "/") + case_name + "-" +
      timestamp_for_folder(std::chrono::system_clock::now());
  std::string path = stem;
  for (int n = 1; !make_folder(path); ++n) {
    if (n > 10000) throw afloc::InputError("cannot find a free run folder name for '" + stem + "'");
    path = stem + "-" + std::to_string(n);
  }
  for (const char* sub : {"particles", "psd", "fluid"})
    if (!make_folder(path + "/" + sub))
      throw afloc::InputError("run folder '" + path + "' already has '" + sub + "'");
  return RunFolder(path);
}

RunFolder RunFolder::resume(const std::string& path) {
  if (!std::filesystem::is_regular_file(path + "/case_resolved.nml"))
    throw afloc::InputError("'" + path + "' is not a run folder (no case_resolved.nml)");
  remove_stale_temporaries(path);  // of a writer killed mid-write (SIGKILL during a checkpoint)
  return RunFolder(path);
}

void RunFolder::write_manifest_start(const std::string& resolved_case_text,
                                     const std::vector<std::string>& command_line) {
  resolved_case_ = resolved_case_text;
  command_line_ = command_line;
  start_time_ = std::chrono::system_clock::now();
  start_clock_ = std::chrono::steady_clock::now();
  started_ = true;
  write_file_atomic(path_ + "/case_resolved.nml", resolved_case_text);
  write_manifest("running", false);
}

void RunFolder::write_manifest_end(const std::string& status) {
  end_time_ = std::chrono::system_clock::now();
  end_clock_ = std::chrono::steady_clock::now();
  if (!started_) {
    start_time_ = end_time_;
    start_clock_ = end_clock_;
    started_ = true;
  }
  write_manifest(status, true);
}

void RunFolder::write_manifest(const std::string& status, bool ended) const {
  const BuildInfo& b = build_info();
  std::string command = "[";
  for (std::size_t i = 0; i < command_line_.size(); ++i) command += (i ? ", " : "") + json_string(command_line_[i]);
  command += "]";
  const std::chrono::duration<double> wall = end_clock_ - start_clock_;

  std::string j = "{\n";
  auto field = [&](const char* name, const std::string& json_value, bool last = false) {
    j += "  \"" + std::string(name) + "\": " + json_value + (last ? "\n" : ",\n");
  };
  field("project", json_string(b.project));
  field("version", json_string(b.version));
  field("git_commit", json_string(b.git_commit));
  field("compiler", "{\"id\": " + json_string(b.compiler_id) + ", \"version\": " + json_string(b.compiler_version) + "}");
  field("cxx_standard", json_string(b.cxx_standard));
  field("build_type", json_string(b.build_type));
  field("dependencies", "{\"eigen\": " + json_string(b.eigen_version) + ", \"sundials\": " +
                            json_string(b.sundials_version) + ", \"gfortran\": " +
                            json_string(b.fortran_compiler_version) + "}");
  field("host", json_string(host_name()));
  field("command_line", command);
  if (threads_ > 0) field("threads", std::to_string(threads_));
  field("start_time", json_string(iso8601_utc(start_time_)));
  field("end_time", ended ? json_string(iso8601_utc(end_time_)) : "null");
  field("wall_time_s", ended ? format_real(wall.count()) : "null");
  field("status", json_string(status));
  if (ended && has_end_details_) {
    field("end_reason", json_string(end_reason_));
    field("simulated_end_time_s", format_real(simulated_end_time_s_));
  }
  field("case_resolved", json_string(resolved_case_), true);
  j += "}\n";
  write_file_atomic(path_ + "/manifest.json", j);
}

}  // namespace afloc::io
