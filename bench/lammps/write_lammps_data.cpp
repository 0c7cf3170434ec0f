// Writes the starting state of our benchmark scenes as a LAMMPS data file (atom_style sphere),
// so that LAMMPS starts from exactly our seeded placement (Debian's LAMMPS 29 Sep 2021 has no
// overlap check in create_atoms random):
//   primaries: the scene of bench/dem/bench_dem_channel (5000 free primaries by
//              dem::place_primaries_at_random, seed 2024, each at the half-channel fluid
//              velocity at its centre);
//   flocs:     the scene of bench/flocs/bench_flocs_channel with flocs of 20
//              (bench::make_floc_channel(5000, 20), seed 2024): every primary in a rigid
//              floc, a "Molecules" section numbering the flocs for fix rigid/small, image flags
//              so that a floc across the periodic end stays whole.
// Positions in m, velocities in m/s (units si), diameter 1e-6 m, density 1200 kg/m^3, z = 0.
// Prints "extent_m <e>": the largest distance from a floc's centre of gravity to the surface
// of one of its primaries (0 for free primaries), for LAMMPS' ghost cutoff.
//   write_lammps_data primaries|flocs OUT.data
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "floc_channel_scene.hpp"

namespace {

using namespace afloc;

dem::DemSystem* scene_primaries(std::unique_ptr<dem::DemSystem>& owner) {
  dem::DemParameters q;  // the domain, gravity and time step of bench_dem_channel
  owner = std::make_unique<dem::DemSystem>(q);
  flow::ProfileParameters profile;
  profile.bulk_velocity_m_per_s = 0.75;
  profile.width_m = q.domain.width_m;
  auto fluid = flow::make_prescribed_flow("half_channel", profile);
  dem::PlacementRequest r;
  r.count = 5000;
  r.radius_m = 0.5e-6;
  r.seed = 2024;
  for (const Vec2& c : dem::place_primaries_at_random(q.domain, r)) {
    owner->add_primary(c.x(), c.y(), 0.5e-6, 1200, fluid->velocity_at(c.x(), c.y()), 0);
  }
  return owner.get();
}

int write(const dem::DemSystem& sys, const std::string& path, const std::string& what) {
  const dem::PrimaryStore& p = sys.primaries();
  const dem::BodyStore& b = sys.bodies();
  const dem::Domain& d = sys.domain();
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "write_lammps_data: cannot open %s for writing\n", path.c_str());
    return 1;
  }
  const dem::Index n = p.size();
  std::fprintf(f, "# %s scene of the afloc benchmarks: %d primaries in %d bodies, seed 2024\n\n",
               what.c_str(), n, b.size());
  std::fprintf(f, "%d atoms\n1 atom types\n\n", n);
  std::fprintf(f, "0.0 %.17g xlo xhi\n0.0 %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", d.length_m,
               d.width_m, -0.5 * d.thickness_m, 0.5 * d.thickness_m);
  std::fprintf(f, "Atoms # sphere\n\n");
  double extent_m = 0;
  for (dem::Index i = 0; i < n; ++i) {
    const dem::Index k = p.body[i];
    // unwrapped centre = body centre + offset; the image flag keeps the floc whole
    const double xu = b.x_m[k] + p.rx_m[i];
    const double ix = std::floor(xu / d.length_m);
    const double x = xu - ix * d.length_m;
    if (b.count[k] > 1) extent_m = std::max(extent_m, std::hypot(p.rx_m[i], p.ry_m[i]) + p.radius_m[i]);
    std::fprintf(f, "%d 1 %.17g %.17g %.17g %.17g 0.0 %d 0 0\n", i + 1, 2 * p.radius_m[i],
                 p.mass_kg[i] / (4.0 / 3.0 * kPi * std::pow(p.radius_m[i], 3)), x, p.y_m[i],
                 static_cast<int>(ix));
  }
  std::fprintf(f, "\nVelocities\n\n");
  for (dem::Index i = 0; i < n; ++i) {
    const Vec2 v = sys.primary_velocity(i);
    std::fprintf(f, "%d %.17g %.17g 0.0 0.0 0.0 %.17g\n", i + 1, v.x(), v.y(),
                 b.omega_rad_per_s[p.body[i]]);
  }
  if (what == "flocs") {
    std::fprintf(f, "\nMolecules\n\n");
    for (dem::Index i = 0; i < n; ++i) std::fprintf(f, "%d %d\n", i + 1, p.body[i] + 1);
  }
  std::fclose(f);
  std::printf("wrote %s: %d primaries in %d bodies\nextent_m %.6e\n", path.c_str(), n, b.size(),
              extent_m);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (argc != 3 || (what != "primaries" && what != "flocs")) {
    std::fprintf(stderr, "usage: write_lammps_data primaries|flocs OUT.data\n");
    return 2;
  }
  if (what == "primaries") {
    std::unique_ptr<dem::DemSystem> owner;
    return write(*scene_primaries(owner), argv[2], what);
  }
  bench::FlocChannel s = bench::make_floc_channel(5000, 20);
  return write(*s.dem, argv[2], what);
}
