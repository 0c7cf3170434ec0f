#pragma once
// A scene of single primaries for the tests of options that must leave them alone (the held
// fluid sample, the heavy clusters): pairs closing along the cross-stream axis and primaries
// falling on the wall, in a uniform shear with Gidaspow drag, no coalescence. Returns every
// body's state after 1 us of the given integrator settings.
#include <random>
#include <vector>

#include "encounter_scene.hpp"
#include "floc_test_scene.hpp"

namespace afloc::flocs::testing {

/// `slots` encounters `slot_m` apart along x (every third a primary falling on the wall, the
/// others a pair closing at up to 0.02 m/s at a height in [3 um, 3 um + spread_m]); the state
/// (x, y, vx, vy, omega) of every body at 1 us. Asserts that fine steps were taken.
inline std::vector<Real> singles_after_one_microsecond(const dem::DemParameters& q, int slots, Real slot_m,
                                                       Real spread_m, unsigned seed) {
  dem::DemSystem dem(q);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> unit(0, 1);
  for (int s = 0; s < slots; ++s) {
    const Real x = slot_m / 2 + slot_m * s, y = s % 3 == 0 ? kRadius + 10e-9 : 3e-6 + spread_m * unit(rng);
    const Real v = 0.02 * unit(rng), u = encounters::kShear * y;
    if (s % 3 == 0) {
      dem.add_primary(x, y, kRadius, kDensity, u, -v);
    } else {
      dem.add_primary(x, y, kRadius, kDensity, u, v / 2);
      dem.add_primary(x, y + 2 * kRadius + 10e-9, kRadius, kDensity, u, -v / 2);
    }
  }
  encounters::add_shear_and_drag(dem);
  dem.initialise();
  dem.advance_to(1e-6);
  EXPECT_GT(dem.counters().fine_body_steps, 1000u);
  std::vector<Real> out;
  const auto& B = dem.bodies();
  for (Index k = 0; k < B.size(); ++k) {
    out.insert(out.end(), {B.x_m[k], B.y_m[k], B.vx_m_per_s[k], B.vy_m_per_s[k], B.omega_rad_per_s[k]});
  }
  return out;
}

}  // namespace afloc::flocs::testing
