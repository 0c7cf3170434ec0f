// The multi-rate integrator with flocs, drag, boundaries, the periodic seam and coalescence
// (docs/multirate.md):
// * a floc's free flight conserves momentum with the fluid exactly: the drag impulses of its
//   primaries plus gravity equal its change of linear and angular momentum, to round-off;
// * a floc's free flight converges to the uniform step as the macro step shrinks;
// * seeded random two-body encounters (pairs in the interior, at the wall, at the symmetry
//   plane and across the periodic seam, and single primaries hitting either boundary), with
//   Gidaspow drag in a uniform shear, gravity and the Table 3 coalescence barrier: the same
//   contacts, the same coalescence decisions and the same velocities as the uniform step,
//   and no contact missed by the reach test.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "drag/drag_law.hpp"
#include "encounter_scene.hpp"
#include "floc_test_scene.hpp"
#include "flow/fluid_profiles.hpp"

namespace afloc::flocs {
namespace {

using testing::kDensity;
using testing::kRadius;

using encounters::add_shear_and_drag;
using encounters::kShear;
using encounters::kSlots;

// An L-shaped floc of four primaries at rest in the shear (it will spin up and drift).
void add_floc(dem::DemSystem& dem, Real x, Real y) {
  testing::add_at(dem, {{x, y}, {x + 2 * kRadius, y}, {x + 4 * kRadius, y}, {x + 4 * kRadius, y + 2 * kRadius}});
  const Index base = dem.bodies().size() - 4;
  merge_bodies(dem, base, base + 1);
  merge_bodies(dem, base, base + 1);
  merge_bodies(dem, base, base + 1);
}

TEST(MultirateFloc, FreeFlightImpulsesEqualTheMomentumChange) {
  dem::DemParameters q = testing::quiet_parameters();
  q.gravity_m_per_s2 = Vec2(-9.81, 0);
  dem::DemSystem dem(q);
  add_floc(dem, 10e-6, 8e-6);
  add_shear_and_drag(dem);
  dem.initialise();
  auto& B = dem.bodies();
  B.vx_m_per_s[0] = 0.05;
  B.omega_rad_per_s[0] = 3000;
  dem.fluid()->sample(dem.primaries(), 0);
  std::vector<Real> gravity_mass;
  for (Index i = 0; i < dem.primaries().size(); ++i) gravity_mass.push_back(dem.primaries().mass_kg[i]);
  dem::FreeFlight f;
  const Real H = 1e-7;
  f.predict(dem.primaries(), B, dem.fluid(), dem.drag(), gravity_mass, q.gravity_m_per_s2,
            q.domain.length_m, 0, H);
  const auto& P = dem.primaries();
  Real jx = 0, jy = 0;
  for (Index i = 0; i < P.size(); ++i) {
    jx += f.impulse_x_N_s[i];
    jy += f.impulse_y_N_s[i];
  }
  const Real torque_impulse = f.drag_torque_impulse_N_m_s[0];
  const Real m = B.mass_kg[0], I = B.inertia_kg_m2[0];
  const Real gravity_x = m * -9.81 * H;
  // the gravity torque about the centre of gravity vanishes (equal primaries)
  const Real px = m * (f.vx_m_per_s[0] - B.vx_m_per_s[0]);
  const Real py = m * (f.vy_m_per_s[0] - B.vy_m_per_s[0]);
  const Real l = I * (f.omega_rad_per_s[0] - B.omega_rad_per_s[0]);
  const Real scale_p = std::abs(jx) + std::abs(jy) + std::abs(gravity_x);
  EXPECT_NEAR(px, jx + gravity_x, 1e-13 * scale_p);
  EXPECT_NEAR(py, jy, 1e-13 * scale_p);
  EXPECT_NEAR(l, torque_impulse, 1e-12 * std::abs(l));
  EXPECT_GT(std::abs(l), 0);
}

// Floc state after 1 us by the multi-rate integrator (macro step H, pieces of at most `turn`
// rad), against the uniform step. The floc starts moving with the fluid at its centre and
// turning at half the vorticity, so that its flight is dominated by its rotation in the shear.
Real floc_flight_error(Real H, Real turn) {
  auto run = [](dem::Integrator integrator, Real macro, Real turn_per_piece) {
    dem::DemParameters q = testing::quiet_parameters();
    q.integrator = integrator;
    q.multirate.macro_step_s = macro;
    q.multirate.floc_turn_per_piece_rad = turn_per_piece;
    dem::DemSystem dem(q);
    add_floc(dem, 10e-6, 8e-6);
    add_shear_and_drag(dem);
    auto& B = dem.bodies();
    B.vx_m_per_s[0] = kShear * B.y_m[0];
    B.omega_rad_per_s[0] = -0.5 * kShear;
    dem.initialise();
    dem.advance_to(1e-6);
    return std::array<Real, 3>{B.vx_m_per_s[0], B.vy_m_per_s[0], B.omega_rad_per_s[0] * kRadius};
  };
  const auto u = run(dem::Integrator::uniform, 1e-7, 0);
  const auto m = run(dem::Integrator::multirate, H, turn);
  Real e = 0;
  for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(u[k] - m[k]));
  return e / (kShear * 8e-6);  // relative to the fluid velocity at the floc
}

TEST(MultirateFloc, FreeFlightIsSecondOrderAndMeetsTheUniformStep) {
  // One piece per macro step: second order in H (midpoint fluid, slip and orientation).
  const Real e1 = floc_flight_error(2e-7, 1), e2 = floc_flight_error(1e-7, 1),
             e3 = floc_flight_error(5e-8, 1);
  const Real order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
  // The default pieces (at most 1e-4 rad: 10 a macro step of 1e-7 s here).
  const Real e_default = floc_flight_error(1e-7, 1e-4);
  std::printf("floc flight error vs uniform: %.3g %.3g %.3g (orders %.2f %.2f); default pieces %.3g\n",
              e1, e2, e3, order1, order2, e_default);
  EXPECT_GT(order1, 1.75);
  EXPECT_GT(order2, 1.75);
  EXPECT_LT(e_default, 1e-6);
}

// tolerance: the free flights' displacement tolerance (pieces); limit: the velocity agreement
// asserted, relative to each primary's speed.
// scaled_margin: the sub-steps' reach margin shrinks with their length, or is the macro
// step's (the default).
void compare_encounters(int scenes, Real displacement_tolerance_m, Real limit,
                        bool scaled_margin = false) {
  Real worst = 0;
  std::uint64_t collisions = 0, merges = 0, wall = 0, sub_step_flights = 0;
  double share = 0;
  for (int s = 0; s < scenes; ++s) {
    const unsigned seed = 1000 + static_cast<unsigned>(s);
    encounters::Settings settings;
    settings.displacement_tolerance_m = displacement_tolerance_m;
    settings.scaled_sub_step_margin = scaled_margin;
    const encounters::SceneResult u = encounters::run_encounters(settings, seed);
    settings.integrator = dem::Integrator::multirate;
    const encounters::SceneResult m = encounters::run_encounters(settings, seed);
    sub_step_flights += m.sub_step_flights;
    ASSERT_EQ(m.missed, 0u) << "scene " << s;
    EXPECT_EQ(u.collisions, m.collisions) << "scene " << s;
    EXPECT_EQ(u.wall_collisions, m.wall_collisions) << "scene " << s;
    EXPECT_EQ(u.successes, m.successes) << "scene " << s;
    for (std::size_t k = 0; k < u.merged.size(); ++k) {
      EXPECT_EQ(u.merged[k], m.merged[k]) << "scene " << s << " encounter " << k;
    }
    for (std::size_t i = 0; i < u.vx.size(); ++i) {
      // relative to the primary's speed (its fluid velocity is 0 to 0.48 m/s)
      const Real scale = std::max(std::hypot(u.vx[i], u.vy[i]), Real(1e-3));
      const Real d = std::hypot(u.vx[i] - m.vx[i], u.vy[i] - m.vy[i]) / scale;
      worst = std::max(worst, d);
      EXPECT_LT(d, limit) << "scene " << s << " primary " << i << " body size " << u.body_size[i]
                         << " u (" << u.vx[i] << ", " << u.vy[i] << ", " << u.w[i] << ") m (" << m.vx[i]
                         << ", " << m.vy[i] << ", " << m.w[i] << ")";
    }
    collisions += u.collisions;
    wall += u.wall_collisions;
    merges += u.successes;
    share += m.fine_share / scenes;
  }
  std::printf("%d encounters: %llu contacts, %llu wall contacts, %llu merges; largest relative "
              "velocity difference %.2e; share of bodies flagged in macro steps %.3f; "
              "sub-step flights %llu\n",
              scenes * kSlots, static_cast<unsigned long long>(collisions),
              static_cast<unsigned long long>(wall), static_cast<unsigned long long>(merges), worst,
              share, static_cast<unsigned long long>(sub_step_flights));
  EXPECT_GT(collisions, static_cast<std::uint64_t>(scenes) * kSlots / 10);  // a real test
  EXPECT_GT(sub_step_flights, 0u);  // the sub-steps took part
  EXPECT_GT(merges, 0u);
}

// With free flights in pieces wherever their estimated displacement error exceeds 1e-15 m
// every velocity agrees within 1e-6. With the default (no pieces for free primaries) the largest
// difference, at a primary slowing down next to the wall where its speed is small, is 6.4e-6
// (docs/multirate.md): asserted within 1e-5, every contact and decision identical. Both are
// far below the uniform step's own error at dt_p (4e-4 against dt_p / 2, docs/multirate.md).
#ifdef AFLOC_SLOW_ENCOUNTERS
TEST(MultirateEncounters, TenThousandRandomEncountersMatchTheUniformStep) {
  compare_encounters(100, 1e-15, 1e-6);
}
TEST(MultirateEncounters, TenThousandRandomEncountersAtTheDefaultSettings) {
  compare_encounters(100, INFINITY, 1e-5);
}
#else
TEST(MultirateEncounters, TwoThousandRandomEncountersMatchTheUniformStep) {
  compare_encounters(20, 1e-15, 1e-6);
}
TEST(MultirateEncounters, TwoThousandRandomEncountersAtTheDefaultSettings) {
  compare_encounters(20, INFINITY, 1e-5);
}
#endif

}  // namespace
}  // namespace afloc::flocs
