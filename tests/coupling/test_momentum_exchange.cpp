// Two-way coupling conserves momentum: a cloud of primaries accelerated by a body force in
// still fluid (symmetry planes on both sides, no driving gradient, so nothing else acts on the
// fluid) hands the fluid exactly the momentum the drag takes from it.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/coupled_flow.hpp"
#include "dem/dem_system.hpp"
#include "dem/placement.hpp"
#include "drag/drag_law.hpp"

namespace afloc::coupling {
namespace {

TEST(MomentumExchange, ParticleAndFluidMomentaChangeByEqualAndOppositeAmounts) {
  const Real length = 60e-6, width = 30e-6, g = 2e4;  // strong pull: a clear exchange in 2 us
  dem::DemParameters q;
  q.domain.length_m = length;
  q.domain.width_m = width;
  q.domain.lower = dem::BoundaryKind::symmetry;
  q.domain.upper = dem::BoundaryKind::symmetry;
  q.contact.normal_damping_ratio = dem::damping_ratio_from_restitution(0.5);
  q.gravity_m_per_s2 = Vec2(g, 0);  // on the particles only
  dem::DemSystem dem(q);
  dem::PlacementRequest r;
  r.count = 40;
  r.radius_m = 0.5e-6;
  r.seed = 9;
  for (const Vec2& c : dem::place_primaries_at_random(q.domain, r)) {
    dem.add_primary(c.x(), c.y(), 0.5e-6, 1200, 0, 0);
  }
  flow::Grid grid{12, 6, length, width};
  flow::Boundaries bc{flow::Boundary::Periodic, flow::Boundary::Periodic, flow::Boundary::Symmetry,
                      flow::Boundary::Symmetry};
  flow::PorousFlowSolver solver(grid, {607, 2.4e-4}, bc);
  solver.set_pressure_gradient(0);
  CoupledFlowParameters cp;
  cp.thickness_m = q.domain.thickness_m;
  auto flow = std::make_unique<CoupledFlow>(std::move(solver), CellGrid{12, 6, length, width}, cp);
  CoupledFlow* f = flow.get();
  f->start(dem.primaries());
  dem.set_fluid(std::move(flow));
  dem.set_drag(drag::make_drag_law("gidaspow", {607, 2.4e-4}));
  dem.initialise();
  f->prime(dem.primaries());

  Real mass = 0;
  for (const Real m : dem.bodies().mass_kg) mass += m;
  const Real p0 = dem.linear_momentum_kg_m_per_s().x();
  const Real f0 = f->fluid_momentum_x_kg_m_per_s();
  const Real dt_f = 1e-7;
  const int steps = 20;
  for (int s = 1; s <= steps; ++s) {
    dem.advance_to(s * dt_f);
    f->fluid_step(dem.primaries(), dt_f);
  }
  const Real time = steps * dt_f;
  const Real particle_gain = dem.linear_momentum_kg_m_per_s().x() - p0;
  const Real drag_impulse = particle_gain - mass * g * time;  // what the fluid exerted
  const Real fluid_gain = f->fluid_momentum_x_kg_m_per_s() - f0;
  ASSERT_LT(drag_impulse, 0);  // the fluid held the cloud back
  EXPECT_GT(std::abs(drag_impulse), 0.3 * mass * g * time);  // and the exchange is not small
  // The impulse handed to the fluid is the drag's share of the kicks: round-off.
  EXPECT_NEAR(f->deposited_impulse_N_s().x(), drag_impulse, 1e-10 * std::abs(drag_impulse));
  // The fluid's momentum grew by that amount, to the SIMPLE tolerance.
  EXPECT_NEAR(fluid_gain, -drag_impulse, 1e-5 * std::abs(drag_impulse));
}

}  // namespace
}  // namespace afloc::coupling
