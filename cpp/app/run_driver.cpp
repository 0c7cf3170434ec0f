#include "app/run_driver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>

#include <unistd.h>

#include "app/checkpoint.hpp"
#include "app/scene_setup.hpp"
#include <optional>
#include "io/csv_reader.hpp"
#include "core/error.hpp"
#include "flocs/floc_measures.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/number_format.hpp"
#include "io/progress.hpp"
#include "io/run_folder.hpp"
#include "io/vtk_writer.hpp"

namespace afloc::app {
namespace {

std::atomic<int> g_stop_signal{0};
std::string g_last_run_folder;

extern "C" void on_stop_signal(int sig) { g_stop_signal.store(sig); }

/// Output times: every interval from 0 (none for an interval of 0).
class Schedule {
 public:
  explicit Schedule(Real interval) : interval_(interval) {}
  /// First due time strictly after t (infinity if none).
  [[nodiscard]] Real next_after(Real t) const {
    return interval_ > 0 ? interval_ * (std::floor(t / interval_ + 1e-9) + 1) : INFINITY;
  }
  [[nodiscard]] bool due(Real t) const {
    return interval_ > 0 && std::abs(t / interval_ - std::round(t / interval_)) < 1e-9;
  }

 private:
  Real interval_;
};

char* index_name(char* buf, std::size_t size, const char* stem, std::size_t k, const char* ext) {
  std::snprintf(buf, size, "%s_%06zu.%s", stem, k, ext);
  return buf;
}

/// Writes particle snapshots (VTK PolyData) with radius, velocity, angular velocity, body id.
class ParticleSnapshots {
 public:
  explicit ParticleSnapshots(const std::string& folder)
      : folder_(folder), pvd_(folder + "/particles.pvd") {}
  [[nodiscard]] const std::vector<std::pair<Real, std::string>>& entries() const { return pvd_.entries(); }
  void restore(std::vector<std::pair<Real, std::string>> e) {
    count_ = e.size();
    pvd_.restore(std::move(e));
  }
  void write(const dem::DemSystem& dem) {
    const auto& p = dem.primaries();
    const auto n = static_cast<std::size_t>(p.size());
    velocity_.resize(3 * n);
    omega_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 v = dem.primary_velocity(static_cast<dem::Index>(i));
      velocity_[3 * i] = v.x();
      velocity_[3 * i + 1] = v.y();
      velocity_[3 * i + 2] = 0;
      omega_[i] = dem.bodies().omega_rad_per_s[static_cast<std::size_t>(p.body[i])];
    }
    char name[64];
    index_name(name, sizeof name, "particles", count_, "vtp");
    io::write_vtp_points(folder_ + "/particles/" + name, n, p.x_m.data(), p.y_m.data(),
                         0.5 * dem.domain().thickness_m,
                         {{"radius", 1, p.radius_m.data()},
                          {"velocity", 3, velocity_.data()},
                          {"angular_velocity", 1, omega_.data()}},
                         {{"body_id", p.body.data()}});
    pvd_.add(dem.time_s(), std::string("particles/") + name);
    ++count_;
  }

 private:
  std::string folder_;
  io::PvdCollection pvd_;
  std::vector<Real> velocity_, omega_;
  std::size_t count_ = 0;
};

/// Fluid snapshots (VTK RectilinearGrid, cell data u, v, p, porosity) of a solved flow.
class FluidSnapshots {
 public:
  FluidSnapshots(const std::string& folder, const coupling::CoupledFlow& flow)
      : folder_(folder), pvd_(folder + "/fluid.pvd") {
    const auto& g = flow.grid();
    for (int i = 0; i <= g.nx; ++i) x_nodes_.push_back(g.dx() * i);
    for (int j = 0; j <= g.ny; ++j) y_nodes_.push_back(g.dy() * j);
  }
  [[nodiscard]] const std::vector<std::pair<Real, std::string>>& entries() const { return pvd_.entries(); }
  void restore(std::vector<std::pair<Real, std::string>> e) {
    count_ = e.size();
    pvd_.restore(std::move(e));
  }
  void write(coupling::CoupledFlow& flow, Real time_s) {
    flow.cell_fields(u_, v_, p_, eps_);
    char name[64];
    index_name(name, sizeof name, "fluid", count_, "vtr");
    io::write_vtr_cells(folder_ + "/fluid/" + name, x_nodes_, y_nodes_,
                        {{"u", 1, u_.data()}, {"v", 1, v_.data()}, {"p", 1, p_.data()},
                         {"porosity", 1, eps_.data()}});
    pvd_.add(time_s, std::string("fluid/") + name);
    ++count_;
  }

