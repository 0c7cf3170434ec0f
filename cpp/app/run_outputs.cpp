#include "app/run_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "flocs/floc_event_log.hpp"
#include "flocs/floc_measures.hpp"
#include "io/csv_reader.hpp"
#include "io/csv_writer.hpp"
#include "io/vtk_writer.hpp"

namespace afloc::app {
namespace {

char* index_name(char* buf, std::size_t size, const char* stem, std::size_t k, const char* ext) {
  std::snprintf(buf, size, "%s_%06zu.%s", stem, k, ext);
  return buf;
}

/// Particle snapshots (VTK PolyData) with radius, velocity, angular velocity and body id, one
/// point per primary in id order and the body named by its label (dem::body_labels): a
/// snapshot does not depend on the stores' order (a re-sort, DemSystem::reorder).
class ParticleSnapshots {
 public:
  explicit ParticleSnapshots(const std::string& folder) : folder_(folder), pvd_(folder + "/particles.pvd") {}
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
    x_.resize(n);
    y_.resize(n);
    radius_.resize(n);
    body_id_.resize(n);
    const std::vector<dem::Index> index = dem::index_by_id(p);
    const std::vector<dem::Index> label = dem::body_labels(p, dem.bodies());
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(index[k]);
      const Vec2 v = dem.primary_velocity(static_cast<dem::Index>(i));
      velocity_[3 * k] = v.x();
      velocity_[3 * k + 1] = v.y();
      velocity_[3 * k + 2] = 0;
      const auto b = static_cast<std::size_t>(p.body[i]);
      omega_[k] = dem.bodies().omega_rad_per_s[b];
      x_[k] = p.x_m[i];
      y_[k] = p.y_m[i];
      radius_[k] = p.radius_m[i];
      body_id_[k] = label[b];
    }
    char name[64];
    index_name(name, sizeof name, "particles", count_, "vtp");
    io::write_vtp_points(folder_ + "/particles/" + name, n, x_.data(), y_.data(),
                         0.5 * dem.domain().thickness_m,
                         {{"radius", 1, radius_.data()},
                          {"velocity", 3, velocity_.data()},
                          {"angular_velocity", 1, omega_.data()}},
                         {{"body_id", body_id_.data()}});
    pvd_.add(dem.time_s(), std::string("particles/") + name);
    ++count_;
  }

 private:
  std::string folder_;
  io::PvdCollection pvd_;
  std::vector<Real> velocity_, omega_, x_, y_, radius_;  // in id order
  std::vector<dem::Index> body_id_;
  std::size_t count_ = 0;
};

/// Fluid snapshots (VTK RectilinearGrid; cell data u, v, p, porosity) of a solved flow.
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
    "steps", "wall_time_s", "macro_steps", "fine_body_share", "missed_contacts",
    "encounters_per_s", "collisions_total", "encounters_total"};

// The rows of a resumed run's time series up to its checkpoint's time.
std::vector<std::vector<Real>> rows_until(const std::string& path, Real t_s) {
  std::vector<std::vector<Real>> kept;
  const io::CsvTable old = io::read_csv(path);
  const std::size_t tcol = old.column("time_s");
  for (const auto& row : old.rows) {
    if (row[tcol] <= t_s * (1 + 1e-12)) kept.push_back(row);
  }
  return kept;
}

// A branch's PSD history: the source's PSD files of times up to t_s (its first line is
// `# time_s = T`), copied into folder/psd in time order and numbered from 0, so that `compare`
// on the branch reads the whole history of its state. Returns how many were copied.
std::uint64_t copy_psd_history(const std::string& source, const std::string& folder, Real t_s) {
  namespace fs = std::filesystem;
  std::vector<std::pair<Real, fs::path>> files;
  const fs::path dir = fs::path(source) / "psd";
  if (!fs::is_directory(dir)) return 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".csv") continue;
    std::ifstream in(e.path());
    std::string first;
    std::getline(in, first);
    const auto eq = first.find('=');
    if (first.rfind("# time_s", 0) != 0 || eq == std::string::npos) {
      throw IoError(e.path().string() + ": expected a first line '# time_s = T' (a PSD file of the branch's source)");
    }
    const Real time = std::strtod(first.c_str() + eq + 1, nullptr);
    if (time <= t_s * (1 + 1e-12)) files.emplace_back(time, e.path());
  }
  std::sort(files.begin(), files.end());
  std::uint64_t k = 0;
  for (const auto& f : files) {
    char name[64];
    index_name(name, sizeof name, "psd", k++, "csv");
    std::error_code ec;
    fs::copy_file(f.second, fs::path(folder) / "psd" / name, fs::copy_options::overwrite_existing, ec);
    if (ec) throw IoError("cannot copy " + f.second.string() + " into the branch " + folder + ": " + ec.message());
  }
  return k;
}

}  // namespace

