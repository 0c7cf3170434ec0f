#pragma once
// Seeded random two-body encounters for the multi-rate integrator's tests and its
// work-precision benchmark (docs/multirate.md): per scene, kSlots encounters 6 um apart along
// a periodic strip with a wall at y = 0 and a symmetry plane at y = 24 um (pairs in the
// interior, at the wall, at the plane and across the periodic seam, single primaries against
// either boundary), Gidaspow drag in a uniform shear of 2e4 1/s, gravity, friction, the
// Table 3 coalescence barrier and fragmentation.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "drag/drag_law.hpp"
#include "floc_test_scene.hpp"
#include "flow/fluid_profiles.hpp"

namespace afloc::flocs::encounters {

using testing::kDensity;
using testing::kRadius;

constexpr Real kShear = 2e4;  // 1/s, about the paper's wall shear at 0.75 m/s

inline void add_shear_and_drag(dem::DemSystem& dem) {
  flow::ProfileParameters profile;
  profile.shear_rate_1_per_s = kShear;
  dem.set_fluid(flow::make_prescribed_flow("uniform_shear", profile));
  dem.set_drag(drag::make_drag_law("gidaspow", drag::FluidProperties{}));
}

/// How a scene is integrated.
struct Settings {
  dem::Integrator integrator = dem::Integrator::uniform;
  Real time_step_s = 1e-10;        ///< dt_p
  Real macro_step_s = 1e-7;        ///< multirate H
  int sub_step_ratio = 10;         ///< multirate sub-steps (0: fine steps over H)
  bool scaled_sub_step_margin = false;
  Real displacement_tolerance_m = INFINITY;  ///< free flights in pieces (docs/multirate.md)
};

constexpr int kSlots = 100;            // encounters per scene, 6 um apart along x
constexpr Real kSlotLength = 6e-6;     // m
constexpr Real kWidth = 24e-6;         // m
constexpr Real kDuration = 1.5e-6;     // s: 15 macro steps

struct Encounter {
  Index a = dem::kNone, b = dem::kNone;  // b = kNone: a primary against a boundary
};

// Builds one scene of kSlots encounters; returns them.
inline std::vector<Encounter> build_encounters(dem::DemSystem& dem, unsigned seed) {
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
  std::uint64_t collisions = 0, encounters = 0, wall_collisions = 0, successes = 0, missed = 0;
  std::uint64_t sub_step_flights = 0;
  double fine_share = 0;
};

inline SceneResult run_encounters(const Settings& settings, unsigned seed) {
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
  q.integrator = settings.integrator;
  q.time_step_s = settings.time_step_s;
  q.multirate.macro_step_s = settings.macro_step_s;
  q.multirate.sub_step_ratio = settings.sub_step_ratio;
  q.multirate.scaled_sub_step_margin = settings.scaled_sub_step_margin;
  q.multirate.free_flight_displacement_tolerance_m = settings.displacement_tolerance_m;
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
  r.encounters = dem.counters().encounters;
  r.wall_collisions = dem.counters().wall_collisions;
  r.successes = m.state->statistics().collision_successes;
  r.missed = dem.counters().missed_contacts;
  r.fine_share = dem.counters().fine_share();
  r.sub_step_flights = dem.counters().sub_step_flights;
  return r;
}

}  // namespace afloc::flocs::encounters
