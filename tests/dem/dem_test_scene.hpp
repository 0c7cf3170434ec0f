#pragma once
// Small scenes for the DEM tests: Table 2 primaries in a domain large enough that nothing but
// the particles under test interacts.
#include "dem/dem_system.hpp"

namespace afloc::dem::testing {

inline constexpr Real kRadius = 0.5e-6;      // Table 2 primary diameter 1e-6 m
inline constexpr Real kDensity = 1200;       // kg/m^3
inline constexpr Real kStiffness = 800;      // N/m

inline DemParameters frictionless_parameters(Real restitution, Real dt) {
  DemParameters q;
  q.domain.length_m = 40e-6;
  q.domain.width_m = 20e-6;
  q.contact.normal_stiffness_N_per_m = kStiffness;
  q.contact.normal_damping_ratio = damping_ratio_from_restitution(restitution);
  q.contact.tangential = false;
  q.time_step_s = dt;
  q.skin_m = 0.5e-6;
  q.gravity_m_per_s2 = Vec2(0, 0);
  q.min_steps_per_contact = 1;
  return q;
}

inline Real primary_mass() { return kDensity * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius; }

}  // namespace afloc::dem::testing
