#pragma once
// Linear spring-dashpot contact law of Table 1 (Cundall and Strack 1979):
//   normal      F_n = k_n xi_n - eta_n (v_ij . n)                 (force on i along n, n from j to i)
//   tangential  F_t = -k_t xi_t - eta_t (v_ij . t), |F_t| <= mu_p max(F_n, 0)   (Coulomb limit)
//   history     xi_t = xi_t0 + (v_ij . t) dt_p
// The damping coefficients are derived from the restitution coefficient for each pair's
// effective mass (docs/model.md "Contact law"), so that every pair (primary-primary,
// floc-floc, primary-wall with the wall as an infinite-mass, infinite-radius sphere) rebounds
// with the same restitution coefficient e. The contact ends when the overlap returns to zero
// (the damping force may turn attractive just before), which is the convention of the closed
// form e = exp(-pi zeta / sqrt(1 - zeta^2)).
//
// In this 2D scene t = (-n_y, n_x) turns with n, so the scalar tangential overlap stays in
// the contact plane (the line normal to n) without a projection step.
#include <cmath>

#include "core/constants.hpp"
#include "core/real.hpp"

namespace afloc::dem {

/// Damping ratio zeta of a linear spring-dashpot that gives restitution e (0 < e <= 1).
inline Real damping_ratio_from_restitution(Real e) {
  const Real l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

/// Restitution coefficient of a linear spring-dashpot of damping ratio zeta (0 <= zeta < 1).
inline Real restitution_from_damping_ratio(Real zeta) {
  return std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta));
}

/// Duration of a normal contact (overlap > 0), s: pi / (omega_0 sqrt(1 - zeta^2)).
inline Real contact_duration_s(Real stiffness_N_per_m, Real effective_mass_kg, Real zeta) {
  return kPi / (std::sqrt(stiffness_N_per_m / effective_mass_kg) * std::sqrt(1 - zeta * zeta));
}

/// Parameters of the linear spring-dashpot law with Coulomb friction.
struct LinearSpringDashpot {
  Real normal_stiffness_N_per_m = 800;      // k_n (Table 2 spring constant)
  Real normal_damping_ratio = 0;            // zeta_n, from the restitution coefficient
  Real tangential_stiffness_N_per_m = 0;    // k_t (docs/model.md: 2/7 k_n by default)
  Real tangential_damping_ratio = 0;        // zeta_t
  Real friction_coefficient = 0;            // mu_p (Table 2 sliding friction coefficient)
  bool tangential = false;                  // tangential sub-model present

  /// Normal damping coefficient eta_n for an effective mass, N s/m.
  [[nodiscard]] Real normal_damping(Real effective_mass_kg) const {
    return 2 * normal_damping_ratio * std::sqrt(normal_stiffness_N_per_m * effective_mass_kg);
  }
  /// Tangential damping eta_t: the tangential effective mass of two solid spheres is 2/7 of
  /// the normal one (rolling-free sliding of spheres with I = 2/5 m R^2).
  [[nodiscard]] Real tangential_damping(Real effective_mass_kg) const {
    return 2 * tangential_damping_ratio *
           std::sqrt(tangential_stiffness_N_per_m * effective_mass_kg * Real(2) / Real(7));
  }
};

/// Force on primary i of one contact, in the local frame (n, t).
struct ContactForce {
  Real normal_N;      // along n (positive = repulsive)
  Real tangential_N;  // along t
};

/// The parts of a contact force at its last evaluation, kept to correct the impulse of the
/// step in which the contact ends (docs/model.md "Contact onset and end inside a step").
struct ContactMemory {
  Real overlap_m = 0;
  Real normal_spring_N = 0, normal_damping_N = 0;          // along n
  Real tangential_spring_N = 0, tangential_damping_N = 0;  // along t
  Real nx = 0, ny = 0;                                     // n at that evaluation
};

/// Contact onset and end inside a step. Velocity Verlet takes the impulse of a step as
/// dt/2 (F_n + F_n+1); when the overlap begins (or ends) at a fraction phi of the step the
/// impulse of a spring part growing (or decaying) linearly over phi dt is phi dt/2 F_spring and
/// that of a damping part, constant over phi dt, is phi dt F_damp. The step's second half kick
/// therefore adds dt/2 times this correction force, which makes restitution and contact
/// duration second order in dt for every onset phase (tests/dem).
inline Real partial_step_correction(Real phi, Real spring_N, Real damping_N) {
  return spring_N * (phi - 1) + damping_N * (2 * phi - 1);
}

/// Evaluates Table 1 for one touching pair and advances its tangential overlap.
/// overlap_m > 0; vn, vt: velocity of i's contact point relative to j's along n and t.
inline ContactForce evaluate_contact(const LinearSpringDashpot& law, Real overlap_m,
                                     Real vn_m_per_s, Real vt_m_per_s, Real effective_mass_kg,
                                     Real dt_s, Real& tangential_overlap_m) {
  ContactForce f{};
  f.normal_N = law.normal_stiffness_N_per_m * overlap_m -
               law.normal_damping(effective_mass_kg) * vn_m_per_s;
  if (law.tangential) {
    tangential_overlap_m += vt_m_per_s * dt_s;
    Real ft = -law.tangential_stiffness_N_per_m * tangential_overlap_m -
              law.tangential_damping(effective_mass_kg) * vt_m_per_s;
    const Real limit = law.friction_coefficient * std::max(f.normal_N, Real(0));
    if (std::abs(ft) > limit) {
      // Sliding: the force sits on the Coulomb limit and the spring is reset to carry it, so
      // that the contact sticks again smoothly when the sliding stops (docs/model.md).
      ft = std::copysign(limit, ft);
      tangential_overlap_m = -ft / law.tangential_stiffness_N_per_m;
    }
    f.tangential_N = ft;
  }
  return f;
}

}  // namespace afloc::dem
