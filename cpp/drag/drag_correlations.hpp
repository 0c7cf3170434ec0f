#pragma once
// Drag on one primary in a fluid of local porosity eps (Table 1), written in the Gidaspow
// per-particle form that the physics notes settle (docs/model.md "Drag"):
//   F = V_p beta / (1 - eps) (U_f - v_p),
//   Ergun (eps < 0.8):     beta/(1-eps) = 150 (1-eps) mu / (eps D^2) + 1.75 rho |U-v| / D
//   Wen-Yu (eps >= 0.8):   beta/(1-eps) = 0.75 C_D Re_p mu / D^2 eps^-2.65,
//                          Re_p = rho eps D |U-v| / mu,
//                          C_D Re_p = 24 (1 + 0.15 Re_p^0.687) (Re_p < 1000), 0.44 Re_p otherwise.
// C_D Re_p is evaluated as one product, so a particle moving with the fluid gets no 0/0.
// In the dilute limit (eps -> 1, Re_p -> 0) this is Stokes drag 3 pi mu D (U - v).
#include <cmath>

#include "core/constants.hpp"
#include "core/real.hpp"

namespace afloc::drag {

struct FluidProperties {
  Real density_kg_per_m3 = 607;   // rho_f (Table 2)
  Real viscosity_Pa_s = 2.4e-4;   // mu_f (Table 2)
};

/// Re_p^0.687 and eps^-2.65 by std::pow (the drag laws use a cached equivalent,
/// reynolds_power_cache.hpp).
struct ExactReynoldsPower {
  Real operator()(Real re) const { return std::pow(re, Real(0.687)); }
  Real voidage(Real eps) const { return std::pow(eps, Real(-2.65)); }
};

/// C_D Re_p of the Schiller-Naumann correlation used by Wen and Yu (Table 1).
template <class Power = ExactReynoldsPower>
inline Real drag_coefficient_times_reynolds(Real re, Power&& power = {}) {
  if (re < 1000) return 24 * (1 + Real(0.15) * power(re));
  return Real(0.44) * re;
}

// Each correlation below returns the drag force per unit slip velocity on one sphere of
// diameter D, K = V_p beta / (1 - eps) in N s/m, so that F = K (U_f - v_p). They are written
// with the sphere's V_p / D^2 = pi D / 6 folded in, so the per-step work has no division but
// the Ergun branch's 1/eps.

/// Wen-Yu branch: K = (pi mu D / 8) C_D Re_p eps^-2.65.
template <class Power = ExactReynoldsPower>
inline Real wen_yu_drag(const FluidProperties& f, Real eps, Real diameter_m, Real slip_m_per_s,
                        Power&& power = {}) {
  const Real re = f.density_kg_per_m3 / f.viscosity_Pa_s * eps * diameter_m * slip_m_per_s;
  const Real voidage = eps < 1 ? power.voidage(eps) : Real(1);
  return kPi / 8 * f.viscosity_Pa_s * diameter_m * drag_coefficient_times_reynolds(re, power) *
         voidage;
}

/// Ergun branch: K = (pi / 6) (150 (1 - eps) mu D / eps + 1.75 rho |U - v| D^2).
inline Real ergun_drag(const FluidProperties& f, Real eps, Real diameter_m, Real slip_m_per_s) {
  return kPi / 6 *
         (150 * (1 - eps) * f.viscosity_Pa_s * diameter_m / eps +
          Real(1.75) * f.density_kg_per_m3 * slip_m_per_s * diameter_m * diameter_m);
}

/// Gidaspow (1994) switch at eps = 0.8 (as in Table 1).
template <class Power = ExactReynoldsPower>
inline Real gidaspow_drag(const FluidProperties& f, Real eps, Real d, Real slip, Power&& power = {}) {
  return eps < Real(0.8) ? ergun_drag(f, eps, d, slip) : wen_yu_drag(f, eps, d, slip, power);
}

/// Huilin-Gidaspow smooth blend of the two branches (removes the ~15 % jump at eps = 0.8):
/// phi = 1/2 + arctan(262.5 (eps - 0.8)) / pi weights Wen-Yu.
template <class Power = ExactReynoldsPower>
inline Real blended_gidaspow_drag(const FluidProperties& f, Real eps, Real d, Real slip,
                                  Power&& power = {}) {
  const Real phi = Real(0.5) + std::atan(Real(262.5) * (eps - Real(0.8))) / kPi;
  return (1 - phi) * ergun_drag(f, eps, d, slip) + phi * wen_yu_drag(f, eps, d, slip, power);
}

/// Stokes drag on a sphere in creeping flow, K = 3 pi mu D (no porosity dependence).
template <class Power = ExactReynoldsPower>
inline Real stokes_drag(const FluidProperties& f, Real /*eps*/, Real d, Real /*slip*/, Power&& = {}) {
  return 3 * kPi * f.viscosity_Pa_s * d;
}

}  // namespace afloc::drag
