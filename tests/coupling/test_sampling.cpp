// The per-step sampling of the solved flow (CoupledFlow::sample, written out for speed) equals
// the bilinear stencils of StaggeredTransfer, which the linear-field test verifies.
#include <gtest/gtest.h>

#include "coupling/coupled_flow.hpp"
#include "dem/placement.hpp"

namespace afloc::coupling {
namespace {

TEST(CoupledSampling, EqualsTheReferenceStencils) {
  const int nx = 12, ny = 6;
  const Real length = 60e-6, width = 30e-6;
  flow::PorousFlowSolver solver({nx, ny, length, width}, {607, 2.4e-4}, flow::Boundaries{});
  solver.set_bulk_velocity(0.5);
  CoupledFlow f(std::move(solver), CellGrid{nx, ny, length, width}, {});
  // primaries: a dense clump (non-uniform porosity) plus random probes everywhere
  dem::PrimaryStore p;
  const int n = 400;
  p.resize(n);
  dem::SeededUniform r(12);
  for (int i = 0; i < n; ++i) {
    p.radius_m[i] = 0.5e-6;
    const bool clump = i < 20;
    p.x_m[i] = clump ? 20e-6 + 8e-6 * r.next() : length * r.next();
    p.y_m[i] = clump ? 3e-6 + 6e-6 * r.next() : width * r.next();
  }
  p.x_m[n - 1] = 0;           // on the seam
  p.y_m[n - 1] = 0;           // on the wall
  p.x_m[n - 2] = length - 1e-12;
  p.y_m[n - 2] = width;       // on the symmetry plane
  f.start(p);
  f.fluid_step(p, 1e-7);      // some transverse velocity as well
  f.sample(p, 0);
  const StaggeredTransfer t(nx, ny, length, width);
  const auto u = f.solver().field(flow::Field::U);
  const auto v = f.solver().field(flow::Field::V);
  const auto& eps = f.porosity_3d_cells();
  Real vmax = 0;
  for (int i = 0; i < n; ++i) {
    const Stencil su = t.u_stencil(p.x_m[i], p.y_m[i], false);
    const Stencil sv = t.v_stencil(p.x_m[i], p.y_m[i], false);
    const Stencil se = t.cell_stencil(p.x_m[i], p.y_m[i]);
    Real uu = 0, vv = 0, ee = 0;
    for (int k = 0; k < 4; ++k) {
      uu += su.weight[k] * u.data()[su.index[k]];
      vv += sv.weight[k] * v.data()[sv.index[k]];
      ee += se.weight[k] * eps[static_cast<std::size_t>(se.index[k])];
    }
    vmax = std::max(vmax, std::abs(vv));
    EXPECT_NEAR(p.fluid_ux_m_per_s[i], uu, 1e-15) << i;
    EXPECT_NEAR(p.fluid_uy_m_per_s[i], vv, 1e-15) << i;
    EXPECT_NEAR(p.porosity[i], ee, 1e-15) << i;
  }
  EXPECT_GT(vmax, 0.0);  // the transverse field is not trivially zero
}

// The fluid rotation rate of the hydrodynamic torque, (dv/dx - du/dy)/2, is the derivative of
// the same bilinear interpolants: central differences of the sampled velocity agree with it
// (probes away from the stencils' row and column lines, where the derivative jumps).
TEST(CoupledSampling, RotationIsHalfTheVorticityOfTheInterpolatedVelocity) {
  const int nx = 12, ny = 6;
  const Real length = 60e-6, width = 30e-6, dx = length / nx, dy = width / ny;
  flow::PorousFlowSolver solver({nx, ny, length, width}, {607, 2.4e-4}, flow::Boundaries{});
  solver.set_bulk_velocity(0.5);
  CoupledFlow f(std::move(solver), CellGrid{nx, ny, length, width}, {});
  dem::PrimaryStore p;
  const int n = nx * ny;
  p.resize(n * 5);  // each probe and its four neighbours at +-h in x and y
  p.fluid_rotation_rad_per_s.assign(static_cast<std::size_t>(p.size()), 0);
  const Real h = 1e-3 * dy;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const int k = 5 * (i + nx * j);
      const Real x = (i + 0.3) * dx, y = (j + 0.2) * dy;
      const Real ox[5] = {0, h, -h, 0, 0}, oy[5] = {0, 0, 0, h, -h};
      for (int q = 0; q < 5; ++q) {
        p.radius_m[k + q] = 0.5e-6;
        p.x_m[k + q] = x + ox[q];
        p.y_m[k + q] = y + oy[q];
      }
    }
  }
  f.start(p);
  f.fluid_step(p, 1e-7);
  f.want_rotation(true);
  f.sample(p, 0);
  Real largest = 0;
  for (int c = 0; c < n; ++c) {
    const int k = 5 * c;
    const Real dvdx = (p.fluid_uy_m_per_s[k + 1] - p.fluid_uy_m_per_s[k + 2]) / (2 * h);
    const Real dudy = (p.fluid_ux_m_per_s[k + 3] - p.fluid_ux_m_per_s[k + 4]) / (2 * h);
    const Real expected = 0.5 * (dvdx - dudy);
    largest = std::max(largest, std::abs(expected));
    EXPECT_NEAR(p.fluid_rotation_rad_per_s[k], expected, 1e-6 * std::abs(expected) + 1e-3) << c;
  }
  EXPECT_GT(largest, 1e3);  // the shear of the channel, 1/s
  // without the request nothing is computed
  f.want_rotation(false);
  p.fluid_rotation_rad_per_s.assign(static_cast<std::size_t>(p.size()), 7);
  f.sample(p, 0);
  EXPECT_EQ(p.fluid_rotation_rad_per_s[0], 7);
}

}  // namespace
}  // namespace afloc::coupling
