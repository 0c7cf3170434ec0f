// Dynamic hand-out of members over MPI ranks (built only when CMake finds MPI).
// Messages: a worker sends kRequest with the outcome of its last member (member = -1 on its
// first request); rank 0 answers kJob with the next member's command, or an empty kJob: stop.
// Rank 0 runs members too, one at a time, polling between messages.
#include <mpi.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <thread>

#include "core/error.hpp"
#include "ensemble/member_runner.hpp"
#include "io/run_folder.hpp"

namespace afloc::ensemble {

namespace {

constexpr int kRequest = 1;
constexpr int kJob = 2;

std::string serialize(const MemberCommand& c) {
  std::string s = std::to_string(c.member);
  s += '\0';
  s += c.log_file;
  for (const auto& a : c.args) {
    s += '\0';
    s += a;
  }
  return s;
}

MemberCommand deserialize(const std::string& s) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t z = s.find('\0', start);
    parts.push_back(s.substr(start, z == std::string::npos ? std::string::npos : z - start));
    if (z == std::string::npos) break;
    start = z + 1;
  }
  MemberCommand c;
  c.member = std::stoi(parts.at(0));
  c.log_file = parts.at(1);
  c.args.assign(parts.begin() + 2, parts.end());
  return c;
}

void send_text(const std::string& text, int dest, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

std::string receive_text(int source, int tag) {
  MPI_Status status;
  MPI_Probe(source, tag, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

}  // namespace

MpiSession::MpiSession() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

std::string MpiSession::broadcast(const std::string& text) const {
  int n = static_cast<int>(text.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(n), '\0');
  if (n > 0) MPI_Bcast(out.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

bool run_mpi(const MpiSession& session, const std::string& executable, const std::vector<MemberCommand>& members,
             const StartCallback& on_start, const FinishCallback& on_finish) {
  using Clock = std::chrono::steady_clock;
  if (session.rank() != 0) {
    // Worker: ask, run, report, until told to stop.
    double report[4] = {-1, -1, 0, 0};
    while (true) {
      MPI_Send(report, 4, MPI_DOUBLE, 0, kRequest, MPI_COMM_WORLD);
      const std::string job = receive_text(0, kJob);
      if (job.empty()) return true;
      const MemberCommand c = deserialize(job);
      const auto start = Clock::now();
      const pid_t pid = start_member(executable, c);
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      const MemberOutcome o =
          outcome_from_wait_status(c.member, status, std::chrono::duration<double>(Clock::now() - start).count());
      report[0] = o.member;
      report[1] = o.exit_status;
      report[2] = o.signal;
      report[3] = o.wall_time_s;
    }
  }
  // Rank 0.
  const std::string host = io::host_name();
  std::size_t next = 0;
  int workers_active = session.size() - 1;
  pid_t own = -1;
  int own_member = -1;
  Clock::time_point own_start;
  bool forwarded = false;
  while (next < members.size() || own > 0 || workers_active > 0) {
    bool busy = false;
    if (StopSignals::requested() && !forwarded && own > 0) {
      ::kill(own, SIGTERM);
      forwarded = true;
    }
    if (own < 0 && next < members.size() && !StopSignals::requested()) {
      const MemberCommand& m = members[next++];
      own = start_member(executable, m);
      own_member = m.member;
      own_start = Clock::now();
      if (on_start) on_start(m.member, host + ":0", static_cast<long>(own));
      busy = true;
    }
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kRequest, MPI_COMM_WORLD, &flag, &status);
    if (flag) {
      busy = true;
      double report[4];
      const int rank = status.MPI_SOURCE;
      MPI_Recv(report, 4, MPI_DOUBLE, rank, kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const std::string where = "rank " + std::to_string(rank);
      if (report[0] >= 0 && on_finish) {
        MemberOutcome o;
        o.member = static_cast<int>(report[0]);
        o.exit_status = static_cast<int>(report[1]);
        o.signal = static_cast<int>(report[2]);
        o.wall_time_s = report[3];
        on_finish(o, where);
      }
      if (next < members.size() && !StopSignals::requested()) {
        const MemberCommand& m = members[next++];
        send_text(serialize(m), rank, kJob);
        if (on_start) on_start(m.member, where, 0);
      } else {
        send_text("", rank, kJob);
        --workers_active;
      }
    }
    if (own > 0) {
      int st = 0;
      const pid_t r = ::waitpid(own, &st, WNOHANG);
      if (r == own) {
        busy = true;
        MemberOutcome o = outcome_from_wait_status(
            own_member, st, std::chrono::duration<double>(Clock::now() - own_start).count());
        o.stop_forwarded = forwarded;  // forwarded is set only while own runs
        own = -1;
        if (on_finish) on_finish(o, host + ":0");
      }
    }
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return !StopSignals::requested();
}

}  // namespace afloc::ensemble
