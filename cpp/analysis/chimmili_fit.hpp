#pragma once
// Chimmili's Eq 20 fitted to a mean-radius curve by nonlinear least squares (Eigen's
// Levenberg-Marquardt), free parameters R_eq and beta, with gamma, phi and R_p from the run;
// and the prediction from a measured beta (not a fit).
#include <string>
#include <vector>

#include "core/real.hpp"
#include "reference/chimmili_model.hpp"

namespace afloc::analysis {

/// Result of the fit; uncertainties from the covariance s^2 (J^T J)^-1, s^2 = SSR/(m-2).
struct ChimmiliFit {
  bool ok = false;                         ///< false: too few points or LM failed
  std::string message;                     ///< LM status or why not ok
  reference::ChimmiliParameters parameters;///< fitted R_eq and beta, inputs otherwise
  Real equilibrium_radius_over_Rp = 0;     ///< R_eq/R_p
  Real equilibrium_radius_over_Rp_se = 0;  ///< its standard error
  Real collision_efficiency = 0;           ///< beta
  Real collision_efficiency_se = 0;        ///< its standard error
  Real correlation = 0;                    ///< correlation of the two estimates
  Real rms_residual = 0;                   ///< sqrt(SSR/m), in R_F/R_p
  std::size_t points = 0;                  ///< m
  int iterations = 0;                      ///< LM iterations
};

/// Fits R_eq and beta of Eq 20 to (t, R_F/R_p). `fixed` gives R_p, phi and gamma (its R_eq and
/// beta are ignored). `sigma` (optional, same length, > 0) weights each point by 1/sigma^2
/// (weighted least squares: use the standard error of each snapshot's mean, since the PSD
/// widens as flocs grow); empty = unweighted. The covariance is scaled by the reduced
/// chi-square. Starting values: R_eq/R_p from the last fifth of the data, beta from a scan of
/// 61 values over [1e-6, 1] on a log grid.
ChimmiliFit fit_chimmili(const std::vector<Real>& time_s, const std::vector<Real>& radius_over_Rp,
                         const reference::ChimmiliParameters& fixed,
                         const std::vector<Real>& sigma = {});

/// Mean of the last `fraction` of the series (the plateau estimate of R_eq/R_p).
Real plateau_mean(const std::vector<Real>& values, Real fraction = 0.2);

}  // namespace afloc::analysis
