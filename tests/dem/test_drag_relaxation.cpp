// Drag in a prescribed flow against closed forms.
// * Terminal settling in still fluid: m g = 3 pi mu D f(Re) v_t with the Schiller-Naumann
//   factor f = 1 + 0.15 Re^0.687 of the Wen-Yu branch at eps = 1 (solved here by fixed point).
// * A primary released at rest in uniform shear relaxes to the local fluid velocity with the
//   particle relaxation time tau = rho_p D^2 / (18 mu) (Stokes law): v(t) = u (1 - exp(-t/tau)).
#include <gtest/gtest.h>

#include <cmath>

#include "drag/drag_law.hpp"
#include "flow/fluid_profiles.hpp"
#include "dem_test_scene.hpp"

namespace afloc::dem {
namespace {

using testing::kRadius;

TEST(DragRelaxation, TerminalSettlingVelocityInStillFluid) {
  const drag::FluidProperties fluid{607, 2.4e-4};
  for (const bool buoyancy : {false, true}) {
    DemParameters q = testing::frictionless_parameters(0.5, 1e-10);
    q.gravity_m_per_s2 = Vec2(-9.81, 0);
    q.buoyancy = buoyancy;
    q.fluid_density_kg_per_m3 = fluid.density_kg_per_m3;
    DemSystem dem(q);
    dem.set_fluid(flow::make_prescribed_flow("still", {}));
    dem.set_drag(drag::make_drag_law("gidaspow", fluid));
    dem.add_primary(20e-6, 10e-6, kRadius, testing::kDensity, 0, 0);
    dem.initialise();
    dem.advance_to(1e-5);  // 36 relaxation times: exp(-36) = 2e-16
    const Real d = 2 * kRadius, volume = 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;
    const Real weight = (testing::kDensity - (buoyancy ? fluid.density_kg_per_m3 : 0)) * volume * 9.81;
    Real v = weight / (3 * kPi * fluid.viscosity_Pa_s * d);
    for (int it = 0; it < 50; ++it) {
      const Real re = fluid.density_kg_per_m3 * d * v / fluid.viscosity_Pa_s;
      v = weight / (3 * kPi * fluid.viscosity_Pa_s * d * (1 + 0.15 * std::pow(re, 0.687)));
    }
    EXPECT_NEAR(-dem.bodies().vx_m_per_s[0], v, 1e-8 * v) << "buoyancy " << buoyancy;
  }
}

TEST(DragRelaxation, PrimaryInUniformShearRelaxesWithTheParticleTime) {
  const drag::FluidProperties fluid{607, 2.4e-4};
  DemParameters q = testing::frictionless_parameters(0.5, 1e-10);
  const Real gamma = 18750, y0 = 10e-6, u = gamma * y0;
  DemSystem dem(q);
  flow::ProfileParameters shear;
  shear.shear_rate_1_per_s = gamma;
  dem.set_fluid(flow::make_prescribed_flow("uniform_shear", shear));
  dem.set_drag(drag::make_drag_law("stokes", fluid));
  dem.add_primary(20e-6, y0, kRadius, testing::kDensity, 0, 0);
  dem.initialise();
  const Real tau = testing::kDensity * 4 * kRadius * kRadius / (18 * fluid.viscosity_Pa_s);
  EXPECT_NEAR(tau, 2.8e-7, 0.05e-7);  // physics notes
  for (const Real t : {0.5 * tau, tau, 3 * tau}) {
    dem.advance_to(t);
    // The centre stays at y0 (no lift in Eq 5), so the fluid velocity seen is u.
    EXPECT_NEAR(dem.bodies().y_m[0], y0, 1e-15);
    // Velocity Verlet on linear drag: O((dt/tau)^2) = 1e-7 relative.
    EXPECT_NEAR(dem.bodies().vx_m_per_s[0], u * (1 - std::exp(-t / tau)), 1e-6 * u) << "t = " << t;
  }
}

}  // namespace
}  // namespace afloc::dem
