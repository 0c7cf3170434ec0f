#include "ensemble/member_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"

extern char** environ;

namespace afloc::ensemble {

std::string MemberOutcome::status() const {
  if (signal == 0 && exit_status == 0) return "completed";
  if (signal == 0 && exit_status == 2) return "interrupted";
  if (signal == SIGTERM && stop_forwarded) return "interrupted";
  return "failed";
}

std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("cannot find this executable (/proc/self/exe): " + ec.message());
  return p.string();
}

pid_t start_member(const std::string& executable, const MemberCommand& command) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, command.log_file.c_str(),
                                   O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> storage;
  storage.push_back(executable);
  storage.insert(storage.end(), command.args.begin(), command.args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, executable.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw InputError("cannot start member " + std::to_string(command.member) + " (" + executable +
                     "): " + std::strerror(rc));
  return pid;
}

MemberOutcome outcome_from_wait_status(int member, int wait_status, double wall_time_s) {
  MemberOutcome o;
  o.member = member;
  o.wall_time_s = wall_time_s;
  if (WIFEXITED(wait_status)) o.exit_status = WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) o.signal = WTERMSIG(wait_status);
  return o;
}

std::string failure_reason(const MemberOutcome& o, const std::string& log_file) {
  std::string what;
  if (o.signal != 0) {
    const char* name = strsignal(o.signal);
    what = "killed by signal " + std::to_string(o.signal) + " (" + (name ? name : "?") + ")";
  } else {
    static const char* meaning[] = {"success", "bad input or usage", "stopped by a signal", "numerical failure",
                                    "internal error"};
    what = "exit status " + std::to_string(o.exit_status) +
           (o.exit_status >= 0 && o.exit_status <= 4 ? std::string(" (") + meaning[o.exit_status] + ")" : "");
  }
  // The last line that says what went wrong, else the last non-empty line.
  std::ifstream in(log_file);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    const auto cr = line.find_last_of('\r');  // progress lines rewritten in place
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    last = line;
    if (line.rfind("numerical failure", 0) == 0 || line.rfind("error", 0) == 0 ||
        line.rfind("internal error", 0) == 0 || line.find(": &") != std::string::npos)
      last_error = line;
  }
  const std::string detail = !last_error.empty() ? last_error : last;
  return detail.empty() ? what : what + ": " + detail;
}

}  // namespace afloc::ensemble
