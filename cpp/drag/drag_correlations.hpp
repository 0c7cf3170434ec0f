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

/// C_D Re_p of the Schiller-Naumann correlation used by Wen and Yu (Table 1).
inline Real drag_coefficient_times_reynolds(Real re) {
  if (re < 1000) return 24 * (1 + Real(0.15) * std::pow(re, Real(0.687)));
  return Real(0.44) * re;
}

/// Wen-Yu momentum-exchange coefficient per unit particle volume, beta/(1-eps), kg/(m^3 s).
inline Real wen_yu_coefficient(const FluidProperties& f, Real eps, Real diameter_m, Real slip_m_per_s) {
  const Real re = f.density_kg_per_m3 * eps * diameter_m * slip_m_per_s / f.viscosity_Pa_s;
  const Real voidage = eps < 1 ? std::pow(eps, Real(-2.65)) : Real(1);
  return Real(0.75) * drag_coefficient_times_reynolds(re) * f.viscosity_Pa_s /
         (diameter_m * diameter_m) * voidage;
}

/// Ergun momentum-exchange coefficient per unit particle volume, beta/(1-eps), kg/(m^3 s).
inline Real ergun_coefficient(const FluidProperties& f, Real eps, Real diameter_m, Real slip_m_per_s) {
  return 150 * (1 - eps) * f.viscosity_Pa_s / (eps * diameter_m * diameter_m) +
         Real(1.75) * f.density_kg_per_m3 * slip_m_per_s / diameter_m;
}

/// Gidaspow (1994) switch at eps = 0.8 (as in Table 1).
inline Real gidaspow_coefficient(const FluidProperties& f, Real eps, Real d, Real slip) {
  return eps < Real(0.8) ? ergun_coefficient(f, eps, d, slip) : wen_yu_coefficient(f, eps, d, slip);
}

/// Huilin-Gidaspow smooth blend of the two branches (removes the ~15 % jump at eps = 0.8):
/// phi = 1/2 + arctan(262.5 (eps - 0.8)) / pi weights Wen-Yu.
inline Real blended_gidaspow_coefficient(const FluidProperties& f, Real eps, Real d, Real slip) {
  const Real phi = Real(0.5) + std::atan(Real(262.5) * (eps - Real(0.8))) / kPi;
  return (1 - phi) * ergun_coefficient(f, eps, d, slip) + phi * wen_yu_coefficient(f, eps, d, slip);
}

/// Stokes drag per unit particle volume for a sphere, 18 mu / D^2, kg/(m^3 s).
inline Real stokes_coefficient(const FluidProperties& f, Real /*eps*/, Real d, Real /*slip*/) {
  return 18 * f.viscosity_Pa_s / (d * d);
}

}  // namespace afloc::drag
