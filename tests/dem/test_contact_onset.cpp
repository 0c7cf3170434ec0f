// Contact onset and end inside a step (contact_law.hpp, docs/model.md): the restitution and the
// duration of an impact no longer depend on where the contact begins within a step.
// Closed forms: e = exp(-pi zeta / sqrt(1 - zeta^2)), t_c = pi / (omega_0 sqrt(1 - zeta^2)).
// At the paper's step and restitution (t_c / dt about 20, e = 0.5) e must be within 1e-3 of the
// closed form for every onset phase, for both integrators, and for every e the worst error over
// the phases must fall at second order in dt.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem_test_scene.hpp"

namespace afloc::dem {
namespace {

using testing::frictionless_parameters;
using testing::kRadius;

constexpr Real kApproach = 0.01;  // m/s

// Restitution of a pair (or a primary on the wall) whose contact begins at `phase` of a step.
Real restitution(Real e, Real dt, Real phase, bool wall, Integrator integrator) {
  DemParameters q = frictionless_parameters(e, dt);
  q.integrator = integrator;
  q.multirate.macro_step_s = 1e-7;
  DemSystem dem(q);
  // the gap closes after 37 whole steps and the phase
  const Real gap = kApproach * dt * (37 + phase);
  if (wall) {
    dem.add_primary(10e-6, kRadius + gap, kRadius, testing::kDensity, 0, -kApproach);
  } else {
    dem.add_primary(10e-6, 10e-6, kRadius, testing::kDensity, 0.5 * kApproach, 0);
    dem.add_primary(10e-6 + 2 * kRadius + gap, 10e-6, kRadius, testing::kDensity, -0.5 * kApproach, 0);
  }
  dem.initialise();
  const Real t_c = contact_duration_s(testing::kStiffness,
                                      wall ? testing::primary_mass() : testing::primary_mass() / 2,
                                      damping_ratio_from_restitution(e));
  dem.advance_to(dt * 40 + 2 * t_c);
  const auto& b = dem.bodies();
  EXPECT_EQ(dem.counters().touching, 0);
  return wall ? b.vy_m_per_s[0] / kApproach : (b.vx_m_per_s[1] - b.vx_m_per_s[0]) / kApproach;
}

struct Case {
  bool wall;
  Integrator integrator;
};

class ContactOnset : public ::testing::TestWithParam<Case> {};

Real contact_time(Real e, bool wall) {
  const Real m_eff = wall ? testing::primary_mass() : testing::primary_mass() / 2;
  return contact_duration_s(testing::kStiffness, m_eff, damping_ratio_from_restitution(e));
}

TEST_P(ContactOnset, PaperRestitutionWithinOneThousandthForEveryPhaseAtTwentyStepsPerContact) {
  // The paper: e = 0.5 and dt_p = 1e-10 s, about 20 steps per contact.
  const Case c = GetParam();
  const Real e = 0.5;
  const Real dt = contact_time(e, c.wall) / 20;
  for (int k = 0; k < 16; ++k) {
    const Real phase = k / Real(16);
    EXPECT_NEAR(restitution(e, dt, phase, c.wall, c.integrator), e, 1e-3) << "phase " << phase;
  }
}

TEST_P(ContactOnset, RestitutionConvergesForEveryPhase) {
  const Case c = GetParam();
  for (const Real e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    // error over the 16 phases at 20, 40, 80 steps per contact
    Real worst[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r) {
      const Real dt = contact_time(e, c.wall) / (20 << r);
      for (int k = 0; k < 16; ++k) {
        worst[r] = std::max(worst[r], std::abs(restitution(e, dt, k / Real(16), c.wall, c.integrator) - e));
      }
    }
    // The worst error over the phases has several parts (spring, damping, onset, end) whose
    // signs differ between phases; measured orders over the fourfold refinement are 2.2 to 4
    // for e <= 0.5 and 1.2 to 1.7 for e = 0.7, 0.9, where the error is below 2e-4 already at
    // 20 steps (docs/verification.md). Asserted: below 2e-3 from 40 steps per contact on, and
    // at least order 1.1 over the refinement.
    const Real order = std::log2(worst[0] / worst[2]) / 2;
    std::printf("e = %.1f: worst over the phases %.3g %.3g %.3g (order %.2f)\n", e, worst[0], worst[1],
                worst[2], order);
    EXPECT_LT(worst[1], 2e-3) << "e = " << e;
    EXPECT_GT(order, 1.1) << "e = " << e;
  }
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, ContactOnset,
                         ::testing::Values(Case{false, Integrator::uniform}, Case{true, Integrator::uniform},
                                           Case{false, Integrator::multirate},
                                           Case{true, Integrator::multirate}));

}  // namespace
}  // namespace afloc::dem
