#include "app/run_driver.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <unistd.h>

#include "app/checkpoint.hpp"
#include "app/run_outputs.hpp"
#include "app/scene_setup.hpp"
#include "core/error.hpp"
#include "coupling/scene_stepper.hpp"
#include "dem/parallel.hpp"
#include "io/atomic_file.hpp"
#include "io/number_format.hpp"
#include "io/progress.hpp"
#include "io/run_folder.hpp"

namespace afloc::app {
namespace {

std::atomic<int> g_stop_signal{0};
std::string g_last_run_folder;

extern "C" void on_stop_signal(int sig) { g_stop_signal.store(sig); }

/// SIGINT and SIGTERM ask the run to stop at its next chunk boundary (with a checkpoint) while
/// this lives; the previous handlers come back after.
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal.store(0);
    previous_int_ = std::signal(SIGINT, on_stop_signal);
    previous_term_ = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopSignals() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// The signal received, 0 if none.
  [[nodiscard]] int received() const { return g_stop_signal.load(); }

 private:
  using Handler = void (*)(int);
  Handler previous_int_ = nullptr, previous_term_ = nullptr;
};

/// The progress line's detail for the multi-rate integrator: the share of bodies that may touch.
std::string integrator_detail(const dem::DemSystem& dem) {
  if (dem.parameters().integrator != dem::Integrator::multirate) return {};
  char detail[96];
  std::snprintf(detail, sizeof detail, "bodies that may touch %.2f %%, on steps of dt_p %.3f %%",
                100 * dem.counters().fine_share(), 100 * dem.counters().fine_time_share());
  return detail;
}

// A diverged two-way run with the explicit exchange: on the paper's scene such a run failed after
// the fluid velocity on one face had flipped sign every fluid step with a growing amplitude
// (docs/coupling.md, "Runs that diverged with the explicit exchange"). Name the fastest face, so
// that the user can see whether that is what happened. Empty when it does not apply.
std::string explicit_exchange_hint(const Scene& scene) {
  const coupling::CoupledFlow* flow = scene.coupled_flow;
  if (flow == nullptr || flow->mode() != coupling::CouplingMode::two_way ||
      flow->exchange() != coupling::ExchangeScheme::explicit_impulse) {
    return {};
  }
  const coupling::CoupledFlow::FastestFace f = flow->fastest_face();
  std::ostringstream hint;
  hint.precision(3);
  hint << ". The run used the explicit two-way exchange; the fastest fluid face is " << f.component << "(" << f.i
       << ", " << f.j << ") = " << f.velocity_m_per_s
       << " m/s. A run of the paper's scene that failed this way had a face whose velocity flipped sign every "
          "fluid step with a growing amplitude (docs/coupling.md, \"Runs that diverged with the explicit "
          "exchange\", which also gives what the semi-implicit exchange did)";
  return hint.str();
}

// The diagnosis of a failure that is not a NumericalFailure (a flow-library argument error,
// an internal error): numerical after all if a body's state is not finite or it left the domain.
std::optional<std::string> numerical_cause(const dem::DemSystem& dem) {
  const dem::BodyStore& b = dem.bodies();
  const Real width = dem.domain().width_m;
  for (dem::Index k = 0; k < b.size(); ++k) {
    const Real s = b.x_m[k] + b.y_m[k] + b.vx_m_per_s[k] + b.vy_m_per_s[k] + b.omega_rad_per_s[k];
    if (!std::isfinite(s) || b.y_m[k] < -width || b.y_m[k] > 2 * width) {
      std::ostringstream msg;
      msg.precision(4);
      msg << "the DEM state diverged by t = " << dem.time_s() << " s: body " << k << " at (" << b.x_m[k] << ", "
          << b.y_m[k] << ") m with velocity (" << b.vx_m_per_s[k] << ", " << b.vy_m_per_s[k]
          << ") m/s; the time step is too large for the forces acting (contacts or drag)";
      return msg.str();
    }
  }
  return std::nullopt;
}

// An output interval of the case: at least one particle step, at most `limit` outputs.
void check_interval(const io::Case& c, const CaseConfig& cfg, const std::string& group, const std::string& key,
                    Real interval_s, Real end_time_s, Real limit, const char* what) {
  if (interval_s <= 0) return;  // 0: none
  const Real dt = cfg.particles.time_step_s;
  if (interval_s < dt) {
    c.fail(group, key, "the interval " + io::format_real(interval_s) + " s is shorter than the particle time step " +
                           io::format_real(dt) + " s (&particles time_step_s): outputs cannot come more often than steps");
  }
  if (end_time_s / interval_s > limit) {
    c.fail(group, key, "the interval " + io::format_real(interval_s) + " s asks for " +
                           io::format_real(std::floor(end_time_s / interval_s)) + " " + what + " up to t = " +
                           io::format_real(end_time_s) + " s, more than the " + io::format_real(limit) +
                           " a run may write; use an interval >= " + io::format_real(end_time_s / limit) + " s");
  }
}

// The progress interval as a std::chrono duration (checked in range by check_run_request).
std::chrono::milliseconds progress_interval(const RunConfig& run) {
  if (isatty(fileno(stderr))) return std::chrono::milliseconds(250);
  return std::chrono::milliseconds(static_cast<long long>(std::llround(1000 * run.progress_interval_s)));
}

constexpr Real kMaxProgressInterval_s = 1e6;  // far inside std::chrono::milliseconds' range

}  // namespace

