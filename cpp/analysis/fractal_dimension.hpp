#pragma once
// Average fractal dimension by Eq 23, n_p-F = k (R_F/R_p)^d_f: ordinary least squares of
// ln n_p-F on ln(R_F/R_p); d_f is the slope, with its standard error and the window used.
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::analysis {

/// Result of a log-log regression.
struct FractalFit {
  bool ok = false;              ///< false: fewer than 3 usable points, or no spread in x
  std::string message;          ///< why not ok
  Real fractal_dimension = 0;   ///< d_f, the slope
  Real standard_error = 0;      ///< of the slope, sqrt(s^2 / Sxx), s^2 = SSR/(m-2)
  Real prefactor = 0;           ///< k = exp(intercept)
  Real prefactor_log_se = 0;    ///< standard error of ln k
  Real r_squared = 0;           ///< coefficient of determination
  std::size_t points_used = 0;  ///< m
  Real window_start = 0;        ///< window actually used (time in s for the time-series form,
  Real window_end = 0;          ///<   R_F/R_p for the per-floc form)
  std::string window_rule;      ///< how the window was chosen, in words
};

/// Eq 23 over a time series of (R_F/R_p, n_p-F) pairs: points with t in [t_min, t_max] and
/// n_p-F > 1 (before any floc forms ln n = ln R = 0 carries no information on d_f).
FractalFit fit_fractal_dimension_over_time(const std::vector<Real>& time_s,
                                           const std::vector<Real>& mean_radius_over_Rp,
                                           const std::vector<Real>& mean_primaries,
                                           Real t_min_s, Real t_max_s);

/// Eq 23 per floc within one snapshot (the flocs' own n_p against R_F/R_p), singlets excluded.
FractalFit fit_fractal_dimension_per_floc(const std::vector<long>& primaries,
                                          const std::vector<Real>& radius_over_Rp);

/// Ordinary least squares y = a + b x with standard errors (used by both forms).
FractalFit fit_log_log(const std::vector<Real>& x, const std::vector<Real>& y);

}  // namespace afloc::analysis
