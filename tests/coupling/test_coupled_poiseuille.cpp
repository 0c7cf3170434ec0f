// The coupled loop's flow: with no particles the developed flow is the laminar half-channel
// profile u = 1.5 U (1 - (s/W)^2) (to the grid's second-order error), and with primaries in
// one-way coupling the pressure-gradient control holds the bulk velocity within 0.1 %.
#include <gtest/gtest.h>

#include <cmath>

#include "coupling/coupled_flow.hpp"
#include "dem/dem_system.hpp"
#include "dem/placement.hpp"
#include "drag/drag_law.hpp"

namespace afloc::coupling {
namespace {

constexpr Real kLength = 120e-6, kWidth = 60e-6, kBulk = 0.75;

std::unique_ptr<CoupledFlow> make_flow(int nx, int ny, CouplingMode mode) {
  flow::Grid grid{nx, ny, kLength, kWidth};
  flow::PorousFlowSolver solver(grid, {607, 2.4e-4}, flow::Boundaries{});
  solver.set_bulk_velocity(kBulk);
  CoupledFlowParameters cp;
  cp.mode = mode;
  return std::make_unique<CoupledFlow>(std::move(solver), CellGrid{nx, ny, kLength, kWidth}, cp);
}

TEST(CoupledPoiseuille, DevelopedFlowWithoutParticlesIsTheLaminarProfile) {
  auto f = make_flow(24, 12, CouplingMode::two_way);
  dem::PrimaryStore none;
  f->start(none);
  Real err2 = 0, ref2 = 0;
  for (int j = 0; j < 12; ++j) {
    const Real y = (j + 0.5) * kWidth / 12, s = (kWidth - y) / kWidth;
    const Real exact = 1.5 * kBulk * (1 - s * s);
    const Real got = f->velocity_at(10e-6, y);
    err2 += (got - exact) * (got - exact);
    ref2 += exact * exact;
  }
  // second-order FV error at 12 cells across: about (1/12)^2 / 8 ~ 1e-3 of the profile
  EXPECT_LT(std::sqrt(err2 / ref2), 3e-3);
  EXPECT_NEAR(f->solver().bulk_velocity(), kBulk, 1e-9);
  // the driving gradient of Poiseuille flow in a half channel, 3 mu U / W^2
  EXPECT_NEAR(f->solver().pressure_gradient(), 3 * 2.4e-4 * kBulk / (kWidth * kWidth),
              5e-3 * 3 * 2.4e-4 * kBulk / (kWidth * kWidth));
}

TEST(CoupledPoiseuille, BulkVelocityHeldWithinATenthOfAPercentWithParticles) {
  dem::DemParameters q;
  q.domain.length_m = kLength;
  q.domain.width_m = kWidth;
  q.contact.normal_damping_ratio = dem::damping_ratio_from_restitution(0.5);
  dem::DemSystem dem(q);
  dem::PlacementRequest r;
  r.count = 400;
  r.radius_m = 0.5e-6;
  for (const Vec2& c : dem::place_primaries_at_random(q.domain, r)) {
    dem.add_primary(c.x(), c.y(), 0.5e-6, 1200, 0, 0);  // at rest: strongly dragged
  }
  auto flow = make_flow(24, 12, CouplingMode::one_way);
  CoupledFlow* f = flow.get();
  f->start(dem.primaries());
  dem.set_fluid(std::move(flow));
  dem.set_drag(drag::make_drag_law("gidaspow", {607, 2.4e-4}));
  dem.initialise();
  f->prime(dem.primaries());
  for (int s = 1; s <= 10; ++s) {
    dem.advance_to(s * 1e-7);
    f->fluid_step(dem.primaries(), 1e-7);
    EXPECT_NEAR(f->solver().bulk_velocity(), kBulk, 1e-3 * kBulk) << "fluid step " << s;
  }
}

}  // namespace
}  // namespace afloc::coupling