Schedule::Schedule(Real interval_s, Real t_s, bool due_at_t)
    : interval_s_(interval_s), next_s_(due_at_t && interval_s > 0 ? t_s : first_after(t_s)) {}

Real Schedule::first_after(Real t_s) const {
  return interval_s_ > 0 ? interval_s_ * (std::floor(t_s / interval_s_ + 1e-9) + 1) : INFINITY;
}

bool Schedule::take(Real t_s) {
  if (!(t_s >= next_s_ - 1e-9 * interval_s_)) return false;
  next_s_ = first_after(t_s);
  return true;
}

struct RunOutputs::Writers {
  io::CsvWriter timeseries;
  std::optional<flocs::FlocEventLog> events;  ///< every collision and break (measured kernels)
  ParticleSnapshots particles;
  std::optional<FluidSnapshots> fluid;
  Writers(const std::string& folder, std::vector<std::vector<Real>> kept_rows)
      : timeseries(folder + "/timeseries.csv", kTimeSeriesColumns), particles(folder) {
    for (const auto& row : kept_rows) timeseries.row(row);
  }
};

RunOutputs::RunOutputs(const io::Case& c, const CaseConfig& cfg, Scene& scene, coupling::SceneStepper& stepper,
                       const std::string& folder, DriverState driver, bool restart,
                       const std::string& history_folder)
    : case_(c),
      scene_(scene),
      stepper_(stepper),
      folder_(folder),
      driver_(std::move(driver)),
      // a restart's checkpoint was written after the outputs of its time
      // a branch continues the time series and the PSDs of its source (history_folder) the same way
      series_(cfg.output.timeseries_interval_s, scene.dem->time_s(), !restart && history_folder.empty()),
      snapshots_(cfg.output.snapshot_interval_s, scene.dem->time_s(), !restart),
      psd_(cfg.output.psd_interval_s, scene.dem->time_s(), !restart && history_folder.empty()),
      checkpoints_(cfg.checkpoint.interval_s, scene.dem->time_s(), false),
      bulk_prescribed_m_per_s_(cfg.fluid.bulk_velocity_m_per_s),
      wall_start_(std::chrono::steady_clock::now()),
      stop_at_equilibrium_(cfg.run.stop_at_equilibrium) {
  const Real t = scene.dem->time_s();
  std::vector<std::vector<Real>> kept =
      restart                   ? rows_until(folder + "/timeseries.csv", t)
      : !history_folder.empty() ? rows_until(history_folder + "/timeseries.csv", t)
                                : std::vector<std::vector<Real>>{};
  if (stop_at_equilibrium_) {  // the series so far, as the interrupted run had it
    const auto column = [](const char* name) {
      return static_cast<std::size_t>(
          std::find(kTimeSeriesColumns.begin(), kTimeSeriesColumns.end(), name) - kTimeSeriesColumns.begin());
    };
    const std::size_t tc = column("time_s"), rc = column("mean_floc_radius_over_Rp");
    for (const auto& row : kept) {
      series_time_s_.push_back(row.at(tc));
      series_radius_over_Rp_.push_back(row.at(rc));
    }
  }
  writers_ = std::make_unique<Writers>(folder, std::move(kept));
  const bool branch = !restart && !history_folder.empty();
  if (branch) driver_.psd_count = copy_psd_history(history_folder, folder, t);
  if (scene.flocs) {
    // a branch's log starts with its source's events up to the checkpoint
    writers_->events.emplace(folder + "/floc_events.csv", restart || branch ? t : -1.0,
                             branch ? history_folder + "/floc_events.csv" : std::string());
    scene.flocs->set_event_observer(&*writers_->events);
  }
  if (scene.coupled_flow) writers_->fluid.emplace(folder, *scene.coupled_flow);
  if (restart) {
    writers_->particles.restore(driver_.particle_snapshots);
    if (writers_->fluid) writers_->fluid->restore(driver_.fluid_snapshots);
  }
}

RunOutputs::~RunOutputs() {
  if (scene_.flocs) scene_.flocs->set_event_observer(nullptr);
}

Real RunOutputs::next_due_s() const {
  return std::min({series_.next_s(), snapshots_.next_s(), psd_.next_s(), checkpoints_.next_s()});
}

