#include "analysis/chimmili_fit.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/constants.hpp"
#include "analysis/special_functions.hpp"
#include "core/error.hpp"

namespace afloc::analysis {

namespace {

// Residuals r_i = y_i - Eq 20 (t_i; R_eq/R_p = x0, beta = x1), in units of R_p.
struct Eq20Residuals : Eigen::DenseFunctor<Real> {
  const std::vector<Real>& t;
  const std::vector<Real>& y;
  std::vector<Real> w;  // 1/sigma_i
  Real k_per_beta;  // 8 phi gamma / pi (Eq 19-20)
  Eq20Residuals(const std::vector<Real>& t_, const std::vector<Real>& y_, std::vector<Real> w_, Real kpb)
      : Eigen::DenseFunctor<Real>(2, static_cast<int>(t_.size())), t(t_), y(y_), w(std::move(w_)), k_per_beta(kpb) {}

  static Real model(Real r, Real k, Real ti) {
    return r / std::cbrt(1 + (r * r * r - 1) * std::exp(-k * ti));
  }
  int operator()(const InputType& x, ValueType& f) const {
    for (std::size_t i = 0; i < t.size(); ++i) f[static_cast<Eigen::Index>(i)] = w[i] * (y[i] - model(x[0], k_per_beta * x[1], t[i]));
    return 0;
  }
  // Analytic Jacobian of the residuals (minus the model's derivatives):
  // D = 1 + (r^3 - 1) E, E = exp(-k t);  dR/dr = D^(-1/3) - r^3 E D^(-4/3);
  // dR/dbeta = (r/3) D^(-4/3) (r^3 - 1) t E (8 phi gamma / pi).
  int df(const InputType& x, JacobianType& J) const {
    const Real r = x[0], k = k_per_beta * x[1];
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Real E = std::exp(-k * t[i]);
      const Real D = 1 + (r * r * r - 1) * E;
      const Real D43 = std::pow(D, -4.0 / 3.0);
      const auto row = static_cast<Eigen::Index>(i);
      J(row, 0) = -w[i] * (std::pow(D, -1.0 / 3.0) - r * r * r * E * D43);
      J(row, 1) = -w[i] * (r / 3.0) * D43 * (r * r * r - 1) * t[i] * E * k_per_beta;
    }
    return 0;
  }
};

// Weighted sum of squares of Eq 20 at any (R_eq/R_p, beta), its limits included, and the
// profile likelihood of each parameter (docs/analysis.md, "Chimmili fit: which parameters
// the data determine").
class Eq20Profile {
 public:
  Eq20Profile(const std::vector<Real>& t, const std::vector<Real>& y, const std::vector<Real>& w, Real kpb)
      : t_(t), y_(y), w_(w), kpb_(kpb) {}

  // Eq 20 with its limits: R = 1 at t = 0, beta = 0 or r = 1 (no growth); R = r for t > 0 when
  // beta -> infinity (the plateau at once); R = exp(k t / 3) when r -> infinity (Eq 18: no
  // fragmentation, exponential growth).
  Real model(Real r, Real b, Real ti) const {
    if (ti == 0 || b == 0 || r == 1) return 1;
    if (std::isinf(b)) return r;
    const Real k = kpb_ * b;
    if (std::isinf(r)) return std::exp(k * ti / 3);
    return r / std::cbrt(1 + (r * r * r - 1) * std::exp(-k * ti));
  }
  Real ssr(Real r, Real b) const {
    Real s = 0;
    for (std::size_t i = 0; i < t_.size(); ++i) {
      const Real e = w_[i] * (y_[i] - model(r, b, t_[i]));
      s += e * e;
    }
    return std::isfinite(s) ? s : std::numeric_limits<Real>::infinity();
  }
  // Profile of R_eq/R_p: min over beta in (0, infinity]. r = 1 gives the no-growth line.
  Real profile_radius(Real r) const {
    if (r == 1) return ssr(1, 1);
    // beta on a log10 grid over [1e-10, 1e4], refined by golden section; beta -> infinity apart
    const Real at_inf = ssr(r, std::numeric_limits<Real>::infinity());
    return std::min(at_inf, minimise_log10([&](Real z) { return ssr(r, std::pow(10.0, z)); }, -10, 4));
  }
  // Profile of beta: min over R_eq/R_p in (1, infinity]. beta = 0 gives the no-growth line.
  Real profile_efficiency(Real b) const {
    if (b == 0) return ssr(1, 1);
    const Real at_inf = ssr(std::numeric_limits<Real>::infinity(), b);
    return std::min(at_inf, minimise_log10([&](Real z) { return ssr(1 + std::pow(10.0, z), b); }, -6, 8));
  }