 private:
  std::string folder_;
  io::PvdCollection pvd_;
  std::vector<Real> x_nodes_, y_nodes_, u_, v_, p_, eps_;
  std::size_t count_ = 0;
};

const std::vector<std::string> kTimeSeriesColumns{
    "time_s", "kinetic_energy_J", "contacts", "collisions_per_s", "floc_count",
    "mean_primaries_per_floc", "mean_floc_radius_over_Rp", "collision_attempts",
    "collision_successes", "collision_efficiency", "bonds", "breakages", "wall_collisions",
    "fluid_bulk_velocity_m_per_s", "pressure_gradient_N_per_m3", "fluid_outer_iterations",
    "steps", "wall_time_s", "macro_steps", "fine_body_share", "missed_contacts"};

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
  Scene scene = build_scene(c, cfg);  // every input error surfaces here, before anything is written
  dem::DemSystem& dem = *scene.dem;
  std::ostream& err = options.diagnostics != nullptr ? *options.diagnostics : std::cerr;
  const std::string base = options.output_directory.value_or(cfg.output.directory);

  const bool restart = options.restart_folder.has_value();
  io::RunFolder folder = restart ? io::RunFolder::resume(*options.restart_folder)
                                 : io::RunFolder::create(base, cfg.run.name);
  g_last_run_folder = folder.path();
  DriverState driver;
  std::vector<std::vector<Real>> kept_rows;
  if (restart) {
    driver = read_checkpoint(folder.path(), c, scene);
    if (end_time <= dem.time_s() * (1 + 1e-12)) {
      throw InputError("the checkpoint of " + folder.path() + " is at t = " + io::format_real(dem.time_s()) +
                       " s, not before the end time " + io::format_real(end_time) +
                       " s: nothing to run; give --end-time beyond " + io::format_real(dem.time_s()) + " s");
    }
    // Rows past the checkpoint came from the interrupted run; they are computed again.
    const io::CsvTable old = io::read_csv(folder.path() + "/timeseries.csv");
    const std::size_t tcol = old.column("time_s");
    for (const auto& row : old.rows) {
      if (row[tcol] <= dem.time_s() * (1 + 1e-12)) kept_rows.push_back(row);
    }
    log << "resuming " << folder.path() << " at t = " << dem.time_s() << " s\n";
  } else {
    log << "run folder: " << folder.path() << "\n";
  }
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

  const Schedule series(cfg.output.timeseries_interval_s);
  const Schedule snapshots(cfg.output.snapshot_interval_s);
  const Schedule psd(cfg.output.psd_interval_s);
  const Schedule checkpoints(cfg.checkpoint.interval_s);

  io::CsvWriter timeseries(folder.path() + "/timeseries.csv", kTimeSeriesColumns);
  for (const auto& row : kept_rows) timeseries.row(row);
  // Every collision and break, for measured kernels (docs/reference_models.md "Kernels measured by the DEM").
  std::optional<flocs::FlocEventLog> events;
  if (scene.flocs) {
    events.emplace(folder.path() + "/floc_events.csv", restart ? dem.time_s() : -1.0);
    scene.flocs->set_event_observer(&*events);
  }
  ParticleSnapshots particle_snapshots(folder.path());
  std::optional<FluidSnapshots> fluid_snapshots;
  if (scene.coupled_flow) fluid_snapshots.emplace(folder.path(), *scene.coupled_flow);
  if (restart) {
    particle_snapshots.restore(driver.particle_snapshots);
    if (fluid_snapshots) fluid_snapshots->restore(driver.fluid_snapshots);
  } else {
    driver.last_outer_iterations = scene.start_report.outer_iterations;
  }
  std::uint64_t& fluid_steps = driver.fluid_steps;
  std::uint64_t& fluid_not_converged = driver.fluid_not_converged;
  std::int64_t& last_outer_iterations = driver.last_outer_iterations;
  std::uint64_t& psd_count = driver.psd_count;
  std::uint64_t& collisions_at_last_row = driver.collisions_at_last_row;
  Real& time_at_last_row = driver.time_at_last_row;
  auto save_checkpoint = [&]() {
    if (events) events->flush();  // the log never lags behind a checkpoint
    driver.particle_snapshots = particle_snapshots.entries();
    if (fluid_snapshots) driver.fluid_snapshots = fluid_snapshots->entries();
    write_checkpoint(folder.path(), c, scene, driver);
  };
  const auto wall_start = std::chrono::steady_clock::now();

