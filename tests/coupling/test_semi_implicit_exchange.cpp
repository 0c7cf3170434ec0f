// The semi-implicit exchange (docs/coupling.md): what it conserves, exactly, and how its mismatch
// with the particles falls with the fluid step. The scene of test_momentum_exchange.cpp: a cloud of
// primaries pulled by a body force through still fluid (symmetry planes, no driving gradient).
// Per fluid step the fluid receives the drag impulse J of the step plus the correction
// K_eff dt ((u^{n+1} - u^n) - (v^{n+1} - v^n)); the corrections' sum is the particle-fluid momentum
// mismatch, and it telescopes to K_eff dt times the change of the slip: first order in dt_f.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/coupled_flow.hpp"
#include "dem/dem_system.hpp"
#include "dem/placement.hpp"
#include "drag/drag_law.hpp"

namespace afloc::coupling {
namespace {

struct Exchanged {
  Real drag_impulse;  ///< what the fluid's drag gave the particles, N s
  Real deposited;     ///< the impulses J handed to the fluid
  Real correction;    ///< the semi-implicit corrections handed to the fluid
  Real fluid_gain;    ///< the fluid's x-momentum change
};

Exchanged run_cloud(ExchangeScheme scheme, Real dt_f, Real end_s) {
  const Real length = 60e-6, width = 30e-6, g = 2e4;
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
  cp.exchange = scheme;
  auto flow = std::make_unique<CoupledFlow>(std::move(solver), CellGrid{12, 6, length, width}, cp);
  CoupledFlow* f = flow.get();
  if (scheme == ExchangeScheme::semi_implicit) {
    f->attach_exchange_inputs(dem.bodies(), drag::make_drag_law("gidaspow", {607, 2.4e-4}));
  }
  f->start(dem.primaries());
  dem.set_fluid(std::move(flow));
  dem.set_drag(drag::make_drag_law("gidaspow", {607, 2.4e-4}));
  dem.initialise();
  f->prime(dem.primaries());

  Real mass = 0;
  for (const Real m : dem.bodies().mass_kg) mass += m;
  const Real p0 = dem.linear_momentum_kg_m_per_s().x();
  const Real f0 = f->fluid_momentum_x_kg_m_per_s();
  const int steps = static_cast<int>(std::lround(end_s / dt_f));
  for (int s = 1; s <= steps; ++s) {
    dem.advance_to(s * dt_f);
    f->fluid_step(dem.primaries(), dt_f);
  }
  const Real particle_gain = dem.linear_momentum_kg_m_per_s().x() - p0;
  return {particle_gain - mass * g * steps * dt_f, f->deposited_impulse_N_s().x(),
          f->exchange_correction_N_s().x(), f->fluid_momentum_x_kg_m_per_s() - f0};
}

// Exactly conserved: the particles' drag impulse is what is deposited (round-off), and the fluid's
// momentum changes by minus the deposit plus the corrections (to the SIMPLE tolerance, as for the
// explicit exchange). The correction is the whole particle-fluid mismatch, and it is not negligible
// at this step (so the accounting above is not trivially the explicit one).
TEST(SemiImplicitExchange, FluidReceivesTheImpulsePlusTheStatedCorrection) {
  const Exchanged e = run_cloud(ExchangeScheme::semi_implicit, 1e-7, 2e-6);
  ASSERT_LT(e.drag_impulse, 0);
  EXPECT_NEAR(e.deposited, e.drag_impulse, 1e-10 * std::abs(e.drag_impulse));
  EXPECT_NEAR(e.fluid_gain, -(e.deposited + e.correction), 1e-5 * std::abs(e.drag_impulse));
  EXPECT_GT(std::abs(e.correction), 1e-3 * std::abs(e.drag_impulse));
}

// The mismatch (the corrections' sum) over a fixed time falls at first order in dt_f: halving the
// fluid step halves it (observed order within 0.15 of 1 on both halvings).
TEST(SemiImplicitExchange, MismatchFallsAtFirstOrderInTheFluidStep) {
  const Real end = 1.6e-6;
  const Real m1 = run_cloud(ExchangeScheme::semi_implicit, 4e-8, end).correction;
  const Real m2 = run_cloud(ExchangeScheme::semi_implicit, 2e-8, end).correction;
  const Real m3 = run_cloud(ExchangeScheme::semi_implicit, 1e-8, end).correction;
  const Real order1 = std::log2(m1 / m2), order2 = std::log2(m2 / m3);
  EXPECT_NEAR(order1, 1, 0.15) << m1 << " " << m2 << " " << m3;
  EXPECT_NEAR(order2, 1, 0.15) << m1 << " " << m2 << " " << m3;
}

// The explicit scheme has no correction (its exact conservation is test_momentum_exchange.cpp).
TEST(SemiImplicitExchange, ExplicitSchemeHasNoCorrection) {
  const Exchanged e = run_cloud(ExchangeScheme::explicit_impulse, 1e-7, 5e-7);
  EXPECT_EQ(e.correction, 0);
  EXPECT_NEAR(e.fluid_gain, -e.deposited, 1e-5 * std::abs(e.drag_impulse));
}

}  // namespace
}  // namespace afloc::coupling