 private:
  // Minimum of f over z in [lo, hi]: a grid of 29 points (a half decade apart at most), then
  // golden section on the bracket of the best grid point (25 steps: 0.618^25 ~ 6e-6 of it; the
  // SSR, quadratic at its minimum, is then exact to ~1e-10 relative).
  template <class F>
  static Real minimise_log10(F f, Real lo, Real hi) {
    const int n = 28;
    int best = 0;
    Real fbest = std::numeric_limits<Real>::infinity();
    for (int i = 0; i <= n; ++i) {
      const Real v = f(lo + (hi - lo) * i / n);
      if (v < fbest) {
        fbest = v;
        best = i;
      }
    }
    Real a = lo + (hi - lo) * std::max(best - 1, 0) / n, c = lo + (hi - lo) * std::min(best + 1, n) / n;
    const Real g = (std::sqrt(5.0) - 1) / 2;
    Real x1 = c - g * (c - a), x2 = a + g * (c - a), f1 = f(x1), f2 = f(x2);
    for (int it = 0; it < 25; ++it) {
      if (f1 < f2) {
        c = x2; x2 = x1; f2 = f1; x1 = c - g * (c - a); f1 = f(x1);
      } else {
        a = x1; x1 = x2; f1 = f2; x2 = a + g * (c - a); f2 = f(x2);
      }
    }
    return std::min({fbest, f1, f2});
  }
  const std::vector<Real>& t_;
  const std::vector<Real>& y_;
  const std::vector<Real>& w_;
  Real kpb_;
};

// One end of a profile-likelihood interval. `value(u)` maps u >= 0 to the parameter, value(0) =
// the estimate, value(u -> infinity) = `edge` (the physical bound 1 or 0, or infinity); the
// search doubles the distance in u-steps of ln 2 and bisects the crossing of `threshold`. Returns
// `edge` when the profile at the edge itself stays under the threshold (not bounded on that side).
template <class Profile, class Value>
Real interval_end(const Profile& profile, Value value, Real edge, Real threshold) {
  if (profile(edge) <= threshold) return edge;
  Real inside = 0, outside = 0;
  bool crossed = false;
  for (int j = 1; j <= 80 && !crossed; ++j) {
    outside = j * std::log(2.0);
    if (profile(value(outside)) > threshold) crossed = true;
    else inside = outside;
  }
  if (!crossed) return edge;
  for (int it = 0; it < 14; ++it) {  // ln 2 / 2^14: the end to ~4e-5 relative, past the 3 digits shown
    const Real mid = 0.5 * (inside + outside);
    (profile(value(mid)) > threshold ? outside : inside) = mid;
  }
  return value(0.5 * (inside + outside));
}

// Identification of one parameter from its interval [lo, hi], its estimate and Wald se.
ParameterIdentification identify(const char* name, Real estimate, Real se, Real lo, Real hi, Real bound,
                                 const char* open_below_means, const char* open_above_means) {
  ParameterIdentification id;
  id.lower_95 = lo;
  id.upper_95 = hi;
  id.relative_se = se / std::abs(estimate);
  std::ostringstream why;
  auto num = [](Real v) {
    std::ostringstream s;
    s << std::setprecision(3) << v;
    return s.str();
  };
  if (std::isinf(hi) && lo <= bound)
    why << "the data bound " << name << " neither from below nor from above (95 % profile likelihood)";
  else if (std::isinf(hi))
    why << name << " is only bounded from below, > " << num(lo) << " at 95 % (profile likelihood): "
        << open_above_means;
  else if (lo <= bound)
    why << name << " is only bounded from above, < " << num(hi) << " at 95 % (profile likelihood): "
        << open_below_means;
  else if (!(id.relative_se <= kChimmiliMaxRelativeSe))
    why << "relative standard error " << num(id.relative_se) << " > " << kChimmiliMaxRelativeSe
        << " (the Jacobian at the optimum is nearly singular in " << name << ")";
  id.reason = why.str();
  id.determined = id.reason.empty();
  return id;
}

}  // namespace

