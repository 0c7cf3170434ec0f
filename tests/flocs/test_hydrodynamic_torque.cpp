// The hydrodynamic torque on each primary (&drag hydrodynamic_torque = 'stokes_rotlet',
// cpp/drag/hydrodynamic_torque.hpp): T_i = k (Omega_f - omega), k = 8 pi mu R^3, Omega_f half
// the fluid vorticity (-gamma/2 in the uniform shear u = gamma y).
//
// 1. A free primary: I dw/dt = k (Omega - w), w(t) = Omega + (w0 - Omega) e^(-t k/I).
// 2. A rigid doublet (two primaries at +-R along angle phi, centre on a streamline) with Stokes
//    drag c (u - v) on each primary and the rotlet on each:
//      I dw/dt = -2 c R^2 (w + gamma sin^2 phi) - 2 k (w + gamma/2),   dphi/dt = w.
//    Without inertia, w = -gamma (c R^2 sin^2 phi + k/2) / (c R^2 + k) = -gamma (3 sin^2 phi + 2)/7
//    (c R^2 = 6 pi mu R^3, k = 8 pi mu R^3): the doublet tumbles, turning by pi in
//    T = 7 pi / (gamma sqrt(10)); without the rotlet, w = -gamma sin^2 phi and it only aligns
//    with the flow (cot phi = cot phi0 + gamma t: it never turns past phi = 0).
#include <gtest/gtest.h>

#include <cmath>

#include "drag/drag_law.hpp"
#include "drag/hydrodynamic_torque.hpp"
#include "flow/fluid_profiles.hpp"
#include "floc_test_scene.hpp"

