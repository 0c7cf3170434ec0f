// Normal impacts against the closed form of the linear spring-dashpot (Table 1):
//   e = exp(-pi zeta / sqrt(1 - zeta^2)),  t_c = pi / (omega_0 sqrt(1 - zeta^2)),
// with omega_0 = sqrt(k / m_eff), m_eff = m/2 for two primaries and m for a primary on the
// wall (an infinite-mass, infinite-diameter sphere). The contact ends when the overlap
// returns to zero.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_scene.hpp"

namespace afloc::dem {
namespace {

using testing::frictionless_parameters;
using testing::kRadius;

struct Impact {
  Real restitution;
  Real duration_s;
};

constexpr Real kApproach = 0.01;  // m/s, the relative speed of shear-driven collisions

Impact pair_impact(Real e, Real dt) {
  DemSystem dem(frictionless_parameters(e, dt));
  const Real gap = 1e-9;
  dem.add_primary(10e-6, 10e-6, kRadius, testing::kDensity, 0.5 * kApproach, 0);
  dem.add_primary(10e-6 + 2 * kRadius + gap, 10e-6, kRadius, testing::kDensity, -0.5 * kApproach, 0);
  dem.initialise();
  int steps_touching = 0;
  bool started = false;
  for (int s = 0; s < 2000000; ++s) {
    dem.step(dt);
    const bool touching = dem.counters().touching > 0;
    if (touching) {
      started = true;
      ++steps_touching;
    } else if (started) {
      break;
    }
  }
  const auto& b = dem.bodies();
  const Real v_after = b.vx_m_per_s[1] - b.vx_m_per_s[0];
  return {v_after / kApproach, steps_touching * dt};
}

Impact wall_impact(Real e, Real dt) {
  DemSystem dem(frictionless_parameters(e, dt));
  dem.add_primary(10e-6, kRadius + 1e-9, kRadius, testing::kDensity, 0, -kApproach);
  dem.initialise();
  int steps_touching = 0;
  bool started = false;
  for (int s = 0; s < 2000000; ++s) {
    dem.step(dt);
    const bool touching = dem.primaries().wall_touching[0] != 0;
    if (touching) {
      started = true;
      ++steps_touching;
    } else if (started) {
      break;
    }
  }
  return {dem.bodies().vy_m_per_s[0] / kApproach, steps_touching * dt};
}

class NormalImpact : public ::testing::TestWithParam<Real> {};

TEST_P(NormalImpact, PairMatchesClosedForm) {
  const Real e = GetParam();
  const Real zeta = damping_ratio_from_restitution(e);
  const Real m_eff = testing::primary_mass() / 2;
  const Real t_c = contact_duration_s(testing::kStiffness, m_eff, zeta);
  const Real dt = t_c / 1000;
  const Impact got = pair_impact(e, dt);
  // Second-order error in dt/t_c (see the convergence test): about 2e-7 here.
  EXPECT_NEAR(got.restitution, e, 1e-5) << "e = " << e;
  // The duration is counted in whole steps: +-1 step.
  EXPECT_NEAR(got.duration_s, t_c, 1.5 * dt) << "e = " << e;
}

TEST_P(NormalImpact, WallMatchesClosedForm) {
  const Real e = GetParam();
  const Real zeta = damping_ratio_from_restitution(e);
  const Real t_c = contact_duration_s(testing::kStiffness, testing::primary_mass(), zeta);
  const Real dt = t_c / 1000;
  const Impact got = wall_impact(e, dt);
  EXPECT_NEAR(got.restitution, e, 1e-5) << "e = " << e;
  EXPECT_NEAR(got.duration_s, t_c, 1.5 * dt) << "e = " << e;
}

INSTANTIATE_TEST_SUITE_P(RestitutionRange, NormalImpact,
                         ::testing::Values(0.1, 0.3, 0.5, 0.7, 0.9));

TEST(NormalImpact, RestitutionErrorFallsAtSecondOrderInTheTimeStep) {
  // Damping sees the predicted end-of-step velocity, so the error is O(dt^2): halving the
  // step divides it by four (observed order within 0.25 of 2).
  const Real e = 0.5;
  const Real t_c = contact_duration_s(testing::kStiffness, testing::primary_mass() / 2,
                                      damping_ratio_from_restitution(e));
  const Real e1 = std::abs(pair_impact(e, t_c / 50).restitution - e);
  const Real e2 = std::abs(pair_impact(e, t_c / 100).restitution - e);
  const Real e3 = std::abs(pair_impact(e, t_c / 200).restitution - e);
  const Real order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  EXPECT_NEAR(order12, 2.0, 0.25);
  EXPECT_NEAR(order23, 2.0, 0.25);
  std::printf("restitution error at t_c/50, /100, /200: %.3e %.3e %.3e\n", e1, e2, e3);
}

TEST(NormalImpact, TableTwoScalesMatchThePhysicsNotes) {
  // Notes: damping 2.16e-7 N s/m for e = 0.5 and m_eff = m/2; contact 2.0e-9 s.
  const Real m = testing::primary_mass();
  EXPECT_NEAR(m, 6.283e-16, 1e-19);
  LinearSpringDashpot law;
  law.normal_stiffness_N_per_m = 800;
  law.normal_damping_ratio = damping_ratio_from_restitution(0.5);
  EXPECT_NEAR(law.normal_damping(m / 2), 2.16e-7, 0.005e-7);
  EXPECT_NEAR(contact_duration_s(800, m / 2, law.normal_damping_ratio), 2.0e-9, 0.02e-9);
}

TEST(NormalImpact, SymmetryPlaneIsPerfectlyElastic) {
  const Real dt = 1e-12;
  DemParameters q = frictionless_parameters(0.5, dt);
  DemSystem dem(q);
  dem.add_primary(10e-6, q.domain.width_m - kRadius - 1e-10, kRadius, testing::kDensity, 0, kApproach);
  dem.initialise();
  for (int s = 0; s < 20000; ++s) dem.step(dt);
  // Undamped spring, time-reversible integrator: the rebound speed equals the approach speed
  // to the integrator's O(dt^2) energy error.
  EXPECT_NEAR(dem.bodies().vy_m_per_s[0], -kApproach, 1e-6 * kApproach);
}

}  // namespace
}  // namespace afloc::dem
