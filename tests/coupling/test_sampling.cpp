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

}  // namespace
}  // namespace afloc::coupling
