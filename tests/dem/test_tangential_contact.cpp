// Tangential contact (Table 1 with history and the Coulomb limit) against closed forms.
//
// Oblique impact on the wall of a solid sphere (I = 2/5 m R^2), incidence speeds v_n, v_t:
// * Sticking (e = 1, no damping): with k_t = 2/7 k_n the contact-point tangential motion
//   oscillates at the normal frequency, |F_t| / F_n = (2/7) v_t / v_n stays constant, and if it
//   is below mu the contact point's tangential velocity is exactly reversed at separation.
// * Gross sliding (v_t large, e = 1 so that the normal force never turns attractive): the
//   tangential impulse is mu times the normal impulse, dv_t = -2 mu v_n, omega R = 5 mu v_n.
//   (With damping the Coulomb limit mu max(F_n, 0) integrates to more than mu times the net
//   normal impulse, which includes the attractive tail; docs/model.md.)
// Sphere sliding on the wall under gravity: v = v0 - mu g t until v = omega R at
// t* = 2 v0 / (7 mu g); it then rolls at 5/7 v0.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_scene.hpp"

namespace afloc::dem {
namespace {

using testing::kRadius;

DemParameters frictional(Real e, Real mu, Real dt) {
  DemParameters q = testing::frictionless_parameters(e, dt);
  q.contact.tangential = true;
  q.contact.friction_coefficient = mu;
  q.contact.tangential_stiffness_N_per_m = Real(2) / 7 * testing::kStiffness;
  q.contact.tangential_damping_ratio = q.contact.normal_damping_ratio;
  return q;
}

struct Rebound {
  Real vt, vn, omega;
};

// Sphere hits the lower wall: approach (vt, -vn), returns the state after separation.
Rebound oblique_wall_impact(Real e, Real mu, Real vt, Real vn, Real dt) {
  DemSystem dem(frictional(e, mu, dt));
  dem.add_primary(10e-6, kRadius + 1e-10, kRadius, testing::kDensity, vt, -vn);
  dem.initialise();
  bool started = false;
  for (int s = 0; s < 10000000; ++s) {
    dem.step(dt);
    const bool touching = dem.primaries().wall_touching[0] != 0;
    if (touching) started = true;
    if (started && !touching) break;
  }
  const auto& b = dem.bodies();
  return {b.vx_m_per_s[0], b.vy_m_per_s[0], b.omega_rad_per_s[0]};
}

TEST(TangentialContact, StickingImpactReversesTheContactPointVelocity) {
  const Real vn = 0.01, vt = 0.005, mu = 0.64;  // (2/7) vt / vn = 0.143 < mu: sticks
  const Real dt = 2e-12;                        // t_c / 1400
  const Rebound r = oblique_wall_impact(1.0, mu, vt, vn, dt);
  // Contact point of the sphere on the lower wall is at -R n = (0, -R): its velocity is
  // v_x + omega R (omega positive anticlockwise).
  const Real vc_before = vt;
  const Real vc_after = r.vt + r.omega * kRadius;
  EXPECT_NEAR(vc_after, -vc_before, 2e-3 * vt);
  EXPECT_NEAR(r.vn, vn, 1e-6 * vn);  // e = 1 normal rebound
  // The tangential impulse is -2 m_t v_c,0 with m_t = 2/7 m, so v_t' = v_t - (4/7) v_c,0.
  EXPECT_NEAR(r.vt, vt - Real(2) / 7 * 2 * vt, 2e-3 * vt);
}

TEST(TangentialContact, GrossSlidingImpulseIsMuTimesTheNormalImpulse) {
  const Real e = 1.0, mu = 0.64, vn = 0.01, vt = 0.2;  // vt >> 3.5 mu (1+e) vn = 0.045
  const Real dt = 2e-12;
  const Rebound r = oblique_wall_impact(e, mu, vt, vn, dt);
  const Real normal_impulse_per_mass = r.vn + vn;  // (1 + e) vn, measured
  EXPECT_NEAR(r.vn / vn, e, 1e-6);
  EXPECT_NEAR(vt - r.vt, mu * normal_impulse_per_mass, 1e-3 * mu * normal_impulse_per_mass);
  EXPECT_NEAR(-r.omega * kRadius, 2.5 * mu * normal_impulse_per_mass,
              1e-3 * 2.5 * mu * normal_impulse_per_mass);
}

TEST(TangentialContact, SlidingSphereSpinsUpUntilItRolls) {
  const Real g = 1e4;  // m/s^2, strong so that the sliding phase is short
  const Real mu = 0.64, v0 = 1e-3, dt = 1e-10;
  DemParameters q = frictional(0.5, mu, dt);
  q.gravity_m_per_s2 = Vec2(0, -g);
  DemSystem dem(q);
  const Real m = testing::primary_mass();
  const Real sag = m * g / testing::kStiffness;  // static overlap
  dem.add_primary(10e-6, kRadius - sag, kRadius, testing::kDensity, v0, 0);
  dem.initialise();
  const Real t_roll = 2 * v0 / (7 * mu * g);
  // Mid-way through sliding: v = v0 - mu g t exactly (kinetic friction).
  const Real t_half = 0.5 * t_roll;
  dem.advance_to(t_half);
  EXPECT_NEAR(dem.bodies().vx_m_per_s[0], v0 - mu * g * t_half, 1e-3 * v0);
  EXPECT_NEAR(-dem.bodies().omega_rad_per_s[0] * kRadius, 2.5 * mu * g * t_half, 1e-3 * v0);
  // Well after t*: rolling without slip at 5/7 v0.
  dem.advance_to(3 * t_roll);
  const Real v = dem.bodies().vx_m_per_s[0];
  const Real w = dem.bodies().omega_rad_per_s[0];
  EXPECT_NEAR(v, Real(5) / 7 * v0, 2e-3 * v0);
  EXPECT_NEAR(v + w * kRadius, 0, 2e-3 * v0);  // contact point at rest
}

}  // namespace
}  // namespace afloc::dem
