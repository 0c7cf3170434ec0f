#include "analysis/fractal_dimension.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"

namespace afloc::analysis {

FractalFit fit_log_log(const std::vector<Real>& x, const std::vector<Real>& y) {
  FractalFit f;
  const std::size_t m = x.size();
  f.points_used = m;
  if (m < 3) {
    f.message = "fewer than 3 points in the window";
    return f;
  }
  Real mx = 0, my = 0;
  for (std::size_t i = 0; i < m; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<Real>(m);
  my /= static_cast<Real>(m);
  Real sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < m; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 1e-24 * (1 + mx * mx))) {
    f.message = "no spread in ln(R_F/R_p): the slope is undefined";
    return f;
  }
  const Real b = sxy / sxx, a = my - b * mx;
  Real ssr = 0;
  for (std::size_t i = 0; i < m; ++i) ssr += (y[i] - a - b * x[i]) * (y[i] - a - b * x[i]);
  const Real s2 = ssr / static_cast<Real>(m - 2);
  f.fractal_dimension = b;
  f.standard_error = std::sqrt(s2 / sxx);
  f.prefactor = std::exp(a);
  f.prefactor_log_se = std::sqrt(s2 * (1.0 / static_cast<Real>(m) + mx * mx / sxx));
  f.r_squared = syy > 0 ? 1 - ssr / syy : 1;
  f.ok = true;
  return f;
}

namespace {

std::string number(Real v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

// The validity tests shared by both forms, after the regression: lever arm in R_F/R_p and the
// standard error of d_f.
void judge(FractalFit& f, Real r_lo, Real r_hi, const FractalValidity& v) {
  if (!f.ok) return;
  if (!(r_hi >= v.min_radius_ratio * r_lo)) {
    f.ok = false;
    f.message = "R_F/R_p spans only [" + number(r_lo) + ", " + number(r_hi) + "], less than a factor " +
                number(v.min_radius_ratio) + ": too short a lever arm for a slope";
  } else if (!(f.standard_error <= v.max_standard_error)) {
    f.ok = false;
    f.message = "standard error of d_f " + number(f.standard_error) + " > " + number(v.max_standard_error);
  }
}

}  // namespace

FractalFit fit_fractal_dimension_over_time(const std::vector<Real>& time_s,
                                           const std::vector<Real>& mean_radius_over_Rp,
                                           const std::vector<Real>& mean_primaries,
                                           Real t_min_s, Real t_max_s, const FractalValidity& v) {
  if (time_s.size() != mean_radius_over_Rp.size() || time_s.size() != mean_primaries.size())
    throw InputError("fit_fractal_dimension_over_time: series of different lengths");
  std::vector<Real> x, y;
  Real t_first = 0, t_last = 0, r_lo = 0, r_hi = 0, n_max = 0;
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (time_s[i] < t_min_s || time_s[i] > t_max_s) continue;
    n_max = std::max(n_max, mean_primaries[i]);
    if (!(mean_primaries[i] >= v.min_mean_primaries) || !(mean_primaries[i] > 1) || !(mean_radius_over_Rp[i] > 0))
      continue;
    if (x.empty()) {
      t_first = time_s[i];
      r_lo = r_hi = mean_radius_over_Rp[i];
    }
    t_last = time_s[i];
    r_lo = std::min(r_lo, mean_radius_over_Rp[i]);
    r_hi = std::max(r_hi, mean_radius_over_Rp[i]);
    x.push_back(std::log(mean_radius_over_Rp[i]));
    y.push_back(std::log(mean_primaries[i]));
  }
  FractalFit f = fit_log_log(x, y);
  f.method = "time series (paper Figure 7): ln of Eq 22 against ln of Eq 21, over snapshots";
  f.window_start = t_first;
  f.window_end = t_last;
  std::ostringstream rule;
  if (t_min_s <= 0 && std::isinf(t_max_s))
    rule << "snapshots with mean primaries per floc >= " << v.min_mean_primaries;
  else
    rule << "snapshots with t in [" << t_min_s << ", " << t_max_s << "] s and mean primaries per floc >= "
         << v.min_mean_primaries;
  f.window_rule = rule.str();
  if (x.size() < v.min_points) {
    f.ok = false;
    f.message = std::to_string(x.size()) + " snapshots with mean primaries per floc >= " + number(v.min_mean_primaries) +
                " (largest " + number(n_max) + "), fewer than " + std::to_string(v.min_points) +
                ": singlets and small flocs dominate the means, which then follow the mix, not d_f";
    return f;
  }
  judge(f, r_lo, r_hi, v);
  return f;
}

FractalFit fit_fractal_dimension_per_floc(const std::vector<long>& primaries,
                                          const std::vector<Real>& radius_over_Rp, const FractalValidity& v) {
  if (primaries.size() != radius_over_Rp.size())
    throw InputError("fit_fractal_dimension_per_floc: series of different lengths");
  std::vector<Real> x, y;
  Real lo = 0, hi = 0;
  long n_max = 0;
  for (std::size_t i = 0; i < primaries.size(); ++i) {
    n_max = std::max(n_max, primaries[i]);
    if (primaries[i] < std::max(2L, v.min_primaries) || !(radius_over_Rp[i] > 0)) continue;
    const Real r = radius_over_Rp[i];
    lo = x.empty() ? r : std::min(lo, r);
    hi = x.empty() ? r : std::max(hi, r);
    x.push_back(std::log(r));
    y.push_back(std::log(static_cast<Real>(primaries[i])));
  }
  FractalFit f = fit_log_log(x, y);
  f.method = "per floc: ln n_p against ln(R_F/R_p) across the flocs of one snapshot";
  f.window_start = lo;
  f.window_end = hi;
  f.window_rule = "flocs of >= " + std::to_string(std::max(2L, v.min_primaries)) +
                  " primaries; window is their R_F/R_p range";
  if (x.size() < std::max<std::size_t>(3, v.min_flocs)) {
    f.ok = false;
    f.message = std::to_string(x.size()) + " flocs of >= " + std::to_string(std::max(2L, v.min_primaries)) +
                " primaries (largest floc " + std::to_string(n_max) + "), fewer than " +
                std::to_string(std::max<std::size_t>(3, v.min_flocs));
    return f;
  }
  // Equivalent-area radius (R_F = R_p sqrt(n_p) for equal primaries): n_p = (R_F/R_p)^2 holds by
  // construction, so the slope 2 measures nothing about the flocs' structure.
  bool equivalent_area = true;
  for (std::size_t i = 0; i < x.size() && equivalent_area; ++i)
    equivalent_area = std::abs(2 * x[i] - y[i]) < 1e-9;
  if (equivalent_area) {
    f.ok = false;
    f.message = "R_F is the equivalent-area radius (R_F/R_p = sqrt(n_p) for every floc), for which d_f = 2 by "
                "construction: rerun with &output floc_radius = \"gyration\" to measure d_f";
    return f;
  }
  judge(f, lo, hi, v);
  return f;
}

}  // namespace afloc::analysis
