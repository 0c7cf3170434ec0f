#pragma once
// Writes a synthetic run folder that follows docs/architecture.md's run folder contract:
// flocs whose mean radius follows Eq 20, log-normal radii, n_p = round((R_F/R_p)^d_f).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "core/constants.hpp"
#include "core/real.hpp"

namespace afloc::test {

struct SyntheticRun {
  Real bulk_velocity_m_per_s = 0.75;
  Real primary_radius_m = 0.5e-6;
  Real shear_rate_1_per_s = 9375;
  Real volume_fraction = 0.0303;
  Real equilibrium_radius_over_Rp = 6;
  Real collision_efficiency = 0.053;
  Real fractal_dimension = 1.7;
  Real sigma_log = 0.35;        // log-normal spread of R_F/R_p in a snapshot
  int snapshots = 16;
  int flocs_per_snapshot = 150;
  Real duration_s = 0.25;  // about 10/k: the curve reaches its plateau, as in the paper
  bool write_fluid = false;
  unsigned seed = 7;
};

// Removes the test folders when the test program exits.
struct TempDirs {
  std::vector<std::filesystem::path> paths;
  ~TempDirs() {
    std::error_code ec;
    for (const auto& p : paths) std::filesystem::remove_all(p, ec);
  }
};

inline std::string unique_dir(const std::string& name) {
  static TempDirs dirs;
  auto p = std::filesystem::temp_directory_path() / ("afloc_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  dirs.paths.push_back(p);
  return p.string();
}

inline Real eq20_over_Rp(const SyntheticRun& s, Real t) {
  const Real k = 8 * s.volume_fraction * s.shear_rate_1_per_s * s.collision_efficiency / kPi;
  const Real r = s.equilibrium_radius_over_Rp;
  return r / std::cbrt(1 + (r * r * r - 1) * std::exp(-k * t));
}

inline void write_synthetic_run(const std::string& dir, const SyntheticRun& s) {
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(dir) / "psd");
  std::ofstream scene(fs::path(dir) / "scene.txt");
  scene << "# synthetic run for tests\nprimary_radius_m = " << s.primary_radius_m << "\nprimary_count = 5000\n"
        << "volume_fraction = " << s.volume_fraction << "\narea_fraction = 0.0455\n"
        << "mean_shear_rate_1_per_s = " << s.shear_rate_1_per_s << "\nwall_shear_rate_1_per_s = 18750\n"
        << "bulk_velocity_m_per_s = " << s.bulk_velocity_m_per_s << "\nenergy_barrier_J = 1.654e-20\n"
        << "collision_efficiency_model = 0.053\ndomain_volume_m3 = 8.64e-14\n";
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<Real> z(0.0, 1.0);
  std::ofstream ts(fs::path(dir) / "timeseries.csv");
  ts << "time_s, kinetic_energy_J, contacts, collisions_per_s, floc_count, mean_primaries_per_floc, "
        "mean_floc_radius_over_Rp, collision_attempts, collision_successes, collision_efficiency, bonds, breakages\n";
  for (int i = 0; i < s.snapshots; ++i) {
    const Real t = s.duration_s * i / (s.snapshots - 1);
    const Real mean = eq20_over_Rp(s, t);
    char name[32];
    std::snprintf(name, sizeof name, "psd_%06d.csv", i);
    std::ofstream f(fs::path(dir) / "psd" / name);
    f.precision(12);
    f << "# time_s = " << t << "\nfloc_id, primaries, radius_m, radius_over_Rp, gyration_radius_m, equivalent_area_radius_m\n";
    // Log-normal radii with this mean: mu = ln(mean) - sigma^2/2; the spread grows from zero at t = 0.
    const Real sig = s.sigma_log * (1 - std::exp(-3 * t / s.duration_s)) + 1e-3;
    Real rsum = 0, nsum = 0;
    for (int j = 0; j < s.flocs_per_snapshot; ++j) {
      Real r = std::exp(std::log(mean) - 0.5 * sig * sig + sig * z(rng));
      if (r < 1) r = 1 + 1e-3 * (1 - r);  // no floc smaller than a primary
      const long np = std::max<long>(1, std::lround(std::pow(r, s.fractal_dimension)));
      f << j << ", " << np << ", " << r * s.primary_radius_m << ", " << r << ", " << r * s.primary_radius_m << ", "
        << r * s.primary_radius_m << "\n";
      rsum += r;
      nsum += static_cast<Real>(np);
    }
    const long attempts = 1000 * (i + 1), successes = std::lround(s.collision_efficiency * attempts);
    ts << t << ", 1e-12, 3, 2.7e6, " << s.flocs_per_snapshot << ", " << nsum / s.flocs_per_snapshot << ", "
       << rsum / s.flocs_per_snapshot << ", " << attempts << ", " << successes << ", "
       << static_cast<Real>(successes) / attempts << ", 0, 0\n";
  }
  if (s.write_fluid) {
    fs::create_directories(fs::path(dir) / "fluid");
    std::ofstream v(fs::path(dir) / "fluid" / "fluid_000000.vtr");
    const int nx = 6, ny = 4;
    v << "<?xml version=\"1.0\"?>\n<VTKFile type=\"RectilinearGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "<RectilinearGrid WholeExtent=\"0 " << nx << " 0 " << ny << " 0 1\">\n<Piece Extent=\"0 " << nx << " 0 " << ny
      << " 0 1\">\n<Coordinates>\n";
    for (int c = 0; c < 3; ++c) {
      const int n = c == 0 ? nx : c == 1 ? ny : 1;
      v << "<DataArray type=\"Float64\" Name=\"" << "xyz"[c] << "\" format=\"ascii\">";
      for (int i = 0; i <= n; ++i) v << " " << 5e-6 * i;
      v << "</DataArray>\n";
    }
    v << "</Coordinates>\n<CellData>\n";
    for (const char* name : {"u", "v", "p", "porosity"}) {
      v << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">";
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const Real s_over_W = (j + 0.5) / ny;
          const Real val = name[0] == 'u' ? 1.125 * (1 - s_over_W * s_over_W) : name[0] == 'v' ? 1e-3 * i : name[0] == 'p' ? -10.0 * i : 0.99;
          v << " " << val;
        }
      v << "</DataArray>\n";
    }
    v << "</CellData>\n</Piece>\n</RectilinearGrid>\n</VTKFile>\n";
  }
}

}  // namespace afloc::test
