// A packed block of primaries that outweighs the fluid of its cells 4.6 times (2D porosity
// about 0.25, as in the densest cells of the paper's scene past 10 ms): with either exchange
// scheme the fluid and the primaries relax towards each other without overshoot at the paper's
// fluid step. The two-body factor e - (m/M)(1 - e) of the explicit exchange (docs/coupling.md)
// would predict growth here: in the solver the block's cells share their momentum with the
// neighbouring fluid through the pressure and the face stencils, and the two-body model does not
// describe them. So a particle-to-fluid mass ratio above 1 is not by itself a stability limit
// (docs/coupling.md, "Runs that diverged with the explicit exchange"). Each primary starts with
// a slip of up to 1 mm/s in each component in still fluid; nothing else drives the scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "pulled_cloud.hpp"

namespace afloc::coupling {
namespace {

struct Outcome {
  Real densest_ratio = 0;       // particle to fluid mass in the block's densest cell, at the start
  Real particle_speed = 0;      // largest primary speed at the end, m/s
  Real fluid_speed = 0;         // largest |u| or |v| on a face at the end, m/s
};

Outcome run_block(ExchangeScheme scheme, int fluid_steps) {
  const Real dt_f = 1e-7, radius = 0.5e-6, slip = 1e-3;
  const dem::DemParameters q = testing::strip_between_symmetry_planes(30e-6, 30e-6);
  dem::DemSystem dem(q);
  // a square lattice of pitch 1.02 um (gaps of 20 nm), 8 x 8 primaries over cells (1..2, 2..3),
  // each with its own slip so that the local modes of the block are excited too
  unsigned state = 12345;
  auto random_speed = [&state, slip]() {
    state = state * 1664525u + 1013904223u;  // a fixed linear congruential sequence
    return slip * (2 * static_cast<Real>(state >> 8) / static_cast<Real>(1u << 24) - 1);
  };
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b) {
      const Real vx = random_speed(), vy = random_speed();
      dem.add_primary(5.5e-6 + 1.02e-6 * a, 10.5e-6 + 1.02e-6 * b, radius, 1200, vx, vy);
    }
  CoupledFlow* f = testing::attach_still_fluid(dem, scheme, 6, 6);
  Outcome out;
  {
    // primaries by the cell of their centre against rho_f eps V of that cell (Eq 3's porosity)
    std::vector<Real> mass(36, 0);
    const auto& p = dem.primaries();
    for (dem::Index k = 0; k < p.size(); ++k) {
      const int i = static_cast<int>(p.x_m[k] / 5e-6), j = static_cast<int>(p.y_m[k] / 5e-6);
      mass[static_cast<std::size_t>(i + 6 * j)] += p.mass_kg[k];
    }
    const std::vector<Real>& eps = f->porosity_2d_cells();
    for (std::size_t c = 0; c < mass.size(); ++c)
      out.densest_ratio = std::max(out.densest_ratio, mass[c] / (607 * eps[c] * 5e-6 * 5e-6 * q.domain.thickness_m));
  }
  for (int s = 1; s <= fluid_steps; ++s) {
    dem.advance_to(s * dt_f);
    f->fluid_step(dem.primaries(), dt_f);
  }
  const auto& b = dem.bodies();
  for (dem::Index k = 0; k < b.size(); ++k)
    out.particle_speed = std::max(out.particle_speed, std::hypot(b.vx_m_per_s[k], b.vy_m_per_s[k]));
  for (const flow::Field c : {flow::Field::U, flow::Field::V}) {
    const auto u = f->solver().field(c);
    for (Eigen::Index k = 0; k < u.size(); ++k) out.fluid_speed = std::max(out.fluid_speed, std::abs(u.data()[k]));
  }
  // the failure report's fastest face is that face
  EXPECT_EQ(std::abs(f->fastest_face().velocity_m_per_s), out.fluid_speed);
  return out;
}

TEST(DenseCellExchange, ABlockOutweighingItsFluidRelaxesWithEitherExchange) {
  for (const ExchangeScheme scheme : {ExchangeScheme::explicit_impulse, ExchangeScheme::semi_implicit}) {
    const Outcome o = run_block(scheme, 12);
    ASSERT_GT(o.densest_ratio, 4);  // the scene is what it claims to be
    // no overshoot: nothing ends faster than the fastest start (sqrt 2 mm/s)
    EXPECT_LT(o.particle_speed, 1.5e-3) << static_cast<int>(scheme);
    EXPECT_LT(o.fluid_speed, 1.5e-3) << static_cast<int>(scheme);
    EXPECT_TRUE(std::isfinite(o.particle_speed) && std::isfinite(o.fluid_speed));
  }
}

}  // namespace
}  // namespace afloc::coupling
