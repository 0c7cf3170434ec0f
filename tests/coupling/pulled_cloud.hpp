#pragma once
// The scene of the momentum-exchange tests: a cloud of 40 primaries pulled by a body force
// (2e4 m/s^2 along x, on the particles only) through still fluid between two symmetry planes,
// with no driving gradient, so that nothing but the drag acts on the fluid. run_cloud advances
// it with fluid steps of dt_f to end_s and returns the momentum balance of the x components.
#include <cmath>
#include <memory>

#include "coupling/coupled_flow.hpp"
#include "dem/dem_system.hpp"
#include "dem/placement.hpp"
#include "drag/drag_law.hpp"

namespace afloc::coupling::testing {

struct Exchanged {
  Real drag_impulse;  ///< what the fluid's drag gave the particles, N s
  Real deposited;     ///< the impulses J handed to the fluid
  Real correction;    ///< the semi-implicit corrections handed to the fluid
  Real fluid_gain;    ///< the fluid's x-momentum change
  Real pull;          ///< the body force's impulse on the particles, m g t
};

// A still fluid between two symmetry planes (periodic along x, no driving gradient) on nx x ny
// cells over the DEM's domain, with Gidaspow drag, coupled two-way with the given exchange; the
// DEM initialised and the exchange primed. Returns the flow, which the DEM owns.
inline CoupledFlow* attach_still_fluid(dem::DemSystem& dem, ExchangeScheme scheme, int nx, int ny) {
  const Real length = dem.domain().length_m, width = dem.domain().width_m;
  flow::Grid grid{nx, ny, length, width};
  flow::Boundaries bc{flow::Boundary::Periodic, flow::Boundary::Periodic, flow::Boundary::Symmetry,
                      flow::Boundary::Symmetry};
  flow::PorousFlowSolver solver(grid, {607, 2.4e-4}, bc);
  solver.set_pressure_gradient(0);
  CoupledFlowParameters cp;
  cp.thickness_m = dem.domain().thickness_m;
  cp.exchange = scheme;
  auto flow = std::make_unique<CoupledFlow>(std::move(solver), CellGrid{nx, ny, length, width}, cp);
  CoupledFlow* f = flow.get();
  if (scheme == ExchangeScheme::semi_implicit) {
    f->attach_exchange_inputs(dem.bodies(), drag::make_drag_law("gidaspow", {607, 2.4e-4}));
  }
  f->start(dem.primaries());
  dem.set_fluid(std::move(flow));
  dem.set_drag(drag::make_drag_law("gidaspow", {607, 2.4e-4}));
  dem.initialise();
  f->prime(dem.primaries());
  return f;
}

// The DEM side of these scenes: a periodic strip between two symmetry planes, e = 0.5.
inline dem::DemParameters strip_between_symmetry_planes(Real length_m, Real width_m) {
  dem::DemParameters q;
  q.domain.length_m = length_m;
  q.domain.width_m = width_m;
  q.domain.lower = dem::BoundaryKind::symmetry;
  q.domain.upper = dem::BoundaryKind::symmetry;
  q.contact.normal_damping_ratio = dem::damping_ratio_from_restitution(0.5);
  return q;
}

inline Exchanged run_cloud(ExchangeScheme scheme, Real dt_f, Real end_s) {
  const Real length = 60e-6, width = 30e-6, g = 2e4;
  dem::DemParameters q = strip_between_symmetry_planes(length, width);
  q.gravity_m_per_s2 = Vec2(g, 0);  // on the particles only
  dem::DemSystem dem(q);
  dem::PlacementRequest r;
  r.count = 40;
  r.radius_m = 0.5e-6;
  r.seed = 9;
  for (const Vec2& c : dem::place_primaries_at_random(q.domain, r)) {
    dem.add_primary(c.x(), c.y(), 0.5e-6, 1200, 0, 0);
  }
  CoupledFlow* f = attach_still_fluid(dem, scheme, 12, 6);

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
  const Real pull = mass * g * steps * dt_f;
  return {particle_gain - pull, f->deposited_impulse_N_s().x(), f->exchange_correction_N_s().x(),
          f->fluid_momentum_x_kg_m_per_s() - f0, pull};
}

}  // namespace afloc::coupling::testing
