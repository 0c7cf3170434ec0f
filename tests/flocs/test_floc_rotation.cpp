// A rigid floc in uniform shear u = gamma y rotates under the torque of the per-primary drag.
// For a dumbbell (two primaries at +-R along angle phi) with Stokes drag c (u - v) on each
// primary and its centre on a streamline, the force balance keeps the centre at the fluid
// velocity and Euler's equation reads
//   I dw/dt = sum r x c (u(y_p) - v_p) = -c 2 R^2 (w + gamma sin^2 phi),   dphi/dt = w,
// I = 2 (2/5 m R^2 + m R^2) (Eq 9). This ODE is integrated here independently by RK4 with a
// step 100 times finer than needed (its error is far below the tolerance); the DEM's
// velocity Verlet with predicted velocities is second order, error O((dt/tau)^2) ~ 1e-7 of
// the rotation for tau = I / (2 c R^2) = 3.9e-7 s: tolerance 1e-5 rad over the run.
// Without inertia (tau -> 0) the rotation is the quasi-static orbit cot phi = cot phi0 +
// gamma t; the inertial lag keeps the DEM within about gamma tau of it.
#include <gtest/gtest.h>

#include <cmath>

#include "drag/drag_law.hpp"
#include "flow/fluid_profiles.hpp"
#include "floc_test_scene.hpp"

namespace afloc::flocs {
namespace {

using namespace testing;

TEST(FlocRotation, DumbbellInUniformShearFollowsEulersEquationWithPerPrimaryDrag) {
  const Real gamma = 18750, phi0 = 2.0, y_c = 10e-6, t_end = 5e-5;
  const drag::FluidProperties fluid{607, 2.4e-4};
  dem::DemSystem dem(quiet_parameters());
  add_at(dem, chain(2, 20e-6, y_c, phi0));
  flow::ProfileParameters shear;
  shear.shear_rate_1_per_s = gamma;
  dem.set_fluid(flow::make_prescribed_flow("uniform_shear", shear));
  dem.set_drag(drag::make_drag_law("stokes", fluid));
  FlocState state;
  dem.initialise();
  state.bond_and_merge(dem, 0, 1);
  auto& B = dem.bodies();
  const Real w0 = -gamma * std::sin(phi0) * std::sin(phi0);  // quasi-static start
  B.vx_m_per_s[0] = B.vx_pred_m_per_s[0] = gamma * y_c;
  B.vy_m_per_s[0] = B.vy_pred_m_per_s[0] = 0;
  B.omega_rad_per_s[0] = B.omega_pred_rad_per_s[0] = w0;
  dem.compute_forces(dem.parameters().time_step_s);
  dem.advance_to(t_end);

  const Real m = primary_mass(), c = 3 * kPi * fluid.viscosity_Pa_s * 2 * kRadius;
  const Real inertia = 2 * (0.4 * m * kRadius * kRadius + m * kRadius * kRadius);
  EXPECT_NEAR(B.inertia_kg_m2[0], inertia, 16 * kEps * inertia);
  auto rhs = [&](Real phi, Real w) {
    return -c * 2 * kRadius * kRadius * (w + gamma * std::sin(phi) * std::sin(phi)) / inertia;
  };
  const Rotation ref = integrate_rotation_rk4(rhs, phi0, w0, t_end, 500000);
  const Real phi = ref.phi, w = ref.w;
  const Real phi_dem = phi0 + B.theta_rad[0];
  EXPECT_GT(phi0 - phi, 0.5);  // it turned by a good part of a radian
  EXPECT_NEAR(phi_dem, phi, 1e-5);
  EXPECT_NEAR(B.omega_rad_per_s[0], w, 1e-5 * gamma);
  // The centre stayed on its streamline.
  EXPECT_NEAR(B.y_m[0], y_c, 1e-12);
  // Quasi-static orbit, within the inertial lag.
  const Real tau = inertia / (c * 2 * kRadius * kRadius);
  const Real phi_qs = std::atan2(1.0, 1.0 / std::tan(phi0) + gamma * t_end);
  EXPECT_NEAR(phi_dem, phi_qs, 2 * gamma * tau);
  EXPECT_GT(std::abs(phi_dem - phi_qs), 1e-3 * gamma * tau);  // the lag is there, and small
}

}  // namespace
}  // namespace afloc::flocs