void RunOutputs::save_checkpoint() {
  if (writers_->events) writers_->events->flush();  // the log never lags behind a checkpoint
  driver_.particle_snapshots = writers_->particles.entries();
  if (writers_->fluid) driver_.fluid_snapshots = writers_->fluid->entries();
  driver_.fluid = stepper_.counters();
  write_checkpoint(folder_, case_, scene_, driver_);
}

void RunOutputs::write_row() {
  const dem::DemSystem& dem = *scene_.dem;
  const flocs::FlocMeasures m = flocs::measure_flocs(dem, scene_.floc_radius);
  const Real t = dem.time_s();
  // Every new contact (collisions) and the first contacts of encounters (docs/model.md
  // "Contacts and encounters"), as rates over the interval since the last row.
  const auto collisions = dem.counters().collisions;
  const auto encounters = dem.counters().encounters;
  const Real since_s = t - driver_.time_at_last_row;
  const Real rate = since_s > 0 ? static_cast<Real>(collisions - driver_.collisions_at_last_row) / since_s : 0;
  const Real encounter_rate =
      since_s > 0 ? static_cast<Real>(encounters - driver_.encounters_at_last_row) / since_s : 0;
  driver_.collisions_at_last_row = collisions;
  driver_.encounters_at_last_row = encounters;
  driver_.time_at_last_row = t;
  flocs::FlocStatistics stats;
  Real bonds = 0;
  if (scene_.flocs) {
    stats = scene_.flocs->statistics();
    bonds = static_cast<Real>(scene_.flocs->bonds().bond_count());
  }
  const Real wall = std::chrono::duration<Real>(std::chrono::steady_clock::now() - wall_start_).count();
  const coupling::CoupledFlow* flow = scene_.coupled_flow;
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
                      flow ? scene_.coupled_flow->solver().bulk_velocity() : bulk_prescribed_m_per_s_,
                      flow ? scene_.coupled_flow->solver().pressure_gradient() : NAN,
                      static_cast<Real>(stepper_.counters().last_outer_iterations),
                      static_cast<Real>(dem.counters().steps),
                      wall,
                      static_cast<Real>(dem.counters().macro_steps),
                      dem.counters().fine_share(),
                      static_cast<Real>(dem.counters().missed_contacts),
                      encounter_rate,
                      static_cast<Real>(collisions),
                      static_cast<Real>(encounters)};
  writers_->timeseries.row(row);
  writers_->timeseries.flush();
  last_row_time_s_ = t;
  if (writers_->events) writers_->events->flush();
  if (stop_at_equilibrium_) {
    series_time_s_.push_back(t);
    series_radius_over_Rp_.push_back(m.mean_floc_radius_over_Rp);
    if (!equilibrium_ && equilibrium_check_due(series_time_s_.size())) check_equilibrium();
  }
}

bool RunOutputs::equilibrium_check_due(std::size_t rows) {
  const std::size_t first = 4 * analysis::EquilibriumOptions{}.min_points;
  if (rows < first) return false;
  std::size_t r = first;
  while (r < rows) r += std::max<std::size_t>(10, r / 50);
  return r == rows;
}

void RunOutputs::check_equilibrium() {
  // The trailing window alone first (O(window)); the full verdict, with its onset search,
  // only once the window passes: "reached" means exactly that the last window passes.
  const analysis::EquilibriumOptions options;  // compare's
  const analysis::EquilibriumWindow last = analysis::judge_equilibrium_window(
      series_time_s_, series_radius_over_Rp_, series_time_s_.size() - 1, options);
  if (!last.passes) return;
  analysis::EquilibriumVerdict v = analysis::detect_equilibrium(series_time_s_, series_radius_over_Rp_, options);
  if (v.reached) equilibrium_ = std::move(v);
}

void RunOutputs::write_due() {
  const dem::DemSystem& dem = *scene_.dem;
  const Real t = dem.time_s();
  if (series_.take(t)) write_row();
  if (snapshots_.take(t)) {
    writers_->particles.write(dem);
    if (writers_->fluid) writers_->fluid->write(*scene_.coupled_flow, t);
  }
  if (psd_.take(t)) {
    char name[64];
    index_name(name, sizeof name, "psd", driver_.psd_count++, "csv");
    try {
      flocs::write_psd_file(folder_ + "/psd/" + name, t, flocs::measure_flocs(dem, scene_.floc_radius));
    } catch (const InputError& e) {  // the PSD writer reports a failed write as an InputError
      throw IoError(e.what());
    }
  }
  if (checkpoints_.take(t)) save_checkpoint();
}

void RunOutputs::write_final_row() {
  if (last_row_time_s_ != scene_.dem->time_s()) write_row();
}

}  // namespace afloc::app