  const Real bulk_prescribed = cfg.fluid.bulk_velocity_m_per_s;
  auto write_row = [&]() {
    const flocs::FlocMeasures m = flocs::measure_flocs(dem, scene.floc_radius);
    const Real t = dem.time_s();
    const auto collisions = dem.counters().collisions;
    const Real rate = t > time_at_last_row
                          ? static_cast<Real>(collisions - collisions_at_last_row) / (t - time_at_last_row)
                          : 0;
    collisions_at_last_row = collisions;
    time_at_last_row = t;
    flocs::FlocStatistics stats;
    Real bonds = 0;
    if (scene.flocs) {
      stats = scene.flocs->statistics();
      bonds = static_cast<Real>(scene.flocs->bonds().bond_count());
    }
    const Real wall = std::chrono::duration<Real>(std::chrono::steady_clock::now() - wall_start).count();
    const Real row[] = {t,
                        dem.kinetic_energy_J(),
                        static_cast<Real>(dem.counters().touching),
                        rate,
                        static_cast<Real>(m.floc_count),
                        m.mean_primaries_per_floc,
                        m.mean_floc_radius_over_Rp,
                        static_cast<Real>(stats.collision_attempts),
                        static_cast<Real>(stats.collision_successes),
                        stats.collision_efficiency(),
                        bonds,
                        static_cast<Real>(stats.breakages),
                        static_cast<Real>(dem.counters().wall_collisions),
                        scene.coupled_flow ? scene.coupled_flow->solver().bulk_velocity() : bulk_prescribed,
                        scene.coupled_flow ? scene.coupled_flow->solver().pressure_gradient() : NAN,
                        static_cast<Real>(last_outer_iterations),
                        static_cast<Real>(dem.counters().steps),
                        wall,
                        static_cast<Real>(dem.counters().macro_steps),
                        dem.counters().fine_share(),
                        static_cast<Real>(dem.counters().missed_contacts)};
    timeseries.row(row);
    timeseries.flush();
    if (events) events->flush();
  };
  auto write_outputs = [&]() {
    const Real t = dem.time_s();
    if (series.due(t)) write_row();
    if (snapshots.due(t)) {
      particle_snapshots.write(dem);
      if (fluid_snapshots) fluid_snapshots->write(*scene.coupled_flow, t);
    }
    if (psd.due(t)) {
      char name[64];
      index_name(name, sizeof name, "psd", psd_count++, "csv");
      try {
        flocs::write_psd_file(folder.path() + "/psd/" + name, t, flocs::measure_flocs(dem, scene.floc_radius));
      } catch (const InputError& e) {  // the PSD writer reports a failed write as an InputError
        throw IoError(e.what());
      }
    }
    // last, so that the checkpoint's bookkeeping includes the outputs of this time
    if (checkpoints.due(t) && t > 0) save_checkpoint();
  };

  g_stop_signal.store(0);
  auto previous_int = std::signal(SIGINT, on_stop_signal);
  auto previous_term = std::signal(SIGTERM, on_stop_signal);
  struct RestoreSignals {
    decltype(previous_int) a, b;
    ~RestoreSignals() {
      std::signal(SIGINT, a);
      std::signal(SIGTERM, b);
    }
  } restore{previous_int, previous_term};