std::vector<Real> eq20_curve(Real r, Real k, const std::vector<Real>& time_s) {
  std::vector<Real> y;
  for (Real t : time_s) y.push_back(r / std::cbrt(1 + (r * r * r - 1) * std::exp(-k * t)));
  return y;
}

Real plateau_mean(const std::vector<Real>& values, Real fraction) {
  if (values.empty()) return 0;
  const std::size_t n = values.size();
  const std::size_t first = n - std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(fraction * static_cast<Real>(n))));
  Real s = 0;
  for (std::size_t i = first; i < n; ++i) s += values[i];
  return s / static_cast<Real>(n - first);
}

ChimmiliFit fit_chimmili(const std::vector<Real>& time_s, const std::vector<Real>& radius_over_Rp,
                         const reference::ChimmiliParameters& fixed,
                         const std::vector<Real>& sigma) {
  ChimmiliFit fit;
  fit.parameters = fixed;
  if (time_s.size() != radius_over_Rp.size())
    throw InputError("fit_chimmili: time and radius series of different lengths");
  fit.points = time_s.size();
  if (fit.points < 4) {
    fit.message = "fewer than 4 points";
    return fit;
  }
  const Real kpb = 8 * fixed.volume_fraction * fixed.shear_rate_1_per_s / kPi;
  if (!(kpb > 0)) {
    fit.message = "phi * gamma is zero: beta cannot be fitted";
    return fit;
  }
  std::vector<Real> w(time_s.size(), 1.0);
  if (!sigma.empty()) {
    if (sigma.size() != time_s.size()) throw InputError("fit_chimmili: sigma has the wrong length");
    for (std::size_t i = 0; i < sigma.size(); ++i) {
      if (!(sigma[i] > 0)) throw InputError("fit_chimmili: every sigma must be > 0");
      w[i] = 1 / sigma[i];
    }
  }
  Eq20Residuals f(time_s, radius_over_Rp, w, kpb);
  Eigen::VectorXd x(2);
  x[0] = std::max(plateau_mean(radius_over_Rp), 1.0 + 1e-6);
  // Scan beta on a log grid for a start inside the basin of the least-squares minimum.
  Real best = std::numeric_limits<Real>::infinity();
  Eigen::VectorXd res(static_cast<Eigen::Index>(fit.points));
  Eigen::VectorXd trial = x;
  for (int i = 0; i <= 60; ++i) {
    trial[1] = std::pow(10.0, -6.0 + 6.0 * i / 60);
    f(trial, res);
    if (res.squaredNorm() < best) {
      best = res.squaredNorm();
      x[1] = trial[1];
    }
  }
  Eigen::LevenbergMarquardt<Eq20Residuals> lm(f);
  lm.setXtol(1e-12);
  lm.setFtol(1e-12);
  lm.setMaxfev(2000);
  const auto status = lm.minimize(x);
  fit.iterations = static_cast<int>(lm.iterations());
  f(x, res);
  const Real ssr = res.squaredNorm();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(fit.points), 2);
  f.df(x, J);
  const Real s2 = ssr / static_cast<Real>(fit.points - 2);
  const Eigen::Matrix2d cov = s2 * (J.transpose() * J).inverse();
  fit.equilibrium_radius_over_Rp = x[0];
  fit.collision_efficiency = x[1];
  fit.equilibrium_radius_over_Rp_se = std::sqrt(std::max(cov(0, 0), 0.0));
  fit.collision_efficiency_se = std::sqrt(std::max(cov(1, 1), 0.0));
  fit.correlation = cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1));
  Real ssr_plain = 0;  // unweighted, in R_p
  for (std::size_t i = 0; i < fit.points; ++i) ssr_plain += res[static_cast<Eigen::Index>(i)] * res[static_cast<Eigen::Index>(i)] / (w[i] * w[i]);
  fit.rms_residual = std::sqrt(ssr_plain / static_cast<Real>(fit.points));
  fit.parameters.equilibrium_radius_m = x[0] * fixed.primary_radius_m;
  fit.parameters.collision_efficiency = x[1];
  const bool converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::CosinusTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::FtolTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::XtolTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::GtolTooSmall;
  fit.ok = converged && std::isfinite(ssr) && x[0] > 0 && x[1] > 0 && std::isfinite(cov(0, 0));
  fit.message = "Levenberg-Marquardt status " + std::to_string(static_cast<int>(status));
  if (x[1] > 1) fit.message += "; fitted beta > 1 is unphysical (collision efficiency)";
  if (!fit.ok) return fit;

  // Profile likelihood (docs/analysis.md): the 95 % interval of each parameter is where the
  // profile SSR exceeds the least SSR by at most s^2 F_{1, m-2; 0.95} = s^2 t_{0.975, m-2}^2.
  const Eq20Profile profile(time_s, radius_over_Rp, w, kpb);
  const Real inf = std::numeric_limits<Real>::infinity();
  const Real ssr_min = std::min({ssr, profile.profile_radius(inf), profile.profile_efficiency(inf)});
  const Real q = std::pow(student_t_quantile(0.975, static_cast<Real>(fit.points - 2)), 2);
  const Real threshold = ssr_min + std::max(ssr_min / static_cast<Real>(fit.points - 2), 0.0) * q +
                         1e-12 * (ssr_min + 1e-300);  // rounding of the sums: exact data have s = 0
  const Real r_hat = x[0], b_hat = x[1];
  if (!(r_hat > 1)) {
    fit.equilibrium_radius_id.reason = fit.collision_efficiency_id.reason =
        "fitted R_eq/R_p <= 1: the data show no growth for Eq 20 to describe";
    return fit;
  }
  auto pr = [&](Real r) { return profile.profile_radius(r); };
  auto pb = [&](Real b) { return profile.profile_efficiency(b); };
  const Real r_lo = interval_end(pr, [&](Real u) { return 1 + (r_hat - 1) * std::exp(-u); }, 1.0, threshold);
  const Real r_hi = interval_end(pr, [&](Real u) { return 1 + (r_hat - 1) * std::exp(u); }, inf, threshold);
  const Real b_lo = interval_end(pb, [&](Real u) { return b_hat * std::exp(-u); }, 0.0, threshold);
  const Real b_hi = interval_end(pb, [&](Real u) { return b_hat * std::exp(u); }, inf, threshold);
  fit.equilibrium_radius_id =
      identify("R_eq/R_p", r_hat, fit.equilibrium_radius_over_Rp_se, r_lo, r_hi, 1.0,
               "R_eq/R_p = 1 (no growth at all) is consistent with the data",
               "the data show no slowdown toward a plateau (exponential growth, Eq 18, fits as well)");
  fit.collision_efficiency_id =
      identify("beta", b_hat, fit.collision_efficiency_se, b_lo, b_hi, 0.0,
               "beta = 0 (no growth) is consistent with the data",
               "the data show no growth phase, only the plateau");
  return fit;
}

}  // namespace afloc::analysis
