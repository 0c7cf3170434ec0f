#pragma once
// Fractal dimension by Eq 23, n_p-F = k (R_F/R_p)^d_f: ordinary least squares of ln n_p-F on
// ln(R_F/R_p); d_f is the slope, with its standard error and the window used. Two forms, each
// reported only where it is valid (docs/analysis.md, "Fractal dimension"):
//   per floc     the flocs of one snapshot with at least min_primaries primaries, across flocs;
//   time series  the paper's Figure 7: Eq 21 against Eq 22 over time, only at times where the
//                mean primaries per floc reaches min_mean_primaries (singlets and dimers,
//                R_F/R_p = 1 and sqrt 2 whatever d_f is, dominate the means before that).
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::analysis {

/// When an Eq 23 fit is valid; the defaults are those of `compare`.
struct FractalValidity {
  long min_primaries = 10;          ///< per floc: flocs smaller than this are left out
  std::size_t min_flocs = 5;        ///< per floc: fewest flocs (points) for a fit
  Real min_mean_primaries = 5;      ///< time series: fewest mean primaries per floc (Eq 22) at a point used
  std::size_t min_points = 5;       ///< time series: fewest points in the window
  Real min_radius_ratio = 2;        ///< largest / smallest R_F/R_p among the points (a slope needs a lever arm)
  Real max_standard_error = 0.1;    ///< a larger standard error of d_f: not determined
};

/// Result of a log-log regression.
struct FractalFit {
  bool ok = false;              ///< true: d_f determined (valid window, enough points, se small enough)
  std::string message;          ///< why not determined ("" when ok)
  std::string method;           ///< which form, in words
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
/// n_p-F >= validity.min_mean_primaries (and > 1).
FractalFit fit_fractal_dimension_over_time(const std::vector<Real>& time_s,
                                           const std::vector<Real>& mean_radius_over_Rp,
                                           const std::vector<Real>& mean_primaries,
                                           Real t_min_s, Real t_max_s,
                                           const FractalValidity& validity = {});

/// Eq 23 per floc within one snapshot (the flocs' own n_p against R_F/R_p), flocs of at least
/// validity.min_primaries primaries.
FractalFit fit_fractal_dimension_per_floc(const std::vector<long>& primaries,
                                          const std::vector<Real>& radius_over_Rp,
                                          const FractalValidity& validity = {});

/// Ordinary least squares y = a + b x with standard errors (used by both forms); ok means the
/// slope is defined (>= 3 points with spread in x), no validity test.
FractalFit fit_log_log(const std::vector<Real>& x, const std::vector<Real>& y);

}  // namespace afloc::analysis
