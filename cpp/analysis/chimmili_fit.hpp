#pragma once
// Chimmili's Eq 20 fitted to a mean-radius curve by nonlinear least squares (Eigen's
// Levenberg-Marquardt), free parameters R_eq and beta, with gamma, phi and R_p from the run;
// each parameter is then judged identifiable or not by its profile likelihood
// (docs/analysis.md, "Chimmili fit: which parameters the data determine").
#include <limits>
#include <string>
#include <vector>

#include "core/real.hpp"
#include "reference/chimmili_model.hpp"

namespace afloc::analysis {

/// Whether the data determine one fitted parameter, and the evidence.
struct ParameterIdentification {
  bool determined = false;  ///< profile 95 % interval closed on both sides and relative se <= the limit
  Real lower_95 = std::numeric_limits<Real>::quiet_NaN();  ///< profile-likelihood 95 % lower limit (the physical
                                                           ///< bound, 1 for R_eq/R_p or 0 for beta, if not bounded)
  Real upper_95 = std::numeric_limits<Real>::quiet_NaN();  ///< upper limit (+inf if not bounded above)
  Real relative_se = std::numeric_limits<Real>::quiet_NaN();  ///< Wald se / estimate (from the Jacobian)
  std::string reason;       ///< why not determined, in words ("" when determined)
};

/// Result of the fit; uncertainties from the covariance s^2 (J^T W J)^-1, s^2 = SSR/(m-2).
struct ChimmiliFit {
  bool ok = false;                         ///< false: too few points or LM failed
  std::string message;                     ///< LM status or why not ok
  reference::ChimmiliParameters parameters;///< fitted R_eq and beta, inputs otherwise
  Real equilibrium_radius_over_Rp = 0;     ///< R_eq/R_p (LM estimate; see equilibrium_radius_id)
  Real equilibrium_radius_over_Rp_se = 0;  ///< its Wald standard error
  Real collision_efficiency = 0;           ///< beta (LM estimate; see collision_efficiency_id)
  Real collision_efficiency_se = 0;        ///< its Wald standard error
  ParameterIdentification equilibrium_radius_id;   ///< is R_eq/R_p determined by the data?
  ParameterIdentification collision_efficiency_id; ///< is beta determined by the data?
  Real correlation = 0;                    ///< correlation of the two estimates
  Real rms_residual = 0;                   ///< sqrt(SSR/m), in R_F/R_p
  std::size_t points = 0;                  ///< m
  int iterations = 0;                      ///< LM iterations
};

/// Largest relative standard error (se / estimate) a parameter may have and still be reported
/// as determined (beside a closed profile-likelihood interval).
inline constexpr Real kChimmiliMaxRelativeSe = 0.5;

/// Fits R_eq and beta of Eq 20 to (t, R_F/R_p). `fixed` gives R_p, phi and gamma (its R_eq and
/// beta are ignored). `sigma` (optional, same length, > 0) weights each point by 1/sigma^2
/// (weighted least squares: use the standard error of each snapshot's mean, since the PSD
/// widens as flocs grow); empty = unweighted. The covariance is scaled by the reduced
/// chi-square. Starting values: R_eq/R_p from the last fifth of the data, beta from a scan of
/// 61 values over [1e-6, 1] on a log grid. Then the profile likelihood of each parameter
/// (the other one re-minimised, its limits R_eq -> infinity, beta -> infinity included) gives
/// its 95 % interval {p : SSR_profile(p) - SSR_min <= s^2 t_{0.975, m-2}^2}; a parameter whose
/// interval runs to the edge of its physical range, or whose relative se exceeds
/// kChimmiliMaxRelativeSe, is "not determined" and the reason says which side is open.
ChimmiliFit fit_chimmili(const std::vector<Real>& time_s, const std::vector<Real>& radius_over_Rp,
                         const reference::ChimmiliParameters& fixed,
                         const std::vector<Real>& sigma = {});

/// Eq 20 as R_F/R_p at each time for R_eq/R_p = r and k = 8 phi gamma beta / pi (1/s).
std::vector<Real> eq20_curve(Real r, Real k_1_per_s, const std::vector<Real>& time_s);

/// Mean of the last `fraction` of the series (the plateau estimate of R_eq/R_p).
Real plateau_mean(const std::vector<Real>& values, Real fraction = 0.2);

}  // namespace afloc::analysis
