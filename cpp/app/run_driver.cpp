#include "app/run_driver.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <unistd.h>

#include "app/checkpoint.hpp"
#include "app/scene_setup.hpp"
#include <optional>
#include "io/csv_reader.hpp"
#include "core/error.hpp"
#include "flocs/floc_measures.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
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

Real output_real(const io::Case& c, const std::string& key, Real fallback) {
  return c.has("output") ? c.real("output", key) : fallback;
}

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

}  // namespace

const std::string& last_run_folder() { return g_last_run_folder; }

int run_case(const io::Case& c, const RunOptions& options, std::ostream& log) {
  Scene scene = build_scene(c);  // every input error surfaces here, before anything is written
  dem::DemSystem& dem = *scene.dem;
  const Real end_time = options.end_time_s.value_or(c.real("run", "end_time_s"));
  const std::string base =
      options.output_directory.value_or(c.has("output") ? c.string("output", "directory") : "runs");

  const bool restart = options.restart_folder.has_value();
  io::RunFolder folder = restart ? io::RunFolder::resume(*options.restart_folder)
                                 : io::RunFolder::create(base, c.string("run", "name"));
  g_last_run_folder = folder.path();
  DriverState driver;
  std::vector<std::vector<Real>> kept_rows;
  if (restart) {
    driver = read_checkpoint(folder.path(), scene);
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
  io::write_file_atomic(folder.path() + "/scene.txt", scene.summary.text());

  const Schedule series(output_real(c, "timeseries_interval_s", 1e-6));
  const Schedule snapshots(output_real(c, "snapshot_interval_s", 0));
  const Schedule psd(output_real(c, "psd_interval_s", 0));
  const Schedule checkpoints(c.has("checkpoint") ? c.real("checkpoint", "interval_s") : 0);

  io::CsvWriter timeseries(folder.path() + "/timeseries.csv", kTimeSeriesColumns);
  for (const auto& row : kept_rows) timeseries.row(row);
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
    driver.particle_snapshots = particle_snapshots.entries();
    if (fluid_snapshots) driver.fluid_snapshots = fluid_snapshots->entries();
    write_checkpoint(folder.path(), scene, driver);
  };
  const auto wall_start = std::chrono::steady_clock::now();

  const Real bulk_prescribed = c.real("fluid", "bulk_velocity_m_per_s");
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
      flocs::write_psd_file(folder.path() + "/psd/" + name, t,
                            flocs::measure_flocs(dem, scene.floc_radius));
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
      const Real t1 = std::min(target, dt_f * (std::floor(t0 / dt_f * (1 + 1e-12)) + 1));
      dem.advance_to(t1);
      const flow::StepReport r = scene.coupled_flow->fluid_step(dem.primaries(), t1 - t0);
      ++fluid_steps;
      if (!r.converged) ++fluid_not_converged;
      last_outer_iterations = r.outer_iterations;
    }
  };

  int status = 0;
  std::string status_text = "completed";
  try {
    if (!restart) {
      dem.initialise();
      if (scene.coupled_flow) scene.coupled_flow->prime(dem.primaries());
      write_outputs();
    }
    std::ofstream no_progress;  // never opened: writes go nowhere
    // on a terminal the line is rewritten four times a second; in a log, every progress_interval_s
    const auto log_interval = std::chrono::milliseconds(
        isatty(fileno(stderr)) ? 250LL : static_cast<long long>(1000 * c.real("run", "progress_interval_s")));
    io::Progress progress(end_time, options.quiet ? static_cast<std::ostream&>(no_progress) : std::cerr,
                          io::ProgressStyle::automatic, log_interval);
    // Chunks of at most 10^4 particle steps between progress updates and stop checks.
    const Real chunk = std::max(1e4 * dem.parameters().time_step_s, scene.fluid_time_step_s);
    while (dem.time_s() < end_time * (1 - 1e-12)) {
      const Real t = dem.time_s();
      Real target = std::min({series.next_after(t), snapshots.next_after(t), psd.next_after(t),
                              checkpoints.next_after(t), end_time});
      if (options.stop_at_s && *options.stop_at_s > t) target = std::min(target, *options.stop_at_s);
      target = std::min(target, chunk * (std::floor(t / chunk * (1 + 1e-12)) + 1));
      advance(target);
      progress.update(dem.time_s(), dem.counters().steps);
      write_outputs();
      const bool stop_requested = options.stop_at_s && dem.time_s() >= *options.stop_at_s * (1 - 1e-12);
      if (g_stop_signal.load() != 0 || stop_requested) {
        save_checkpoint();
        status = 2;
        status_text = "interrupted";
        log << "\nstopped at t = " << dem.time_s() << " s"
            << (stop_requested ? "" : " by signal " + std::to_string(g_stop_signal.load()))
            << "; checkpoint written: resume with asphaltene-floc run --restart " << folder.path() << "\n";
        break;
      }
    }
    if (status == 0 && !series.due(dem.time_s())) write_row();  // the final state
    if (status == 0) progress.finish();  // a stopped run leaves its last line as it was
  } catch (const NumericalFailure& e) {
    status = 3;
    status_text = std::string("failed: ") + e.what();
    log << "\nnumerical failure: " << e.what() << "\n";
  }
  if (fluid_not_converged > 0) {
    log << "warning: SIMPLE reached its outer-iteration limit in " << fluid_not_converged << " of "
        << fluid_steps << " fluid steps (fields kept; see docs/flow_library.md)\n";
  }
  folder.write_manifest_end(status_text);
  log << "run " << status_text.substr(0, status_text.find(':')) << ": " << dem.counters().steps
      << " DEM steps to t = " << dem.time_s() << " s; output in " << folder.path() << "\n";
  return status;
}

}  // namespace afloc::app
