#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <map>

#include "core/error.hpp"
#include "ensemble/member_runner.hpp"
#include "io/run_folder.hpp"

namespace afloc::ensemble {

namespace {

std::atomic<int> g_stop{0};
struct sigaction g_old_int, g_old_term;

extern "C" void on_stop(int sig) { g_stop.store(sig); }

}  // namespace

StopSignals::StopSignals() {
  g_stop.store(0);
  struct sigaction sa{};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: waitpid returns EINTR, and the loop looks at the flag
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

bool StopSignals::requested() { return g_stop.load() != 0; }

bool launched_by_mpi() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE");
}

bool built_with_mpi() {
#ifdef AFLOC_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool run_local(const std::string& executable, const std::vector<MemberCommand>& members, int processes,
               const StartCallback& on_start, const FinishCallback& on_finish) {
  if (processes < 1) throw InputError("--processes expects a whole number >= 1");
  using Clock = std::chrono::steady_clock;
  struct Running {
    int member;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  bool forwarded = false;
  const std::string where = io::host_name();
  while (next < members.size() || !running.empty()) {
    if (StopSignals::requested() && !forwarded) {
      for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);  // each writes its checkpoint
      forwarded = true;
    }
    while (!StopSignals::requested() && next < members.size() && static_cast<int>(running.size()) < processes) {
      const MemberCommand& m = members[next++];
      const pid_t pid = start_member(executable, m);
      running[pid] = Running{m.member, Clock::now()};
      if (on_start) on_start(m.member, where, static_cast<long>(pid));
    }
    if (running.empty()) break;  // stopped before the rest started
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("waitpid: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;  // not a member (cannot happen: members are our only children)
    const double wall = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    MemberOutcome o = outcome_from_wait_status(it->second.member, status, wall);
    o.stop_forwarded = forwarded;  // no member starts once the stop is forwarded
    running.erase(it);
    if (on_finish) on_finish(o, where);
  }
  return !StopSignals::requested();
}

}  // namespace afloc::ensemble
