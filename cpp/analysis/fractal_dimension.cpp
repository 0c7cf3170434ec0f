#include "analysis/fractal_dimension.hpp"

#include <algorithm>
#include <cmath>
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

FractalFit fit_fractal_dimension_over_time(const std::vector<Real>& time_s,
                                           const std::vector<Real>& mean_radius_over_Rp,
                                           const std::vector<Real>& mean_primaries,
                                           Real t_min_s, Real t_max_s) {
  if (time_s.size() != mean_radius_over_Rp.size() || time_s.size() != mean_primaries.size())
    throw InputError("fit_fractal_dimension_over_time: series of different lengths");
  std::vector<Real> x, y;
  Real t_first = 0, t_last = 0;
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (time_s[i] < t_min_s || time_s[i] > t_max_s) continue;
    if (!(mean_primaries[i] > 1) || !(mean_radius_over_Rp[i] > 0)) continue;
    if (x.empty()) t_first = time_s[i];
    t_last = time_s[i];
    x.push_back(std::log(mean_radius_over_Rp[i]));
    y.push_back(std::log(mean_primaries[i]));
  }
  FractalFit f = fit_log_log(x, y);
  f.window_start = t_first;
  f.window_end = t_last;
  std::ostringstream rule;
  rule << "time-series points with t in [" << t_min_s << ", " << t_max_s
       << "] s and mean primaries per floc > 1";
  f.window_rule = rule.str();
  return f;
}

FractalFit fit_fractal_dimension_per_floc(const std::vector<long>& primaries,
                                          const std::vector<Real>& radius_over_Rp) {
  if (primaries.size() != radius_over_Rp.size())
    throw InputError("fit_fractal_dimension_per_floc: series of different lengths");
  std::vector<Real> x, y;
  Real lo = 0, hi = 0;
  for (std::size_t i = 0; i < primaries.size(); ++i) {
    if (primaries[i] < 2 || !(radius_over_Rp[i] > 0)) continue;
    const Real r = radius_over_Rp[i];
    lo = x.empty() ? r : std::min(lo, r);
    hi = x.empty() ? r : std::max(hi, r);
    x.push_back(std::log(r));
    y.push_back(std::log(static_cast<Real>(primaries[i])));
  }
  FractalFit f = fit_log_log(x, y);
  f.window_start = lo;
  f.window_end = hi;
  f.window_rule = "flocs of >= 2 primaries in one snapshot; window is their R_F/R_p range";
  return f;
}

}  // namespace afloc::analysis
