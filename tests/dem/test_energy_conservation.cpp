// With e = 1 and no friction the contact law is conservative; velocity Verlet then keeps the
// total energy (kinetic + spring potential) within an O(dt^2) band: halving the step divides
// the largest energy error by four (observed order within 0.25 of 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dem/placement.hpp"
#include "dem_test_scene.hpp"

namespace afloc::dem {
namespace {

Real spring_energy(const DemSystem& dem) {
  const auto& p = dem.primaries();
  const Real k = dem.parameters().contact.normal_stiffness_N_per_m;
  Real e = 0;
  for (const auto& c : dem.contacts().candidates()) {
    const Real dx = dem.domain().min_image_dx(p.x_m[c.i] - p.x_m[c.j]);
    const Real dy = p.y_m[c.i] - p.y_m[c.j];
    const Real overlap = p.radius_m[c.i] + p.radius_m[c.j] - std::sqrt(dx * dx + dy * dy);
    if (overlap > 0) e += 0.5 * k * overlap * overlap;
  }
  for (Index i = 0; i < p.size(); ++i) {
    const Real lo = p.radius_m[i] - p.y_m[i];
    const Real hi = p.y_m[i] + p.radius_m[i] - dem.domain().width_m;
    if (lo > 0) e += 0.5 * k * lo * lo;
    if (hi > 0) e += 0.5 * k * hi * hi;
  }
  return e;
}

// Three primaries on one line in a periodic box with the wall below and a wall above out of
// reach: repeated head-on elastic collisions (including across the seam). One-dimensional, so
// the trajectories at different steps stay close and the error band is a clean O(dt^2).
Real largest_energy_error(Real dt, Real duration, std::uint64_t* collisions) {
  DemParameters q = testing::frictionless_parameters(1.0, dt);
  q.domain.length_m = 12e-6;
  q.domain.width_m = 8e-6;
  q.domain.upper = BoundaryKind::wall;
  DemSystem dem(q);
  dem.add_primary(2e-6, 4e-6, testing::kRadius, testing::kDensity, 0.3, 0);
  dem.add_primary(6e-6, 4e-6, testing::kRadius, testing::kDensity, -0.1, 0);
  dem.add_primary(9e-6, 4e-6, testing::kRadius, testing::kDensity, 0.05, 0);
  dem.initialise();
  const Real e0 = dem.kinetic_energy_J() + spring_energy(dem);
  Real worst = 0;
  const auto n = static_cast<long>(std::llround(duration / dt));
  for (long s = 0; s < n; ++s) {
    dem.step(dt);
    worst = std::max(worst, std::abs(dem.kinetic_energy_J() + spring_energy(dem) - e0) / e0);
  }
  *collisions = dem.counters().collisions;
  return worst;
}

// A 2D gas of 30 primaries: the energy stays in a narrow band with no drift over many
// collisions with each other, the walls and across the seam.
Real gas_energy_drift(Real dt, Real duration, std::uint64_t* collisions) {
  DemParameters q = testing::frictionless_parameters(1.0, dt);
  q.domain.length_m = 12e-6;
  q.domain.width_m = 8e-6;
  q.domain.upper = BoundaryKind::wall;
  DemSystem dem(q);
  PlacementRequest r;
  r.count = 30;
  r.radius_m = testing::kRadius;
  r.seed = 7;
  SeededUniform u(11);
  for (const Vec2& c : place_primaries_at_random(q.domain, r)) {
    dem.add_primary(c.x(), c.y(), testing::kRadius, testing::kDensity, 2 * (u.next() - 0.5),
                    2 * (u.next() - 0.5));
  }
  dem.initialise();
  const Real e0 = dem.kinetic_energy_J() + spring_energy(dem);
  dem.advance_to(duration);
  *collisions = dem.counters().collisions;
  return std::abs(dem.kinetic_energy_J() + spring_energy(dem) - e0) / e0;
}

TEST(EnergyConservation, ElasticHeadOnCollisionsKeepEnergyAtSecondOrder) {
  const Real duration = 1e-4;  // several collisions of each pair
  std::uint64_t c1 = 0, c2 = 0, c3 = 0;
  const Real err1 = largest_energy_error(4e-10, duration, &c1);
  const Real err2 = largest_energy_error(2e-10, duration, &c2);
  const Real err3 = largest_energy_error(1e-10, duration, &c3);
  EXPECT_GE(c1, 4u);
  EXPECT_EQ(c1, c2);
  EXPECT_EQ(c2, c3);
  std::printf("1D energy band at 4e-10, 2e-10, 1e-10 s: %.3e %.3e %.3e\n", err1, err2, err3);
  EXPECT_NEAR(std::log2(err1 / err2), 2.0, 0.25);
  EXPECT_NEAR(std::log2(err2 / err3), 2.0, 0.25);
}

TEST(EnergyConservation, ElasticGasHasNoEnergyDrift) {
  std::uint64_t collisions = 0;
  const Real early = gas_energy_drift(1e-10, 2e-6, &collisions);
  const Real drift = gas_energy_drift(1e-10, 2e-5, &collisions);
  EXPECT_GT(collisions, 200u);
  // The energy error during a contact at this step is below 1e-2 (1D test); with no drift the
  // error after hundreds of collisions stays inside that band, not ten times the early error.
  std::printf("gas: %llu collisions, energy change %.3e\n", static_cast<unsigned long long>(collisions), drift);
  EXPECT_LT(drift, 1e-2);
  EXPECT_LT(drift, 10 * std::max(early, 1e-4));
}

}  // namespace
}  // namespace afloc::dem
