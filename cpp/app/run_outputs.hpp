#pragma once
// What a run writes into its folder (docs/architecture.md "Run folder"), each at the interval
// its case asks for: the time series (timeseries.csv), particle and fluid snapshots (VTK files
// and their .pvd collections), PSD files, the floc event log and the checkpoint, with the
// bookkeeping that a restart continues from (DriverState).
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/equilibrium.hpp"

#include "app/case_config.hpp"
#include "app/checkpoint.hpp"
#include "app/scene_setup.hpp"
#include "coupling/scene_stepper.hpp"
#include "io/case_schema.hpp"

namespace afloc::app {

/// Output times of one kind: every interval from t = 0 (none for an interval of 0). An output
/// is due at the first time the run stops at or after its time: on a fluid clock that is the
/// end of the fluid step the time falls in (docs/coupling.md), so intervals need not be
/// multiples of dt_f.
class Schedule {
 public:
  /// The schedule of a run at t: due at t itself when starting (t = 0), else strictly after t.
  Schedule(Real interval_s, Real t_s, bool due_at_t);
  /// The next due time (infinity if none).
  [[nodiscard]] Real next_s() const { return next_s_; }
  /// Whether an output is due at t (t at or past the next due time, to 1e-9 of the interval);
  /// if so the next due time moves past t.
  bool take(Real t_s);

 private:
  [[nodiscard]] Real first_after(Real t_s) const;
  Real interval_s_;
  Real next_s_;
};

class RunOutputs {
 public:
  /// Opens the outputs in the run folder. For a restart (driver read from its checkpoint) the
  /// time-series rows up to the checkpoint's time are kept and the rest, which the interrupted
  /// run wrote after it, are computed again; the snapshot collections continue. A branch
  /// (history_folder: the run whose checkpoint it starts from) starts its time series with
  /// that run's rows up to the checkpoint's time, so that the series (and the equilibrium test
  /// of &run stop_at_equilibrium, whose window is a quarter of the elapsed time) is the whole
  /// history of its state; its PSD files and floc events start with the source's up to that
  /// time too (copied), its particle and fluid snapshots start afresh.
  RunOutputs(const io::Case& c, const CaseConfig& cfg, Scene& scene, coupling::SceneStepper& stepper,
             const std::string& folder, DriverState driver, bool restart,
             const std::string& history_folder = {});
  ~RunOutputs();
  RunOutputs(const RunOutputs&) = delete;
  RunOutputs& operator=(const RunOutputs&) = delete;

  /// The earliest output or checkpoint time not yet written (infinity if none).
  [[nodiscard]] Real next_due_s() const;
  /// Writes what is due at the scene's time; the checkpoint last, so that its bookkeeping
  /// includes the outputs of this time.
  void write_due();
  /// The final state's time-series row, unless the series has one at this time.
  void write_final_row();
  /// The checkpoint of the scene and of these outputs (atomically replaced).
  void save_checkpoint();
  /// With &run stop_at_equilibrium: the verdict once the mean R_F/R_p of the time series has
  /// reached its dynamic equilibrium (analysis::detect_equilibrium, compare's options), tested
  /// at the rows of equilibrium_check_due; empty before (and always without the key).
  [[nodiscard]] const std::optional<analysis::EquilibriumVerdict>& equilibrium() const { return equilibrium_; }
  /// Whether the series is tested after its row `rows` (1-based count): from 4 x the window's
  /// minimum points on (a trailing quarter of fewer rows is never judged), then after every
  /// max(10, rows / 50) rows, so that the tests cost O(rows) over a run. A function of the row
  /// count only: a resumed run tests at the same rows.
  [[nodiscard]] static bool equilibrium_check_due(std::size_t rows);

 private:
  struct Writers;  // the open files (run_outputs.cpp)
  void write_row();
  void check_equilibrium();

  const io::Case& case_;
  Scene& scene_;
  coupling::SceneStepper& stepper_;
  std::string folder_;
  DriverState driver_;
  Schedule series_, snapshots_, psd_, checkpoints_;
  Real last_row_time_s_ = -1;
  Real bulk_prescribed_m_per_s_;
  std::chrono::steady_clock::time_point wall_start_;
  std::unique_ptr<Writers> writers_;
  // &run stop_at_equilibrium: the series judged (time, mean R_F/R_p), kept only with the key
  bool stop_at_equilibrium_ = false;
  std::vector<Real> series_time_s_, series_radius_over_Rp_;
  std::optional<analysis::EquilibriumVerdict> equilibrium_;
};

}  // namespace afloc::app
