#pragma once
// Hand-out of members to workers, dynamically: a worker that finishes takes the next pending
// member, so members of different cost keep every worker busy.
//   run_local: up to `processes` child processes at once on this machine.
//   run_mpi:   under mpirun, every rank runs one member at a time (in a child process); rank 0
//              hands out the members and receives every outcome. Only when built with MPI.
// SIGINT / SIGTERM stop the hand-out: running members get SIGTERM (they write a checkpoint and
// end as "interrupted"), and the runner returns once all have ended.
#include <functional>
#include <string>
#include <vector>

#include "ensemble/member_process.hpp"

namespace afloc::ensemble {

/// Called (on the process that hands out) when a member starts: member index, "host:rank" or
/// "host", and its process id when it runs on this machine (0 on another rank).
using StartCallback = std::function<void(int member, const std::string& where, long pid)>;
/// Called when a member has ended.
using FinishCallback = std::function<void(const MemberOutcome& outcome, const std::string& where)>;

/// Runs the members with at most `processes` at once; false when stopped by a signal.
bool run_local(const std::string& executable, const std::vector<MemberCommand>& members, int processes,
               const StartCallback& on_start, const FinishCallback& on_finish);

/// True when this process was started by mpirun / srun (OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE set).
bool launched_by_mpi();

/// Whether this build has MPI support (CMake found MPI).
bool built_with_mpi();

#ifdef AFLOC_HAVE_MPI
/// MPI_Init / MPI_Finalize for the lifetime of the object.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }  ///< this rank
  int size() const { return size_; }  ///< ranks in MPI_COMM_WORLD
  /// Rank 0 sends text to every rank; the others receive it (returned on every rank).
  std::string broadcast(const std::string& text) const;

 private:
  int rank_ = 0, size_ = 1;
};

/// Rank 0: hands out `members` to every rank (itself included) and receives the outcomes;
/// false when stopped by a signal. Other ranks: run what they are given until told to stop
/// (members and callbacks unused); returns true.
bool run_mpi(const MpiSession& session, const std::string& executable, const std::vector<MemberCommand>& members,
             const StartCallback& on_start, const FinishCallback& on_finish);
#endif

/// Installs SIGINT / SIGTERM handlers that set the stop flag (without SA_RESTART, so a blocking
/// wait returns); the previous handlers come back when the object ends.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// A stop was requested.
  static bool requested();
};

}  // namespace afloc::ensemble
