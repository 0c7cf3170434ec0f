#pragma once
// Chimmili et al. (1998) kinetics of the mean floc radius, paper section 2.2:
//   Eq 17  dn/dt = -(32/3) n^2 R_F^3 gamma beta                 (no fragmentation, Levich count)
//   Eq 18  R_F/R_p = exp(8 phi gamma beta t / (3 pi))          (its solution, n R_F^3 fixed)
//   Eq 19  dn/dt = -(8 phi gamma beta / pi) (n - n_eq)         (pi in the denominator: notes 2)
//   Eq 20  R_F = R_eq / [1 + ((R_eq/R_p)^3 - 1) exp(-8 phi gamma beta t / pi)]^(1/3)
// Eq 20 is the exact solution of Eq 19 with R_F = R_p (n0/n)^(1/3), n0 = 3 phi/(4 pi R_p^3).
// See docs/reference_models.md.
#include <vector>

#include "core/real.hpp"
#include "reference/cvode_integrator.hpp"

namespace afloc::reference {

/// Inputs of Eq 17-20 (SI).
struct ChimmiliParameters {
  Real primary_radius_m = 0.5e-6;      ///< R_p
  Real equilibrium_radius_m = 5e-6;    ///< R_eq (Eq 19-20 only)
  Real volume_fraction = 0.0303;       ///< phi, 3D particulate volume fraction
  Real shear_rate_1_per_s = 9375;      ///< gamma
  Real collision_efficiency = 0.053;   ///< beta in [0, 1]
};

/// Throws afloc::InputError when a parameter is out of range (R_p, R_eq > 0; phi in [0,1);
/// gamma >= 0; beta in [0,1]). check_equilibrium = false skips R_eq (Eq 17-18).
void validate(const ChimmiliParameters& p, bool check_equilibrium = true);

/// k = 8 phi gamma beta / pi, 1/s: the rate constant of Eq 19 and the exponent of Eq 20.
Real chimmili_rate_constant_1_per_s(const ChimmiliParameters& p);

/// Eq 20: mean floc radius R_F (m) at time t_s (s).
Real chimmili_radius_m(const ChimmiliParameters& p, Real t_s);

/// Eq 18: floc radius (m) without fragmentation at time t_s (s); R_eq is not used.
Real no_fragmentation_radius_m(const ChimmiliParameters& p, Real t_s);

/// A radius history computed by CVODE.
struct RadiusHistory {
  std::vector<Real> time_s;     ///< output times
  std::vector<Real> radius_m;   ///< R_F at those times
  CvodeStats stats;             ///< CVODE counters of the solve
};

/// Eq 19 by CVODE (state x = n/n0, dimensionless), R_F = R_p x^(-1/3). times_s ascending,
/// starting at >= 0; the solve starts at t = 0 from n = n0 (all primaries). Tolerances of
/// `options` apply to x.
RadiusHistory solve_chimmili_ode(const ChimmiliParameters& p, const std::vector<Real>& times_s,
                                 const CvodeOptions& options);

/// Eq 17 by CVODE with R_F^3 = R_p^3 n0/n (flocs keep their volume), same state and output.
RadiusHistory solve_no_fragmentation_ode(const ChimmiliParameters& p,
                                         const std::vector<Real>& times_s,
                                         const CvodeOptions& options);

}  // namespace afloc::reference
