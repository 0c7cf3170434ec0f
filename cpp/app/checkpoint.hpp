#pragma once
// Checkpoints of a run (docs/checkpoint.md): everything a resumed run needs to continue bit for
// bit with the same build — primaries and bodies (floc membership, body-frame offsets), contact
// candidates with their tangential histories, wall histories, counters, the modules' own state
// (drag cache, bonds and floc statistics, the flow solver's time levels and porosity history,
// the reaction accumulators) and the driver's output bookkeeping. Written atomically: a crash
// while writing leaves the previous checkpoint intact.
#include <string>
#include <utility>
#include <vector>

#include "app/scene_setup.hpp"
#include "coupling/scene_stepper.hpp"

namespace afloc::app {

/// The driver's bookkeeping that a resumed run continues from.
struct DriverState {
  std::uint64_t collisions_at_last_row = 0;
  std::uint64_t encounters_at_last_row = 0;
  Real time_at_last_row = 0;
  std::uint64_t psd_count = 0;
  coupling::FluidClockCounters fluid;  ///< the fluid clock's tally (SceneStepper)
  std::vector<std::pair<Real, std::string>> particle_snapshots, fluid_snapshots;
};

/// Writes RUN/checkpoint.bin (atomically) of the scene built from case c; the checkpoint
/// records c (all but &run end_time_s) so that a restart with another case is refused.
void write_checkpoint(const std::string& run_folder, const io::Case& c, const Scene& scene, const DriverState& driver);

/// Restores a scene built from case c to the checkpointed state; InputError naming the file if it
/// is missing, corrupt (every index is range-checked, every body's primaries list walked), of
/// another format version, or written by a case that differs from c in more than the end time.
/// With `case_differences` given, a checkpoint of another case is accepted instead (a branch:
/// run CASE --from RUN) and the differences are written there ("" when there are none).
DriverState read_checkpoint(const std::string& run_folder, const io::Case& c, Scene& scene,
                            std::string* case_differences = nullptr);

/// What a checkpoint records of its case: the canonical text without &run end_time_s.
std::string checkpoint_case_identity(const io::Case& c);

/// Path of the checkpoint of a run folder.
std::string checkpoint_path(const std::string& run_folder);

}  // namespace afloc::app
