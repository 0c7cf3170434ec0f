#include "analysis/chimmili_fit.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <cmath>
#include <limits>

#include "core/constants.hpp"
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

}  // namespace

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
  return fit;
}

}  // namespace afloc::analysis
