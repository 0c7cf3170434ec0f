// A collision across the periodic seam is the same collision as in the interior: the
// post-collision velocities agree to round-off.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_scene.hpp"

namespace afloc::dem {
namespace {

using testing::kRadius;

struct After {
  Real v0x, v0y, v1x, v1y, w0, w1;
};

After collide(Real x_centre, Real dt) {
  DemParameters q = testing::frictionless_parameters(0.5, dt);
  q.contact.tangential = true;
  q.contact.friction_coefficient = 0.64;
  q.contact.tangential_stiffness_N_per_m = Real(2) / 7 * testing::kStiffness;
  q.contact.tangential_damping_ratio = q.contact.normal_damping_ratio;
  DemSystem dem(q);
  // Oblique approach: centres 0.1 nm short of touching along a line at 17 degrees to x.
  const Real angle = 17.0 * kPi / 180, half = kRadius + 0.05e-9;
  const Real hx = half * std::cos(angle), hy = half * std::sin(angle);
  dem.add_primary(x_centre - hx, 10e-6 - hy, kRadius, testing::kDensity, 0.005, 0.001);
  dem.add_primary(x_centre + hx, 10e-6 + hy, kRadius, testing::kDensity, -0.005, -0.001);
  dem.initialise();
  for (int s = 0; s < 3000; ++s) dem.step(dt);
  EXPECT_EQ(dem.counters().collisions, 1u);
  const auto& b = dem.bodies();
  return {b.vx_m_per_s[0], b.vy_m_per_s[0], b.vx_m_per_s[1], b.vy_m_per_s[1],
          b.omega_rad_per_s[0], b.omega_rad_per_s[1]};
}

TEST(PeriodicContact, SeamCollisionEqualsInteriorCollision) {
  const Real dt = 1e-11;
  const After interior = collide(20e-6, dt);
  const After seam = collide(0.0, dt);  // primary 0 starts at x < 0, wrapped to near L
  // Positions near L = 4e-5 m carry a round-off of ulp(L) = 7e-21 m per step; over the 3000
  // steps that is ~2e-17 m against overlaps of ~1e-10 m: a relative 2e-7 at most.
  const Real tol = 2e-7 * 0.005;
  EXPECT_NEAR(seam.v0x, interior.v0x, tol);
  EXPECT_NEAR(seam.v0y, interior.v0y, tol);
  EXPECT_NEAR(seam.v1x, interior.v1x, tol);
  EXPECT_NEAR(seam.v1y, interior.v1y, tol);
  EXPECT_NEAR(seam.w0, interior.w0, 2e-7 * std::abs(interior.w0));
  EXPECT_NEAR(seam.w1, interior.w1, 2e-7 * std::abs(interior.w1));
  // and the collision did change the velocities (it is not a miss)
  EXPECT_LT(interior.v0x, 0.004);
}

}  // namespace
}  // namespace afloc::dem