namespace afloc::flocs {
namespace {

using namespace testing;

const drag::FluidProperties kFluid{607, 2.4e-4};

std::unique_ptr<dem::FluidSampler> uniform_shear(Real gamma) {
  flow::ProfileParameters shear;
  shear.shear_rate_1_per_s = gamma;
  return flow::make_prescribed_flow("uniform_shear", shear);
}

dem::DemParameters parameters_for(dem::Integrator integrator) {
  dem::DemParameters q = quiet_parameters();
  q.integrator = integrator;
  q.multirate.macro_step_s = 1e-7;
  return q;
}

TEST(HydrodynamicTorque, RotletResistanceIsEightPiMuRCubed) {
  const auto t = drag::make_hydrodynamic_torque("stokes_rotlet", kFluid);
  ASSERT_NE(t, nullptr);
  const Real k = 8 * kPi * kFluid.viscosity_Pa_s * kRadius * kRadius * kRadius;
  EXPECT_NEAR(t->resistance_N_m_s(kRadius), k, 4 * kEps * k);
  EXPECT_EQ(drag::make_hydrodynamic_torque("none", kFluid), nullptr);
  EXPECT_THROW(drag::make_hydrodynamic_torque("rotlet", kFluid), InputError);
}

class FreePrimaryRotation : public ::testing::TestWithParam<dem::Integrator> {};

TEST_P(FreePrimaryRotation, RelaxesExponentiallyToHalfTheVorticity) {
  const Real gamma = 7.5e4, y = 10e-6;
  dem::DemSystem dem(parameters_for(GetParam()));
  dem.add_primary(20e-6, y, kRadius, kDensity, gamma * y, 0);
  dem.set_fluid(uniform_shear(gamma));
  dem.set_drag(drag::make_drag_law("stokes", kFluid));
  dem.set_hydrodynamic_torque(drag::make_hydrodynamic_torque("stokes_rotlet", kFluid));
  dem.initialise();
  const Real m = primary_mass();
  const Real I = dem::sphere_inertia(m, kRadius);
  const Real k = 8 * kPi * kFluid.viscosity_Pa_s * kRadius * kRadius * kRadius;
  const Real tau = I / k, omega_f = -gamma / 2;
  ASSERT_NEAR(tau, 8.33e-8, 0.01e-8);  // the relaxation time quoted in the docs
  for (const Real t : {0.5 * tau, 2.0 * tau, 6.0 * tau}) {
    dem.advance_to(std::round(t / 1e-10) * 1e-10);
    const Real exact = omega_f * (1 - std::exp(-dem.time_s() / tau));
    // the uniform step is second order in dt/tau = 1.2e-3; the free flight is exact
    const Real tolerance = GetParam() == dem::Integrator::uniform ? 1e-5 : 1e-11;
    EXPECT_NEAR(dem.bodies().omega_rad_per_s[0], exact, tolerance * std::abs(omega_f)) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, FreePrimaryRotation,
                         ::testing::Values(dem::Integrator::uniform, dem::Integrator::multirate));

struct DoubletRun {
  Real turn_rad, omega_rad_per_s;
};

// A doublet from phi0 in uniform shear, with or without the rotlet, quasi-static start.
DoubletRun run_doublet(dem::Integrator integrator, bool rotlet, Real gamma, Real phi0, Real t_end) {
  const Real y_c = 10e-6;
  dem::DemSystem dem(parameters_for(integrator));
  add_at(dem, chain(2, 20e-6, y_c, phi0));
  dem.set_fluid(uniform_shear(gamma));
  dem.set_drag(drag::make_drag_law("stokes", kFluid));
  if (rotlet) dem.set_hydrodynamic_torque(drag::make_hydrodynamic_torque("stokes_rotlet", kFluid));
  FlocState state;
  dem.initialise();
  state.bond_and_merge(dem, 0, 1);
  auto& B = dem.bodies();
  const Real s2 = std::sin(phi0) * std::sin(phi0);
  const Real w0 = rotlet ? -gamma * (3 * s2 + 2) / 7 : -gamma * s2;
  B.vx_m_per_s[0] = B.vx_pred_m_per_s[0] = gamma * y_c;
  B.vy_m_per_s[0] = B.vy_pred_m_per_s[0] = 0;
  B.omega_rad_per_s[0] = B.omega_pred_rad_per_s[0] = w0;
  // the state was changed by hand: its forces again, as initialise would
  dem.compute_forces(dem.parameters().time_step_s);
  B.reset_force_history(0);
  dem.advance_to(t_end);
  EXPECT_NEAR(B.y_m[0], y_c, 1e-12);  // the centre stays on its streamline
  return {-B.theta_rad[0], B.omega_rad_per_s[0]};
}

// Euler's equation of the doublet above by RK4 at a step far finer than needed.
DoubletRun euler_reference(bool rotlet, Real gamma, Real phi0, Real t_end) {
  const Real m = primary_mass(), c = 6 * kPi * kFluid.viscosity_Pa_s * kRadius;
  const Real k = rotlet ? 8 * kPi * kFluid.viscosity_Pa_s * kRadius * kRadius * kRadius : 0;
  const Real inertia = 2 * (0.4 * m * kRadius * kRadius + m * kRadius * kRadius);
  auto rhs = [&](Real phi, Real w) {
    return (-c * 2 * kRadius * kRadius * (w + gamma * std::sin(phi) * std::sin(phi)) -
            2 * k * (w + gamma / 2)) / inertia;
  };
  const Real s2 = std::sin(phi0) * std::sin(phi0);
  const Real w0 = rotlet ? -gamma * (3 * s2 + 2) / 7 : -gamma * s2;
  const Rotation r = integrate_rotation_rk4(rhs, phi0, w0, t_end, 1000000);
  return {phi0 - r.phi, r.w};
}

class DoubletInShear : public ::testing::TestWithParam<dem::Integrator> {};

TEST_P(DoubletInShear, TumblesWithTheRotletAndOnlyAlignsWithout) {
  const Real gamma = 7.5e4, phi0 = 2.0;
  const Real period = 7 * kPi / (gamma * std::sqrt(10.0));  // quasi-static turn by pi
  const Real t_end = std::round(period / 1e-7) * 1e-7;
  const DoubletRun with = run_doublet(GetParam(), true, gamma, phi0, t_end);
  const DoubletRun without = run_doublet(GetParam(), false, gamma, phi0, t_end);
  const DoubletRun with_ref = euler_reference(true, gamma, phi0, t_end);
  const DoubletRun without_ref = euler_reference(false, gamma, phi0, t_end);
  // Euler's equation with inertia, which the DEM integrates (both integrators are second
  // order or exact between their pieces: 1e-5 rad over ~pi)
  EXPECT_NEAR(with.turn_rad, with_ref.turn_rad, 1e-5);
  EXPECT_NEAR(with.omega_rad_per_s, with_ref.omega_rad_per_s, 1e-5 * gamma);
  EXPECT_NEAR(without.turn_rad, without_ref.turn_rad, 1e-5);
  // The quasi-static closed forms, within the inertial lag (tau gamma about 2e-2 here):
  // with the rotlet a half turn in T; without, the aligning orbit, short of phi0.
  const Real m = primary_mass();
  const Real inertia = 2 * (0.4 * m * kRadius * kRadius + m * kRadius * kRadius);
  const Real tau = inertia / (2 * 6 * kPi * kFluid.viscosity_Pa_s * kRadius * kRadius * kRadius);
  EXPECT_NEAR(with.turn_rad, kPi * t_end / period, 2 * gamma * tau);
  const Real phi_qs = std::atan2(1.0, 1.0 / std::tan(phi0) + gamma * t_end);
  EXPECT_NEAR(without.turn_rad, phi0 - phi_qs, 2 * gamma * tau);
  EXPECT_LT(without.turn_rad, phi0);
  EXPECT_GT(with.turn_rad, 3.0);
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, DoubletInShear,
                         ::testing::Values(dem::Integrator::uniform, dem::Integrator::multirate));

TEST(HydrodynamicTorque, AStepThatDoesNotResolveTheRotationalRelaxationIsRefused) {
  dem::DemParameters q = quiet_parameters();
  q.contact.normal_stiffness_N_per_m = 1e-3;  // so that only the rotation limits the step
  q.time_step_s = 2e-8;                       // a quarter of I/k = 8.3e-8 s
  dem::DemSystem dem(q);
  dem.add_primary(20e-6, 10e-6, kRadius, kDensity, 0, 0);
  dem.set_fluid(uniform_shear(1e4));
  dem.set_hydrodynamic_torque(drag::make_hydrodynamic_torque("stokes_rotlet", kFluid));
  EXPECT_THROW(dem.initialise(), InputError);
}

TEST(HydrodynamicTorque, NeedsAFluid) {
  dem::DemSystem dem(quiet_parameters());
  dem.add_primary(20e-6, 10e-6, kRadius, kDensity, 0, 0);
  dem.set_hydrodynamic_torque(drag::make_hydrodynamic_torque("stokes_rotlet", kFluid));
  EXPECT_THROW(dem.initialise(), InputError);
}

}  // namespace
}  // namespace afloc::flocs
