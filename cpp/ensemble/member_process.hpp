#pragma once
// A member runs as a child process: this same executable with the `run` command, its output
// into the member's log file. The child shares nothing with the parent but the file system, so
// a member that crashes or is killed takes nothing else down.
#include <string>
#include <vector>

#include <sys/types.h>

namespace afloc::ensemble {

/// What to start for one member.
struct MemberCommand {
  int member = 0;                  ///< member index
  std::vector<std::string> args;   ///< arguments after the program name ("run", CASE, "--out", DIR)
  std::string log_file;            ///< stdout and stderr of the child (appended: a resumed member adds to its log)
};

/// How a member process ended.
struct MemberOutcome {
  int member = 0;             ///< member index
  int exit_status = -1;       ///< exit status when it exited, else -1
  int signal = 0;             ///< terminating signal when it was killed, else 0
  double wall_time_s = 0;     ///< from start to end
  bool stop_forwarded = false;  ///< it ended after the runner passed a stop (SIGTERM) on
  /// "completed", "interrupted" or "failed". Interrupted: exit 2 (stopped by a signal, its
  /// checkpoint written), or ended by the SIGTERM that the runner forwarded (a member that had
  /// only just started and had not yet installed its handler: the ensemble stopped it, it did
  /// not fail; its restart starts it afresh unless it has a checkpoint).
  std::string status() const;
};

/// This executable (/proc/self/exe), for starting members.
std::string self_executable();

/// Starts the member (posix_spawn); InputError when the process cannot be started.
pid_t start_member(const std::string& executable, const MemberCommand& command);

/// Outcome from a waitpid status.
MemberOutcome outcome_from_wait_status(int member, int wait_status, double wall_time_s);

/// Why a member failed, in one line: the exit status or signal in words and the last error line
/// of its log ("exit status 3 (numerical failure): DEM: a contact overlap reached ...").
std::string failure_reason(const MemberOutcome& outcome, const std::string& log_file);

}  // namespace afloc::ensemble