  // Advances the scene to a time: the DEM alone with a prescribed flow, else sub-cycles of
  // DEM steps landing on the fluid clock, each followed by one fluid step (Figure 2).
  auto advance = [&](Real target) {
    if (!scene.coupled_flow) {
      dem.advance_to(target);
      return;
    }
    while (dem.time_s() < target * (1 - 1e-12)) {
      // the fluid clock ticks at whole multiples of dt_f (no drift from repeated additions)
      const Real t0 = dem.time_s();
      const Real dt_f = scene.fluid_time_step_s;
      // Outputs, checkpoints and stops fall on the first fluid-step boundary at or after their
      // time, so that they never cut a fluid step (a cut step changes dt_f and restarts BDF2
      // with Euler); only the end time can shorten the last step (docs/coupling.md).
      const Real t1 = std::min(end_time, dt_f * (std::floor(t0 / dt_f * (1 + 1e-12)) + 1));
      dem.advance_to(t1);
      const flow::StepReport r = scene.coupled_flow->fluid_step(dem.primaries(), t1 - t0);
      ++fluid_steps;
      if (!r.converged) ++fluid_not_converged;
      last_outer_iterations = r.outer_iterations;
    }
  };

  close_on_failure.reset();  // from here on the handlers below close the manifest
  int status = exit_code::ok;
  std::string status_text = "completed";
  try {
    if (!restart) {
      dem.initialise();
      if (scene.coupled_flow) scene.coupled_flow->prime(dem.primaries());
      write_outputs();
    }
    std::ofstream no_progress;  // never opened: writes go nowhere
    // on a terminal the line is rewritten four times a second; in a log, every progress_interval_s
    io::Progress progress(end_time, options.quiet ? static_cast<std::ostream&>(no_progress) : std::cerr,
                          io::ProgressStyle::automatic, progress_interval(cfg.run));
    // Chunks of at most 10^4 particle steps between progress updates and stop checks.
    const Real chunk = std::max(1e4 * dem.parameters().time_step_s, scene.fluid_time_step_s);
    while (dem.time_s() < end_time * (1 - 1e-12)) {
      const Real t = dem.time_s();
      Real target = std::min({series.next_after(t), snapshots.next_after(t), psd.next_after(t),
                              checkpoints.next_after(t), end_time});
      if (options.stop_at_s && *options.stop_at_s > t) target = std::min(target, *options.stop_at_s);
      target = std::min(target, chunk * (std::floor(t / chunk * (1 + 1e-12)) + 1));
      advance(target);
      if (dem.parameters().integrator == dem::Integrator::multirate) {
        char detail[96];
        std::snprintf(detail, sizeof detail, "bodies that may touch %.2f %%, on steps of dt_p %.3f %%",
                      100 * dem.counters().fine_share(), 100 * dem.counters().fine_time_share());
        progress.set_detail(detail);
      }
      progress.update(dem.time_s(), dem.counters().steps);
      write_outputs();
      const bool stop_requested = options.stop_at_s && dem.time_s() >= *options.stop_at_s * (1 - 1e-12);
      if (g_stop_signal.load() != 0 || stop_requested) {
        save_checkpoint();
        status = exit_code::stopped;
        status_text = "interrupted";
        log << "\nstopped at t = " << dem.time_s() << " s"
            << (stop_requested ? "" : " by signal " + std::to_string(g_stop_signal.load()))
            << "; checkpoint written: resume with asphaltene-floc run --restart " << folder.path() << "\n";
        break;
      }
    }
    if (status == exit_code::ok && !series.due(dem.time_s())) write_row();  // the final state
    if (status == exit_code::ok) progress.finish();  // a stopped run leaves its last line as it was
  } catch (const NumericalFailure& e) {
    status = exit_code::numerical;
    status_text = std::string("failed: numerical failure: ") + e.what();
  } catch (const IoError& e) {
    status = exit_code::io;
    status_text = std::string("failed: I/O failure: ") + e.what();
    try {  // the state is sound: a checkpoint lets the run resume once the cause is mended
      save_checkpoint();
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
  if (fluid_not_converged > 0) {
    log << "warning: SIMPLE reached its outer-iteration limit in " << fluid_not_converged << " of "
        << fluid_steps << " fluid steps (fields kept; see docs/flow_library.md)\n";
  }
  try {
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