const std::string& last_run_folder() { return g_last_run_folder; }

void check_run_request(const io::Case& c, Real end_time_s) {
  if (!std::isfinite(end_time_s) || !(end_time_s > 0))
    throw InputError("the end time must be a positive, finite time in seconds, got " + io::format_real(end_time_s));
  const CaseConfig cfg = read_case_config(c);
  if (cfg.run.progress_interval_s > kMaxProgressInterval_s) {
    c.fail("run", "progress_interval_s",
           "at most " + io::format_real(kMaxProgressInterval_s) + " s (11.6 days) between progress lines");
  }
  // Reported at the interval's key (its group's line if defaulted); for a group left out, whose
  // intervals are the schema's defaults, at &particles time_step_s, which they must not undercut.
  const auto where = [&](const char* group, const char* key) {
    return c.has(group) ? std::pair<std::string, std::string>(group, key)
                        : std::pair<std::string, std::string>("particles", "time_step_s");
  };
  const auto check = [&](const char* group, const char* key, Real interval_s, Real limit, const char* what) {
    const auto [g, k] = where(group, key);
    check_interval(c, cfg, g, k, interval_s, end_time_s, limit, what);
  };
  check("output", "timeseries_interval_s", cfg.output.timeseries_interval_s, kMaxTimeSeriesRows, "time-series rows");
  check("output", "snapshot_interval_s", cfg.output.snapshot_interval_s, kMaxSnapshotWrites, "snapshots");
  check("output", "psd_interval_s", cfg.output.psd_interval_s, kMaxSnapshotWrites, "PSD files");
  check("checkpoint", "interval_s", cfg.checkpoint.interval_s, kMaxSnapshotWrites, "checkpoints");
}

