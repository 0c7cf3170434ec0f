// Dynamic equilibrium of a time series: the definition is in docs/analysis.md ("Dynamic
// equilibrium"); the header says what each number is.
#include "analysis/equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "analysis/special_functions.hpp"

namespace afloc::analysis {

namespace {

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

std::string format_number(Real x, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

std::string format_window(const EquilibriumWindow& w) {
  return "[" + format_number(w.window_start_s, 4) + ", " + format_number(w.window_end_s, 4) + "] s";
}

void check_options(const EquilibriumOptions& o) {
  if (!(o.window_s > 0) && !(o.window_fraction > 0 && o.window_fraction <= 1)) {
    throw std::invalid_argument("equilibrium: window_fraction must be in (0, 1] when window_s <= 0");
  }
  if (!(o.confidence > 0 && o.confidence < 1)) {
    throw std::invalid_argument("equilibrium: confidence must be in (0, 1)");
  }
  if (!(o.max_relative_change > 0)) {
    throw std::invalid_argument("equilibrium: max_relative_change must be > 0");
  }
  if (!(o.onset_relative_tolerance > 0)) {
    throw std::invalid_argument("equilibrium: onset_relative_tolerance must be > 0");
  }
  if (o.min_points < 3) throw std::invalid_argument("equilibrium: min_points must be >= 3");
  if (!(o.min_effective_points >= 3)) {
    throw std::invalid_argument("equilibrium: min_effective_points must be >= 3");
  }
  if (o.max_evaluations < 1) throw std::invalid_argument("equilibrium: max_evaluations must be >= 1");
  if (o.max_window_points < 3) throw std::invalid_argument("equilibrium: max_window_points must be >= 3");
}

}  // namespace

Real integrated_autocorrelation_time(std::span<const Real> x, Real max_tau) {
  const std::size_t n = x.size();
  if (n < 3) return 1;
  Real mean = 0;
  for (Real v : x) mean += v;
  mean /= static_cast<Real>(n);
  std::vector<Real> d(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = x[i] - mean;
  auto autocovariance = [&](std::size_t k) {
    Real c = 0;
    for (std::size_t i = 0; i + k < n; ++i) c += d[i] * d[i + k];
    return c / static_cast<Real>(n);  // the biased estimator: positive definite
  };
  const Real c0 = autocovariance(0);
  if (!(c0 > 0)) return 1;
  // Geyer's initial monotone sequence: Gamma_m = rho_2m + rho_2m+1, summed while positive and
  // forced non-increasing; tau = -1 + 2 sum_m Gamma_m = 1 + 2 sum_k>=1 rho_k.
  Real sum = 0;
  Real previous = std::numeric_limits<Real>::infinity();
  for (std::size_t m = 0; 2 * m + 1 < n; ++m) {
    Real gamma = (autocovariance(2 * m) + autocovariance(2 * m + 1)) / c0;
    if (!(gamma > 0)) break;
    gamma = std::min(gamma, previous);
    previous = gamma;
    sum += gamma;
    if (-1 + 2 * sum > max_tau) break;
  }
  const Real tau = -1 + 2 * sum;
  return std::clamp(tau, Real{1}, std::min(static_cast<Real>(n), max_tau));
}

namespace {

// The test of the samples i0..i1 (inclusive).
EquilibriumWindow judge_range(std::span<const Real> time_s, std::span<const Real> value, std::size_t i0,
                              std::size_t end_index, const EquilibriumOptions& options) {
  EquilibriumWindow w;
  const std::size_t n = end_index - i0 + 1;
  w.window_start_s = time_s[i0];
  w.window_end_s = time_s[end_index];
  w.points = n;
  if (n < options.min_points || n < 3) return w;

  // Block means of g consecutive samples when the window is long (g = 1 otherwise); the last
  // block takes the remainder.
  const std::size_t g = std::max<std::size_t>(1, (n + options.max_window_points - 1) /
                                                     std::max<std::size_t>(options.max_window_points, 1));
  std::vector<Real> t, y;
  for (std::size_t b = i0; b <= end_index; b += g) {
    const std::size_t e = std::min(b + g, end_index + 1);
    Real ts = 0, ys = 0;
    for (std::size_t i = b; i < e; ++i) {
      ts += time_s[i];
      ys += value[i];
    }
    t.push_back(ts / static_cast<Real>(e - b));
    y.push_back(ys / static_cast<Real>(e - b));
  }
  const std::size_t m = t.size();
  const Real mr = static_cast<Real>(m);
  if (m < 3) return w;

  Real t_mean = 0, y_mean = 0;
  for (std::size_t i = 0; i < m; ++i) {
    t_mean += t[i];
    y_mean += y[i];
  }
  t_mean /= mr;
  y_mean /= mr;
  Real sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < m; ++i) {
    sxx += (t[i] - t_mean) * (t[i] - t_mean);
    sxy += (t[i] - t_mean) * (y[i] - y_mean);
    syy += (y[i] - y_mean) * (y[i] - y_mean);
  }
  if (!(sxx > 0)) return w;
  const Real slope = sxy / sxx;
  std::vector<Real> residual(m), about_mean(m);
  Real ssr = 0;
  for (std::size_t i = 0; i < m; ++i) {
    residual[i] = y[i] - y_mean - slope * (t[i] - t_mean);
    about_mean[i] = y[i] - y_mean;
    ssr += residual[i] * residual[i];
  }
  // Correlated residuals inflate the variance of the OLS slope (a smooth regressor) and of the
  // mean by the same factor, their integrated autocorrelation time. Past m / min_effective the
  // window cannot be judged, so the sum stops there.
  const Real max_tau = mr / options.min_effective_points * 1.0000001;
  const Real tau = integrated_autocorrelation_time(residual, max_tau);
  w.autocorrelation_time = tau * static_cast<Real>(g);
  w.effective_points = mr / tau;
  w.mean = y_mean;
  w.slope_per_s = slope;
  w.slope_standard_error_per_s = std::sqrt(ssr / (mr - 2) / sxx * tau);
  const Real span_s = w.window_end_s - w.window_start_s;
  const Real scale = std::abs(y_mean);
  w.relative_change = scale > 0 ? slope * span_s / y_mean : kNaN;
  if (w.effective_points < options.min_effective_points) return w;
  w.judged = true;
  const Real tau_mean = integrated_autocorrelation_time(about_mean);
  w.mean_standard_error = std::sqrt(syy / (mr - 1) * tau_mean / mr);
  w.critical_t = student_t_quantile(0.5 * (1 + options.confidence), w.effective_points - 2);
  w.relative_change_bound =
      scale > 0 ? (std::abs(slope) + w.critical_t * w.slope_standard_error_per_s) * span_s / scale
                : std::numeric_limits<Real>::infinity();
  const bool slope_is_zero = std::abs(slope) <= w.critical_t * w.slope_standard_error_per_s;
  w.passes = slope_is_zero && w.relative_change_bound <= options.max_relative_change;
  return w;
}

}  // namespace

EquilibriumWindow judge_equilibrium_window(std::span<const Real> time_s,
                                           std::span<const Real> value, std::size_t end_index,
                                           const EquilibriumOptions& options) {
  const Real t_end = time_s[end_index];
  const Real length = options.window_s > 0 ? options.window_s
                                           : options.window_fraction * (t_end - time_s[0]);
  // First index with t >= t_end - length (times are increasing).
  const auto first = std::lower_bound(time_s.begin(), time_s.begin() + end_index, t_end - length);
  return judge_range(time_s, value, static_cast<std::size_t>(first - time_s.begin()), end_index, options);
}

EquilibriumVerdict detect_equilibrium(std::span<const Real> time_s, std::span<const Real> value,
                                      const EquilibriumOptions& options) {
  check_options(options);
  if (time_s.size() != value.size()) {
    throw std::invalid_argument("equilibrium: time and value series differ in length");
  }
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i]) || !std::isfinite(value[i])) {
      throw std::invalid_argument("equilibrium: non-finite time or value at index " + std::to_string(i));
    }
    if (i > 0 && !(time_s[i] > time_s[i - 1])) {
      throw std::invalid_argument("equilibrium: times must increase strictly (index " + std::to_string(i) + ")");
    }
  }
  EquilibriumVerdict v;
  v.time_reached_s = kNaN;
  v.plateau_value = kNaN;
  v.plateau_standard_error = kNaN;
  const std::size_t n = time_s.size();
  if (n < options.min_points) {
    v.reason = "not determined: " + std::to_string(n) + " points in the series, at least " +
               std::to_string(options.min_points) + " needed in a window";
    return v;
  }
  v.last_window = judge_equilibrium_window(time_s, value, n - 1, options);
  const EquilibriumWindow& last = v.last_window;
  const std::string pct_limit = format_number(100 * options.max_relative_change);
  const std::string conf = format_number(100 * options.confidence);
  const std::string change_text = format_number(100 * std::abs(last.relative_change)) + " %";
  if (!last.judged) {
    if (last.points >= options.min_points && std::abs(last.relative_change) > options.max_relative_change) {
      // Correlated over the window (a curved trend): the straight line's error is not known,
      // but a change this large is no plateau whatever its error.
      v.reason = "not reached: the mean " + std::string(last.slope_per_s > 0 ? "grows" : "falls") + " by " +
                 change_text + " over the last window " + format_window(last) + " (limit " + pct_limit +
                 " %; the residuals are correlated over the window: fewer than " +
                 format_number(options.min_effective_points) + " independent points)";
    } else if (last.points < options.min_points) {
      v.reason = "not determined: " + std::to_string(last.points) + " points in the last window " +
                 format_window(last) + ", at least " + std::to_string(options.min_points) + " needed";
    } else {
      v.reason = "not determined: the last window " + format_window(last) + " holds fewer than " +
                 format_number(options.min_effective_points) + " independent points (" +
                 std::to_string(last.points) + " points, autocorrelation time at least " +
                 format_number(last.autocorrelation_time) + " samples): run longer";
    }
    return v;
  }
  const std::string slope_text = format_number(last.slope_per_s) + " +- " +
                                 format_number(last.critical_t * last.slope_standard_error_per_s) +
                                 " per s (" + conf + " %)";
  if (!last.passes) {
    if (std::abs(last.slope_per_s) > last.critical_t * last.slope_standard_error_per_s) {
      v.reason = "not reached: the slope over the last window " + format_window(last) + " is " +
                 slope_text + ", not zero; the mean " +
                 (last.slope_per_s > 0 ? "grows" : "falls") + " by " + change_text + " over the window";
    } else {
      v.reason = "not determined: the slope over the last window " + format_window(last) + " is " +
                 slope_text + ", indistinguishable from zero, but the data allow a change of " +
                 format_number(100 * last.relative_change_bound) + " % over the window (limit " +
                 pct_limit + " %): too noisy or too short to tell";
    }
    return v;
  }
  // The onset: the start of the earliest window of the last window's length that passes both
  // criteria and whose mean lies within onset_relative_tolerance of the plateau (an early flat
  // stretch below the plateau, such as a slow start, is not the plateau). Starts are tried
  // forward from the first sample, at most max_evaluations of them up to the last window's
  // start (which passes, so one does).
  const Real length_s = last.window_end_s - last.window_start_s;
  const std::size_t last_start = static_cast<std::size_t>(
      std::lower_bound(time_s.begin(), time_s.end(), last.window_start_s) - time_s.begin());
  const std::size_t starts = std::min(last_start + 1, options.max_evaluations);
  v.onset_window = last;
  for (std::size_t k = 0; k < starts; ++k) {
    const std::size_t i0 =
        starts == 1 ? last_start
                    : static_cast<std::size_t>(std::llround(static_cast<Real>(k) * static_cast<Real>(last_start) /
                                                            static_cast<Real>(starts - 1)));
    const std::size_t i1 = static_cast<std::size_t>(
        std::upper_bound(time_s.begin() + i0, time_s.end(), time_s[i0] + length_s * (1 + 1e-12)) -
        time_s.begin() - 1);
    ++v.windows_judged;
    const EquilibriumWindow w = judge_range(time_s, value, i0, i1, options);
    if (w.passes && std::abs(w.mean - last.mean) <= options.onset_relative_tolerance * std::abs(last.mean)) {
      v.onset_window = w;
      break;
    }
  }
  v.reached = true;
  v.time_reached_s = v.onset_window.window_start_s;
  v.plateau_value = last.mean;
  v.plateau_standard_error = last.mean_standard_error;
  v.reason = "reached: over the last window " + format_window(last) + " the slope is " + slope_text +
             ", indistinguishable from zero, and the change it allows is " +
             format_number(100 * last.relative_change_bound) + " % (limit " + pct_limit +
             " %); the series is flat in this sense from " + format_number(v.time_reached_s, 4) + " s on";
  return v;
}

}  // namespace afloc::analysis
