#pragma once
// Dynamic equilibrium of a time series (issue 11; docs/analysis.md, "Dynamic equilibrium"):
// the mean floc size has reached its plateau when the least-squares slope over a trailing
// window is indistinguishable from zero at 95 % and the change it allows over the window is
// small. Successive points of a run's time series are correlated, so the standard errors use
// an effective sample size n / tau_int from the integrated autocorrelation time tau_int.
#include <cstddef>
#include <limits>
#include <span>
#include <string>

#include "core/real.hpp"

namespace afloc::analysis {

/// How equilibrium is judged.
struct EquilibriumOptions {
  /// Trailing window as a fraction of the elapsed time t - t_0 (used when window_s <= 0).
  Real window_fraction = 0.25;
  /// Trailing window length in s; > 0 overrides window_fraction.
  Real window_s = 0;
  /// Two-sided confidence of the slope test and of the change bound.
  Real confidence = 0.95;
  /// Largest change of the fitted line over the window, relative to the window mean, that the
  /// upper confidence bound may allow: (|b| + t se_b) L / |mean| <= this.
  Real max_relative_change = 0.05;
  /// The onset's window mean must lie within this fraction of the plateau value.
  Real onset_relative_tolerance = 0.02;
  /// Fewest points in a window for it to be judged.
  std::size_t min_points = 20;
  /// Fewest effective (independent) points n / tau_int in a window.
  Real min_effective_points = 6;
  /// At most this many window starts are tried for the onset, spread evenly from the first
  /// sample to the start of the last window; the time reached is resolved to that spacing.
  std::size_t max_evaluations = 400;
  /// A window of more points is averaged in consecutive blocks of equal count down to at most
  /// this many block means before the fit (bounds the cost on long series; the block means
  /// carry the same mean and slope, and their own autocorrelation time).
  std::size_t max_window_points = 1000;
};

/// The test of one trailing window [window_start_s, window_end_s].
struct EquilibriumWindow {
  bool judged = false;           ///< false: too few points (or effective points) in the window
  bool passes = false;           ///< both criteria hold
  Real window_start_s = 0;       ///< first time in the window, s
  Real window_end_s = 0;         ///< last time in the window, s
  std::size_t points = 0;        ///< samples in the window
  Real autocorrelation_time = 1; ///< tau_int of the residuals, in samples (>= 1)
  Real effective_points = 0;     ///< points / tau_int
  Real mean = 0;                 ///< mean of the values in the window
  Real mean_standard_error = 0;  ///< sd sqrt(tau_int / n) of the values about their mean (judged windows)
  Real slope_per_s = 0;          ///< least-squares slope b, value units per s
  Real slope_standard_error_per_s = 0;  ///< OLS se of b times sqrt(tau_int)
  Real critical_t = 0;           ///< Student t quantile at (1 + confidence) / 2, n_eff - 2 dof
  Real relative_change = 0;      ///< b L / mean over the window length L
  Real relative_change_bound = 0;  ///< (|b| + t se_b) L / |mean|
};

/// The verdict on a series.
struct EquilibriumVerdict {
  bool reached = false;     ///< the last window passes
  std::string reason;       ///< why not reached (or, when reached, the criteria in words)
  /// The onset of the plateau, s: the start of the earliest window of the last window's length
  /// that passes both criteria and whose mean lies within onset_relative_tolerance of the
  /// plateau value; NaN when not reached.
  Real time_reached_s = 0;
  /// Plateau value: the mean of the last window, with its autocorrelation-aware standard
  /// error; NaN when not reached.
  Real plateau_value = 0;
  Real plateau_standard_error = 0;
  EquilibriumWindow last_window;  ///< the test of the last trailing window (always filled)
  EquilibriumWindow onset_window; ///< the test of the window starting at time_reached_s (when reached)
  std::size_t windows_judged = 0; ///< number of onset windows tried
};

/// Integrated autocorrelation time of x in samples, tau = 1 + 2 sum_k rho_k, with the sum cut
/// by Geyer's initial positive sequence (pairs rho_2m + rho_2m+1 summed while positive);
/// at least 1 and at most max_tau (the sum stops once it passes max_tau). x is used about its
/// own mean.
Real integrated_autocorrelation_time(std::span<const Real> x,
                                     Real max_tau = std::numeric_limits<Real>::infinity());

/// Judges one trailing window: the samples with time in [t_end - window, t_end].
EquilibriumWindow judge_equilibrium_window(std::span<const Real> time_s,
                                           std::span<const Real> value, std::size_t end_index,
                                           const EquilibriumOptions& options);

/// Judges the series (time strictly increasing, same length as value, finite values).
/// Throws std::invalid_argument on mismatched lengths, non-increasing times or bad options.
EquilibriumVerdict detect_equilibrium(std::span<const Real> time_s, std::span<const Real> value,
                                      const EquilibriumOptions& options = {});

}  // namespace afloc::analysis
