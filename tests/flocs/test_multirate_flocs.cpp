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
#include "floc_test_scene.hpp"
#include "flow/fluid_profiles.hpp"

namespace afloc::flocs {
namespace {

using testing::kDensity;
using testing::kRadius;

constexpr Real kShear = 2e4;  // 1/s, about the paper's wall shear at 0.75 m/s

void add_shear_and_drag(dem::DemSystem& dem) {
  flow::ProfileParameters profile;
  profile.shear_rate_1_per_s = kShear;
  dem.set_fluid(flow::make_prescribed_flow("uniform_shear", profile));
  dem.set_drag(drag::make_drag_law("gidaspow", drag::FluidProperties{}));
}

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

// ---- random encounters --------------------------------------------------------------------

constexpr int kSlots = 100;            // encounters per scene, 6 um apart along x
constexpr Real kSlotLength = 6e-6;     // m
constexpr Real kWidth = 24e-6;         // m
constexpr Real kDuration = 1.5e-6;     // s: 15 macro steps

struct Encounter {
  Index a = dem::kNone, b = dem::kNone;  // b = kNone: a primary against a boundary
};

// Builds one scene of kSlots encounters; returns them.
std::vector<Encounter> build_encounters(dem::DemSystem& dem, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> unit(0, 1);
  std::vector<Encounter> out;
  auto u = [](Real y) { return kShear * y; };
  for (int s = 0; s < kSlots; ++s) {
    const int kind = s % 5;  // interior pair, pair at the wall, pair at the plane, single at either
    const Real xc = s * kSlotLength;  // slot 0 sits on the periodic seam
    const Real gap = 15e-9 * unit(rng);
    const Real speed = 0.02 * unit(rng);
    Encounter e;
    if (kind == 3 || kind == 4) {
      const bool wall = kind == 3;
      const Real y = wall ? kRadius + gap : kWidth - kRadius - gap;
      e.a = dem.add_primary(xc, y, kRadius, kDensity, u(y), wall ? -speed : speed);
    } else {
      Real yc = kind == 0 ? 6e-6 + 12e-6 * unit(rng) : kind == 1 ? kRadius + 20e-9 : kWidth - kRadius - 20e-9;
      // at a boundary the pair lies along it (within 45 degrees), else any direction
      const Real phi = kind == 0 ? 2 * kPi * unit(rng) : (unit(rng) - 0.5) * kPi / 2;
      const Real d = 2 * kRadius + gap;
      Real yb = yc + d * std::sin(phi);
      if (kind == 1 && yb < kRadius) yb = kRadius + 20e-9, yc = yb - d * std::sin(phi);
      if (kind == 2 && yb > kWidth - kRadius) yb = kWidth - kRadius - 20e-9, yc = yb - d * std::sin(phi);
      const Real xb = xc + d * std::cos(phi);
      const Real nx = std::cos(phi), ny = std::sin(phi);
      e.a = dem.add_primary(xc, yc, kRadius, kDensity, u(yc) + 0.5 * speed * nx, 0.5 * speed * ny);
      e.b = dem.add_primary(xb < 0 ? xb + dem.domain().length_m : xb, yb, kRadius, kDensity,
                            u(yb) - 0.5 * speed * nx, -0.5 * speed * ny);
    }
    out.push_back(e);
  }
  return out;
}

struct SceneResult {
  std::vector<Real> vx, vy, w;
  std::vector<bool> merged;
  std::vector<int> body_size;
  std::uint64_t collisions = 0, wall_collisions = 0, successes = 0, missed = 0;
  std::uint64_t sub_step_flights = 0;
  double fine_share = 0;
};

SceneResult run_encounters(dem::Integrator integrator, unsigned seed, Real displacement_tolerance_m,
                           bool scaled_sub_step_margin) {
  dem::DemParameters q = testing::quiet_parameters(0.5);
  q.domain.length_m = kSlots * kSlotLength;
  q.domain.width_m = kWidth;
  q.domain.lower = dem::BoundaryKind::wall;
  q.domain.upper = dem::BoundaryKind::symmetry;
  q.gravity_m_per_s2 = Vec2(-9.81, 0);
  q.contact.tangential = true;
  q.contact.tangential_stiffness_N_per_m = 2.0 / 7.0 * 800;
  q.contact.tangential_damping_ratio = q.contact.normal_damping_ratio;
  q.contact.friction_coefficient = 0.64;
  q.integrator = integrator;
  q.multirate.free_flight_displacement_tolerance_m = displacement_tolerance_m;
  q.multirate.scaled_sub_step_margin = scaled_sub_step_margin;
  dem::DemSystem dem(q);
  const std::vector<Encounter> encounters = build_encounters(dem, seed);
  add_shear_and_drag(dem);
  CoalescenceParameters coalescence;  // Table 3 barrier, 1.654e-20 J
  FragmentationParameters fragmentation;
  FlocModules m = make_floc_modules(&coalescence, &fragmentation);
  dem.set_coalescence(std::move(m.coalescence));
  dem.set_fragmentation(std::move(m.fragmentation));
  dem.initialise();
  dem.advance_to(kDuration);
  SceneResult r;
  const auto& P = dem.primaries();
  const auto& B = dem.bodies();
  for (Index i = 0; i < P.size(); ++i) {
    const Vec2 v = dem.primary_velocity(i);
    r.vx.push_back(v.x());
    r.vy.push_back(v.y());
    r.w.push_back(B.omega_rad_per_s[P.body[i]]);
    r.body_size.push_back(B.count[P.body[i]]);
  }
  for (const Encounter& e : encounters) r.merged.push_back(e.b != dem::kNone && P.body[e.a] == P.body[e.b]);
  r.collisions = dem.counters().collisions;
  r.wall_collisions = dem.counters().wall_collisions;
  r.successes = m.state->statistics().collision_successes;
  r.missed = dem.counters().missed_contacts;
  r.fine_share = dem.counters().fine_share();
  r.sub_step_flights = dem.counters().sub_step_flights;
  return r;
}

// tolerance: the free flights' displacement tolerance (pieces); limit: the velocity agreement
// asserted, relative to each primary's speed.
// scaled_margin: the sub-steps' reach margin shrinks with their length (the default) or is the
// macro step's.
void compare_encounters(int scenes, Real displacement_tolerance_m, Real limit,
                        bool scaled_margin = true) {
  Real worst = 0;
  std::uint64_t collisions = 0, merges = 0, wall = 0, sub_step_flights = 0;
  double share = 0;
  for (int s = 0; s < scenes; ++s) {
    const unsigned seed = 1000 + static_cast<unsigned>(s);
    const SceneResult u =
        run_encounters(dem::Integrator::uniform, seed, displacement_tolerance_m, scaled_margin);
    const SceneResult m =
        run_encounters(dem::Integrator::multirate, seed, displacement_tolerance_m, scaled_margin);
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
// and the macro step's reach margin at every sub-step, every velocity agrees within 1e-6.
// With the default (no pieces for free primaries, margins scaled to the sub-steps) the largest
// difference, at a primary slowing down next to the wall where its speed is small, is 6.4e-6
// (docs/multirate.md): asserted within 1e-5, every contact and decision identical. Both are
// far below the uniform step's own error at dt_p (4e-4 against dt_p / 2, docs/multirate.md).
#ifdef AFLOC_SLOW_ENCOUNTERS
TEST(MultirateEncounters, TenThousandRandomEncountersMatchTheUniformStep) {
  compare_encounters(100, 1e-15, 1e-6, false);
}
TEST(MultirateEncounters, TenThousandRandomEncountersAtTheDefaultSettings) {
  compare_encounters(100, INFINITY, 1e-5);
}
#else
TEST(MultirateEncounters, TwoThousandRandomEncountersMatchTheUniformStep) {
  compare_encounters(20, 1e-15, 1e-6, false);
}
TEST(MultirateEncounters, TwoThousandRandomEncountersAtTheDefaultSettings) {
  compare_encounters(20, INFINITY, 1e-5);
}
#endif

}  // namespace
}  // namespace afloc::flocs
