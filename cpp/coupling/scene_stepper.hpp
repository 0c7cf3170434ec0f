#pragma once
// The two clocks of the paper's algorithm (Figure 2) in one stepper: DEM steps (uniform or
// multi-rate, chosen in &particles integrator) sub-cycled to land on the fluid clock, then one
// fluid step of dt_f with the reaction they accumulated. Without a solved flow (a prescribed
// flow) it is the DEM clock alone.
//
// Why the fluid clock ticks at whole multiples of dt_f: repeated additions drift, and a stop
// inside a fluid step would cut it, which changes dt_f and restarts BDF2 with a backward-Euler
// step (docs/coupling.md). So every stop (an output, a checkpoint, a signal) is moved to the
// first fluid-step boundary at or after it; only the end time of the run may shorten the last
// fluid step.
#include <cstdint>

#include "coupling/coupled_flow.hpp"
#include "dem/dem_system.hpp"

namespace afloc::coupling {

/// The fluid clock's tally (the run's time series and its checkpoint record it).
struct FluidClockCounters {
  std::uint64_t steps = 0;                 ///< fluid steps taken
  std::uint64_t not_converged = 0;         ///< of which stopped at SIMPLE's outer-iteration limit
  std::int64_t last_outer_iterations = 0;  ///< outer iterations of the last step (or of the start solve)
};

class SceneStepper {
 public:
  /// flow may be null (a prescribed flow: the DEM clock only); dt_f > 0 when it is not.
  /// end_time_s caps every step: the last fluid step ends on it.
  SceneStepper(dem::DemSystem& dem, CoupledFlow* flow, Real fluid_time_step_s, Real end_time_s);

  /// The state at t = 0: the DEM's initial forces, and the drag they give as the start of the
  /// flow's reaction trapezoid. A restarted run skips this (its checkpoint holds both).
  void start();

  /// Where advance_to(target_s) stops: target_s itself for the DEM alone, else the first
  /// fluid-step boundary at or after it, never past the end time.
  [[nodiscard]] Real stop_time_for(Real target_s) const;

  /// Advances both clocks to stop_time_for(target_s).
  void advance_to(Real target_s);

  [[nodiscard]] Real time_s() const { return dem_.time_s(); }
  [[nodiscard]] Real fluid_time_step_s() const { return dt_f_; }
  [[nodiscard]] bool has_fluid_clock() const { return flow_ != nullptr; }

  [[nodiscard]] const FluidClockCounters& counters() const { return counters_; }
  /// For a restart: the counters its checkpoint recorded.
  void restore_counters(const FluidClockCounters& c) { counters_ = c; }

  /// With profiling on, the wall time spent in fluid steps is summed (benchmarks' shares).
  void set_profiling(bool on) { profiling_ = on; }
  [[nodiscard]] Real fluid_step_wall_s() const { return fluid_wall_s_; }

 private:
  dem::DemSystem& dem_;
  CoupledFlow* flow_;
  Real dt_f_;
  Real end_time_s_;
  FluidClockCounters counters_;
  bool profiling_ = false;
  Real fluid_wall_s_ = 0;
};

}  // namespace afloc::coupling
