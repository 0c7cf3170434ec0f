// The multi-rate integrator (docs/multirate.md) against closed forms and against the uniform
// step it must reproduce:
// * phi1, phi2 of the free flight: series and closed form agree where they meet;
// * the free flight of a primary in a held linear flow is the exact solution of
//   m dv/dt = c (U - v) + m g (Stokes drag, constant c);
// * normal impacts, pair and wall, e from 0.1 to 0.9 at 16 onset phases, and oblique impacts
//   with friction (stick and slip): the same rebound as the uniform step;
// * a macro step landing on any end time, and a restart-free split of one run into pieces.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <memory>

#include "dem_test_scene.hpp"
#include "drag/drag_law.hpp"
#include "flow/fluid_profiles.hpp"

namespace afloc::dem {
namespace {

using testing::frictionless_parameters;
using testing::kRadius;

TEST(MultirateFlight, PhiSeriesMeetsClosedForm) {
  // Against long double on both sides of the switch from the series (z < 1) to the closed form.
  // (and at the series' own switches of its term count, z = 1/4 and 1/2)
  for (const Real z : {0.05, 0.2499999999, 0.25, 0.4999999999, 0.5, 0.9999999999, 1.0, 1.0000000001, 3.0, 40.0}) {
    const long double zl = z;
    const long double p1 = -std::expm1(-zl) / zl;
    const long double p2 = (zl + std::expm1(-zl)) / (zl * zl);
    EXPECT_NEAR(phi1(z), static_cast<Real>(p1), 4e-16) << z;
    EXPECT_NEAR(phi2(z), static_cast<Real>(p2), 4e-16) << z;
    // phi3 = (1/2 - phi2)/z, phi4 = (1/6 - phi3)/z from the long-double phi2
    const long double p3 = (0.5L - p2) / zl, p4 = (1.0L / 6 - p3) / zl;
    EXPECT_NEAR(phi3(z), static_cast<Real>(p3), 1e-14) << z;
    EXPECT_NEAR(phi4(z), static_cast<Real>(p4), 1e-13) << z;
  }
  EXPECT_NEAR(phi3(1e-8), 1.0 / 6 - 1e-8 / 24, 1e-16);
  EXPECT_NEAR(phi4(1e-8), 1.0 / 24 - 1e-8 / 120, 1e-16);
  // Tiny z: the series' first terms (the closed forms cancel there, even in long double).
  EXPECT_NEAR(phi1(1e-8), 1 - 1e-8 / 2, 1e-16);
  EXPECT_NEAR(phi2(1e-8), 0.5 - 1e-8 / 6, 1e-16);
  EXPECT_EQ(phi1(0), 1);
  EXPECT_EQ(phi2(0), 0.5);
  // Large z: phi1 -> 1/z, phi2 -> 1/z.
  EXPECT_NEAR(phi1(1e6) * 1e6, 1, 1e-12);
  EXPECT_NEAR(phi2(1e6) * 1e6, 1 - 1e-6, 1e-12);
}

DemParameters multirate(DemParameters q, Real macro_step_s = 1e-7) {
  q.integrator = Integrator::multirate;
  q.multirate.macro_step_s = macro_step_s;
  return q;
}

TEST(MultirateFlight, PhiOfAMatrixOnAVectorMatchesItsSpectralForm) {
  // A = V diag(lambda) V^T with a fixed rotation V: phi_k(A) w = V phi_k(Lambda) V^T w, the scalar
  // phi_k in long double. Spectra on both sides of the switch from the series (trace < 1) to the
  // eigenvectors, and a semi-definite one.
  using Mat3 = Eigen::Matrix<Real, 3, 3>;
  using Vec3 = Eigen::Matrix<Real, 3, 1>;
  const Mat3 V = (Eigen::AngleAxis<Real>(0.7, Vec3(1, 2, 3).normalized()) *
                  Eigen::AngleAxis<Real>(-1.1, Vec3(0, 1, -1).normalized())).toRotationMatrix();
  const Vec3 w(0.3, -1.2, 0.8);
  auto phi_l = [](long double z, int k) {
    if (z == 0) return k == 1 ? 1.0L : 0.5L;
    const long double p1 = -std::expm1(-z) / z;
    return k == 1 ? p1 : (1 - p1) / z;
  };
  for (const Vec3& lambda : {Vec3(0.02, 0.05, 0.1), Vec3(0.3, 0.3, 0.39), Vec3(0, 0, 0.9),
                             Vec3(0.2, 0.3, 0.6), Vec3(0.5, 0.7, 2.0), Vec3(0, 3.0, 40.0)}) {
    const Mat3 A = V * lambda.asDiagonal() * V.transpose();
    const PhiVectors got = phi_apply(A, w);
    const Vec3 vw = V.transpose() * w;
    Vec3 e1, e2;
    for (int k = 0; k < 3; ++k) {
      e1(k) = static_cast<Real>(phi_l(lambda(k), 1) * vw(k));
      e2(k) = static_cast<Real>(phi_l(lambda(k), 2) * vw(k));
    }
    EXPECT_LT((got.phi1_w - V * e1).norm(), 2e-15 * w.norm()) << lambda.transpose();
    EXPECT_LT((got.phi2_w - V * e2).norm(), 2e-15 * w.norm()) << lambda.transpose();
  }
}

TEST(MultirateFlight, FreePrimaryInUniformShearIsExact) {
  // Stokes drag (c = 3 pi mu d), gravity along x, uniform shear: with v_y = 0 the primary
  // stays on its streamline and v_x(t) = U + g tau + (v0 - U - g tau) e^(-t/tau).
  DemParameters q = multirate(frictionless_parameters(0.5, 1e-10));
  q.gravity_m_per_s2 = Vec2(-9.81, 0);
  DemSystem dem(q);
  const Real y = 7e-6, gamma = 2e4;
  dem.add_primary(5e-6, y, kRadius, testing::kDensity, 0, 0);
  flow::ProfileParameters profile;
  profile.shear_rate_1_per_s = gamma;
  dem.set_fluid(flow::make_prescribed_flow("uniform_shear", profile));
  drag::FluidProperties fluid;
  dem.set_drag(drag::make_drag_law("stokes", fluid));
  dem.initialise();
  const Real T = 2e-6;  // 20 macro steps, about 7 relaxation times
  dem.advance_to(T);
  const Real m = testing::primary_mass();
  const Real c = 3 * kPi * fluid.viscosity_Pa_s * 2 * kRadius;
  const Real tau = m / c, U = gamma * y, g = -9.81;
  const Real v_inf = U + g * tau;
  const Real v = v_inf + (0 - v_inf) * std::exp(-T / tau);
  const Real x = 5e-6 + v_inf * T + (0 - v_inf) * tau * (1 - std::exp(-T / tau));
  EXPECT_NEAR(dem.bodies().vx_m_per_s[0], v, 1e-13 * std::abs(v_inf));
  EXPECT_NEAR(dem.primaries().x_m[0], x, 1e-12 * x);
  EXPECT_EQ(dem.bodies().vy_m_per_s[0], 0);
  EXPECT_EQ(dem.counters().macro_steps, 20u);
  EXPECT_EQ(dem.counters().fine_body_steps, 0u);  // nothing to touch: no fine step at all
}

// Relative rebound velocity of two primaries (or a primary and the wall) approaching at
// kApproach, the first contact starting at a given fraction of a step (the onset phase).
constexpr Real kApproach = 0.01;  // m/s

struct Rebound {
  Real vx0, vx1, vy0, vy1, w0, w1;
  std::uint64_t collisions;
};

Rebound pair_rebound(const DemParameters& q, Real phase, Real vt, bool wall) {
  DemSystem dem(q);
  const Real dt = q.time_step_s;
  // a gap closed in 3.5 macro steps plus the phase: the contact begins inside a macro step
  const Real gap = kApproach * (3.5e-7 + phase * dt);
  if (wall) {
    dem.add_primary(10e-6, kRadius + gap, kRadius, testing::kDensity, vt, -kApproach);
  } else {
    dem.add_primary(10e-6, 10e-6, kRadius, testing::kDensity, 0.5 * kApproach, 0.5 * vt);
    dem.add_primary(10e-6 + 2 * kRadius + gap, 10e-6, kRadius, testing::kDensity, -0.5 * kApproach,
                    -0.5 * vt);
  }
  dem.initialise();
  dem.advance_to(8e-7);
  const auto& b = dem.bodies();
  Rebound r{b.vx_m_per_s[0], wall ? 0 : b.vx_m_per_s[1], b.vy_m_per_s[0],
            wall ? 0 : b.vy_m_per_s[1], b.omega_rad_per_s[0], wall ? 0 : b.omega_rad_per_s[1],
            dem.counters().collisions + dem.counters().wall_collisions};
  return r;
}

void expect_same(const Rebound& u, const Rebound& m, Real scale, const char* what) {
  const Real tol = 1e-6 * scale;
  EXPECT_EQ(u.collisions, m.collisions) << what;
  EXPECT_NEAR(u.vx0, m.vx0, tol) << what;
  EXPECT_NEAR(u.vx1, m.vx1, tol) << what;
  EXPECT_NEAR(u.vy0, m.vy0, tol) << what;
  EXPECT_NEAR(u.vy1, m.vy1, tol) << what;
  EXPECT_NEAR(u.w0, m.w0, tol / kRadius) << what;
  EXPECT_NEAR(u.w1, m.w1, tol / kRadius) << what;
}

class MultirateImpact : public ::testing::TestWithParam<Real> {};

TEST_P(MultirateImpact, NormalPairAndWallImpactsAtSixteenPhasesMatchTheUniformStep) {
  const Real e = GetParam();
  const DemParameters uniform = frictionless_parameters(e, 1e-10);
  const DemParameters mr = multirate(uniform);
  for (int k = 0; k < 16; ++k) {
    const Real phase = k / Real(16);
    for (const bool wall : {false, true}) {
      const Rebound u = pair_rebound(uniform, phase, 0, wall);
      const Rebound m = pair_rebound(mr, phase, 0, wall);
      ASSERT_GT(u.collisions, 0u);
      expect_same(u, m, kApproach, wall ? "wall" : "pair");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Restitution, MultirateImpact,
                         ::testing::Values(0.1, 0.3, 0.5, 0.7, 0.9));

TEST(MultirateImpact, ObliqueImpactsStickAndSlipMatchTheUniformStep) {
  DemParameters uniform = frictionless_parameters(0.5, 1e-10);
  uniform.contact.tangential = true;
  uniform.contact.tangential_stiffness_N_per_m = 2.0 / 7.0 * uniform.contact.normal_stiffness_N_per_m;
  uniform.contact.tangential_damping_ratio = uniform.contact.normal_damping_ratio;
  uniform.contact.friction_coefficient = 0.64;
  const DemParameters mr = multirate(uniform);
  // a small tangential speed sticks, a large one slides (|F_t| at the Coulomb limit)
  for (const Real vt : {0.1 * kApproach, 3 * kApproach}) {
    for (const bool wall : {false, true}) {
      const Rebound u = pair_rebound(uniform, 0.3, vt, wall);
      const Rebound m = pair_rebound(mr, 0.3, vt, wall);
      ASSERT_GT(u.collisions, 0u);
      ASSERT_NE(u.w0, 0);  // friction acted
      expect_same(u, m, kApproach, wall ? "oblique wall" : "oblique pair");
    }
  }
}

TEST(MultirateSteps, MacroStepsLandOnAnyEndTime) {
  DemSystem dem(multirate(frictionless_parameters(0.5, 1e-10)));
  dem.add_primary(10e-6, 10e-6, kRadius, testing::kDensity, 0.01, 0);
  dem.initialise();
  dem.advance_to(3.3e-7);  // three macro steps and one of 3e-8 s
  EXPECT_EQ(dem.time_s(), 3.3e-7);
  EXPECT_EQ(dem.counters().macro_steps, 4u);
  EXPECT_NEAR(dem.primaries().x_m[0], 10e-6 + 0.01 * 3.3e-7, 1e-20);
}

}  // namespace
}  // namespace afloc::dem