int run_case(const io::Case& c, const RunOptions& options, std::ostream& log) {
  const CaseConfig cfg = read_case_config(c);
  const Real end_time = options.end_time_s.value_or(cfg.run.end_time_s);
  check_run_request(c, end_time);
  // Process-wide, before the scene's first force evaluation; the results do not depend on it.
  const int threads = dem::parallel::set_threads(options.threads.value_or(cfg.run.threads));
  Scene scene = build_scene(c, cfg);  // every input error surfaces here, before anything is written
  dem::DemSystem& dem = *scene.dem;
  std::ostream& err = options.diagnostics != nullptr ? *options.diagnostics : std::cerr;

  const bool restart = options.restart_folder.has_value();
  const bool branch = options.branch_from.has_value();
  if (restart && branch) throw InputError("a run is either resumed (--restart) or branched (--from), not both");
  // A branch takes the state of another run, this case's parameters and outputs
  // (docs/checkpoint.md "Branches"); it is read before the new folder is created, so that a
  // checkpoint this case cannot take leaves nothing behind.
  DriverState branched;
  std::string branch_differences;
  if (branch) {
    branched = read_checkpoint(*options.branch_from, c, scene, &branch_differences);
    if (end_time <= dem.time_s() * (1 + 1e-12)) {
      throw InputError("the checkpoint of " + *options.branch_from + " is at t = " + io::format_real(dem.time_s()) +
                       " s, not before the end time " + io::format_real(end_time) +
                       " s: nothing to run; give --end-time beyond " + io::format_real(dem.time_s()) + " s");
    }
    // the snapshots that the source lists stay in the source's folder; its PSD files up to the
    // checkpoint are copied into the branch (RunOutputs), which numbers its own after them
    branched.particle_snapshots.clear();
    branched.fluid_snapshots.clear();
    branched.psd_count = 0;
  }
  io::RunFolder folder = restart ? io::RunFolder::resume(*options.restart_folder)
                                 : io::RunFolder::create(options.output_directory.value_or(cfg.output.directory),
                                                         cfg.run.name);
  g_last_run_folder = folder.path();
  coupling::SceneStepper stepper(dem, scene.coupled_flow, scene.fluid_time_step_s, end_time);
  DriverState driver;
  if (restart) {
    driver = read_checkpoint(folder.path(), c, scene);
    if (end_time <= dem.time_s() * (1 + 1e-12)) {
      throw InputError("the checkpoint of " + folder.path() + " is at t = " + io::format_real(dem.time_s()) +
                       " s, not before the end time " + io::format_real(end_time) +
                       " s: nothing to run; give --end-time beyond " + io::format_real(dem.time_s()) + " s");
    }
    stepper.restore_counters(driver.fluid);
    log << "resuming " << folder.path() << " at t = " << dem.time_s() << " s\n";
  } else if (branch) {
    driver = std::move(branched);
    stepper.restore_counters(driver.fluid);
    log << "run folder: " << folder.path() << "\nbranched from " << *options.branch_from << " at t = " << dem.time_s()
        << " s; this case differs from the source's in: "
        << (branch_differences.empty() ? "nothing" : branch_differences) << "\n";
  } else {
    stepper.restore_counters({.last_outer_iterations = scene.start_report.outer_iterations});
    log << "run folder: " << folder.path() << "\n";
  }
  folder.set_threads(threads);
  folder.write_manifest_start(c.resolved_text(), options.command_line);
  // Until the loop's own handler takes over, a failure (a file that cannot be created) still
  // closes the manifest; the exception goes on to main, which prints it.
  struct CloseManifestOnFailure {
    io::RunFolder& folder;
    ~CloseManifestOnFailure() {
      if (std::uncaught_exceptions() == 0) return;
      try {
        folder.write_manifest_end("failed: while opening the outputs (see the message on stderr)");
      } catch (...) {  // nothing more can be recorded
      }
    }
  };
  std::optional<CloseManifestOnFailure> close_on_failure{CloseManifestOnFailure{folder}};
  io::write_file_atomic(folder.path() + "/scene.txt", scene.summary.text());
  RunOutputs outputs(c, cfg, scene, stepper, folder.path(), std::move(driver), restart,
                     branch ? *options.branch_from : std::string());
  StopSignals signals;
  close_on_failure.reset();  // from here on the handlers below close the manifest

  int status = exit_code::ok;
  std::string status_text = "completed";
  std::string end_reason = "end time reached";  // or the equilibrium (&run stop_at_equilibrium)
  try {
    if (!restart) {
      if (!branch) stepper.start();
      outputs.write_due();
    }
    std::ofstream no_progress;  // never opened: writes go nowhere
    // on a terminal the line is rewritten four times a second; in a log, every progress_interval_s
    io::Progress progress(end_time, options.quiet ? static_cast<std::ostream&>(no_progress) : std::cerr,
                          io::ProgressStyle::automatic, progress_interval(cfg.run));
    // Chunks of at most 10^4 particle steps between progress updates and stop checks.
    const Real chunk = std::max(1e4 * dem.parameters().time_step_s, scene.fluid_time_step_s);
    while (dem.time_s() < end_time * (1 - 1e-12)) {
      const Real t = dem.time_s();
      Real target = std::min({outputs.next_due_s(), end_time, chunk * (std::floor(t / chunk * (1 + 1e-12)) + 1)});
      if (options.stop_at_s && *options.stop_at_s > t) target = std::min(target, *options.stop_at_s);
      stepper.advance_to(target);
      progress.set_detail(integrator_detail(dem));
      progress.update(dem.time_s(), dem.counters().steps);
      outputs.write_due();
      if (const auto& eq = outputs.equilibrium()) {
        // &run stop_at_equilibrium: the series has reached its plateau; the run ends here with
        // its usual final outputs (end_time_s was the upper bound)
        std::ostringstream reason;
        reason.precision(6);
        reason << "equilibrium reached at t = " << dem.time_s() << " s: mean R_F/R_p plateau "
               << eq->plateau_value << " +- " << eq->plateau_standard_error << " from t = "
               << eq->time_reached_s << " s (docs/analysis.md \"Dynamic equilibrium\")";
        end_reason = reason.str();
        log << "\n" << end_reason << "\n";
        break;
      }
      const bool stop_requested = options.stop_at_s && dem.time_s() >= *options.stop_at_s * (1 - 1e-12);
      if (signals.received() != 0 || stop_requested) {
        outputs.save_checkpoint();
        status = exit_code::stopped;
        status_text = "interrupted";
        log << "\nstopped at t = " << dem.time_s() << " s"
            << (stop_requested ? "" : " by signal " + std::to_string(signals.received()))
            << "; checkpoint written: resume with asphaltene-floc run --restart " << folder.path() << "\n";
        break;
      }
    }
    if (status == exit_code::ok) {
      outputs.write_final_row();
      progress.finish();  // a stopped run leaves its last line as it was
    }
  } catch (const NumericalFailure& e) {
    status = exit_code::numerical;
    status_text = std::string("failed: numerical failure: ") + e.what() + explicit_exchange_hint(scene);
  } catch (const IoError& e) {
    status = exit_code::io;
    status_text = std::string("failed: I/O failure: ") + e.what();
    try {  // the state is sound: a checkpoint lets the run resume once the cause is mended
      outputs.save_checkpoint();
      status_text += "; checkpoint written at t = " + io::format_real(dem.time_s()) + " s";
    } catch (const std::exception& again) {
      status_text += std::string("; no checkpoint either: ") + again.what();
    }
  } catch (const std::exception& e) {
    // A flow-library argument error, say, may be the first sign of a diverged DEM.
    if (const std::optional<std::string> cause = numerical_cause(dem)) {
      status = exit_code::numerical;
      status_text = "failed: numerical failure: " + *cause + " (surfaced as: " + e.what() + ")";
    } else {
      status = exit_code::internal;
      status_text = std::string("failed: internal error: ") + e.what();
    }
  }
  if (status != exit_code::ok && status != exit_code::stopped) {
    err << "\n" << status_text.substr(std::string("failed: ").size()) << "\n";
  }
  if (const auto& fluid = stepper.counters(); fluid.not_converged > 0) {
    const int limit = cfg.coupling ? cfg.coupling->fluid_max_outer_iterations : 0;
    if (limit == 1) {  // asked for: one momentum solve and one pressure correction a step
      log << "note: one SIMPLE outer iteration per fluid step (&coupling fluid_max_outer_iterations = 1) in "
          << fluid.not_converged << " of " << fluid.steps << " fluid steps\n";
    } else {
      log << "warning: SIMPLE reached its outer-iteration limit in " << fluid.not_converged << " of " << fluid.steps
          << " fluid steps (fields kept; &coupling fluid_max_outer_iterations = " << limit
          << "; see docs/flow_library.md)\n";
    }
  }
  try {
    if (status == exit_code::ok) folder.set_end_details(end_reason, dem.time_s());
    folder.write_manifest_end(status_text);
  } catch (const std::exception& e) {
    err << "cannot record the end of the run in " << folder.path() << "/manifest.json: " << e.what() << "\n";
    if (status == exit_code::ok) status = exit_code::io;
  }
  log << "run " << status_text.substr(0, status_text.find(':')) << ": " << dem.counters().steps
      << " DEM steps to t = " << dem.time_s() << " s; output in " << folder.path() << "\n";
  return status;
}

}  // namespace afloc::app
