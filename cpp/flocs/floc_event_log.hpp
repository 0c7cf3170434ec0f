#pragma once
// The DEM's event log: every collision the coalescence model judges (the two floc sizes and
// whether they coalesced) and every bond the fragmentation model breaks (the floc's size, the
// two fragment sizes, straining or shearing), one CSV row each, in floc_events.csv of the run
// folder. `compare` turns it into measured kernels (docs/reference_models.md "Kernels measured
// by the DEM", with the columns).
//
// Columns (sizes in primaries, time in s):
//   time_s      DEM time of the step in which the event was decided
//   event       1 = collision, 2 = break
//   size_i      collision: the first floc; break: the floc whose bond broke
//   size_j      collision: the second floc; break: 0
//   fragment_i  break: one part; collision: 0
//   fragment_j  break: the other part (0: the bond closed a loop, the floc stayed whole); collision: 0
//   outcome     collision: 1 coalesced, 0 not (below the barrier, or no room for a bond);
//               break: 1 straining (tension decided), 2 shearing
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/real.hpp"

namespace afloc::flocs {

/// Told of each decision of coalescence and fragmentation (FlocState::set_event_observer).
class FlocEventObserver {
 public:
  virtual ~FlocEventObserver() = default;
  /// A judged collision of flocs of size_i and size_j primaries at time_s.
  virtual void on_collision(Real time_s, long size_i, long size_j, bool coalesced) = 0;
  /// A broken bond in a floc of `size` primaries; fragment_j = 0 when the floc stayed whole.
  virtual void on_break(Real time_s, long size, long fragment_i, long fragment_j, bool shearing) = 0;
};

/// Event codes of the `event` and `outcome` columns.
inline constexpr int kEventCollision = 1;
inline constexpr int kEventBreak = 2;
inline constexpr int kOutcomeStraining = 1;
inline constexpr int kOutcomeShearing = 2;

/// The CSV writer. Rows are buffered and reach the disk at flush() (the driver flushes with
/// every time-series row, so a checkpoint never lies ahead of the log) and on destruction.
class FlocEventLog final : public FlocEventObserver {
 public:
  /// Creates `path` with its header. With resume_after_s (a restart), keeps the rows of an
  /// existing file up to that time and drops the later ones (they are computed again); the
  /// rows are read from `history_path` when given (a branch: the source run's log), else from
  /// `path` itself. Throws IoError when the file cannot be written.
  explicit FlocEventLog(const std::string& path, Real resume_after_s = -1,
                        const std::string& history_path = {});
  ~FlocEventLog() override;
  FlocEventLog(const FlocEventLog&) = delete;
  FlocEventLog& operator=(const FlocEventLog&) = delete;

  void on_collision(Real time_s, long size_i, long size_j, bool coalesced) override;
  void on_break(Real time_s, long size, long fragment_i, long fragment_j, bool shearing) override;
  /// Writes the buffered rows to the file.
  void flush();
  /// Rows written since construction (kept rows of a restart not included).
  [[nodiscard]] std::uint64_t events() const { return events_; }
  /// The header line (without newline).
  static const char* header();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t events_ = 0;
};

}  // namespace afloc::flocs
