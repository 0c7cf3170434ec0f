#include "analysis/distribution_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "analysis/special_functions.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"

namespace afloc::analysis {

std::vector<Distribution> all_distributions() {
  return {Distribution::lognormal, Distribution::normal, Distribution::gamma, Distribution::weibull};
}

std::string distribution_name(Distribution d) {
  switch (d) {
    case Distribution::lognormal: return "lognormal";
    case Distribution::normal: return "normal";
    case Distribution::gamma: return "gamma";
    case Distribution::weibull: return "weibull";
  }
  return "?";
}

std::vector<std::string> parameter_names(Distribution d) {
  switch (d) {
    case Distribution::lognormal: return {"mu_log", "sigma_log"};
    case Distribution::normal: return {"mean", "sd"};
    case Distribution::gamma: return {"shape", "scale"};
    case Distribution::weibull: return {"shape", "scale"};
  }
  return {};
}

namespace {

Real log_pdf(Distribution d, const Real p[2], Real x) {
  switch (d) {
    case Distribution::lognormal: {
      if (!(x > 0)) return -std::numeric_limits<Real>::infinity();
      const Real z = (std::log(x) - p[0]) / p[1];
      return -0.5 * z * z - std::log(x * p[1] * std::sqrt(2 * kPi));
    }
    case Distribution::normal: {
      const Real z = (x - p[0]) / p[1];
      return -0.5 * z * z - std::log(p[1] * std::sqrt(2 * kPi));
    }
    case Distribution::gamma:
      if (!(x > 0)) return -std::numeric_limits<Real>::infinity();
      return (p[0] - 1) * std::log(x) - x / p[1] - std::lgamma(p[0]) - p[0] * std::log(p[1]);
    case Distribution::weibull:
      if (!(x > 0)) return -std::numeric_limits<Real>::infinity();
      return std::log(p[0] / p[1]) + (p[0] - 1) * std::log(x / p[1]) - std::pow(x / p[1], p[0]);
  }
  return 0;
}

Real log_likelihood(Distribution d, const Real p[2], const std::vector<Real>& x) {
  Real s = 0;
  for (Real v : x) s += log_pdf(d, p, v);
  return s;
}

// Gamma shape from s = ln(mean) - mean(ln x) > 0: Newton on ln k - psi(k) = s from the
// Minka/Choi-Wette starting value.
Real gamma_shape(Real s) {
  Real k = (3 - s + std::sqrt((s - 3) * (s - 3) + 24 * s)) / (12 * s);
  for (int it = 0; it < 100; ++it) {
    const Real f = std::log(k) - digamma(k) - s;
    const Real df = 1 / k - trigamma(k);
    const Real step = f / df;
    k = std::max(k - step, 0.5 * k);
    if (std::abs(step) < 1e-14 * k) break;
  }
  return k;
}

// Weibull shape: root of g(k) = sum x^k ln x / sum x^k - 1/k - mean ln x (increasing in k),
// by bisection on ln k; x is scaled by its maximum so x^k cannot overflow.
Real weibull_shape(const std::vector<Real>& x) {
  const Real xmax = *std::max_element(x.begin(), x.end());
  Real mean_log = 0;
  for (Real v : x) mean_log += std::log(v / xmax);
  mean_log /= static_cast<Real>(x.size());
  auto g = [&](Real k) {
    Real a = 0, b = 0;
    for (Real v : x) {
      const Real l = std::log(v / xmax), w = std::exp(k * l);
      a += w * l;
      b += w;
    }
    return a / b - 1 / k - mean_log;
  };
  Real lo = std::log(1e-3), hi = std::log(1e3);
  if (g(std::exp(lo)) > 0 || g(std::exp(hi)) < 0) return std::numeric_limits<Real>::quiet_NaN();
  for (int it = 0; it < 200 && hi - lo > 1e-14; ++it) {
    const Real mid = 0.5 * (lo + hi);
    (g(std::exp(mid)) < 0 ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

// Standard errors from the observed information: central-difference Hessian of -ln L in the
// parameters (step 1e-4 relative: truncation ~1e-8, rounding ~eps/1e-8 of ln L, both small).
void standard_errors(DistributionFit& fit, const std::vector<Real>& x) {
  const Distribution d = fit.distribution;
  auto nll = [&](Real a, Real b) {
    const Real p[2] = {a, b};
    return -log_likelihood(d, p, x);
  };
  Eigen::Matrix2d H;
  Real h[2];
  for (int i = 0; i < 2; ++i) h[i] = 1e-4 * std::max(std::abs(fit.parameters[i]), 1e-3);
  const Real p0 = fit.parameters[0], p1 = fit.parameters[1];
  const Real f0 = nll(p0, p1);
  H(0, 0) = (nll(p0 + h[0], p1) - 2 * f0 + nll(p0 - h[0], p1)) / (h[0] * h[0]);
  H(1, 1) = (nll(p0, p1 + h[1]) - 2 * f0 + nll(p0, p1 - h[1])) / (h[1] * h[1]);
  H(0, 1) = H(1, 0) = (nll(p0 + h[0], p1 + h[1]) - nll(p0 + h[0], p1 - h[1]) -
                       nll(p0 - h[0], p1 + h[1]) + nll(p0 - h[0], p1 - h[1])) / (4 * h[0] * h[1]);
  const Eigen::Matrix2d C = H.inverse();
  for (int i = 0; i < 2; ++i) fit.standard_errors[i] = C(i, i) > 0 ? std::sqrt(C(i, i)) : std::numeric_limits<Real>::quiet_NaN();
}

}  // namespace

Real distribution_pdf(Distribution d, const Real p[2], Real x) { return std::exp(log_pdf(d, p, x)); }

Real distribution_cdf(Distribution d, const Real p[2], Real x) {
  switch (d) {
    case Distribution::lognormal:
      return x > 0 ? 0.5 * std::erfc(-(std::log(x) - p[0]) / (p[1] * std::sqrt(2.0))) : 0.0;
    case Distribution::normal: return 0.5 * std::erfc(-(x - p[0]) / (p[1] * std::sqrt(2.0)));
    case Distribution::gamma: return x > 0 ? regularized_gamma_p(p[0], x / p[1]) : 0.0;
    case Distribution::weibull: return x > 0 ? -std::expm1(-std::pow(x / p[1], p[0])) : 0.0;
  }
  return 0;
}

Real ks_statistic(Distribution d, const Real p[2], std::vector<Real> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  const Real nn = static_cast<Real>(n);
  Real D = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Real F = distribution_cdf(d, p, x[i]);
    // Ties (many flocs of one size): the empirical cdf jumps once over the whole tie.
    std::size_t j = i;
    while (j + 1 < n && x[j + 1] == x[i]) ++j;
    D = std::max({D, static_cast<Real>(j + 1) / nn - F, F - static_cast<Real>(i) / nn});
    i = j;
  }
  return D;
}

namespace {

// ML parameters, ln L, AIC and KS of one family (no standard errors: the bootstrap refits with it).
DistributionFit fit_point_estimate(Distribution d, const std::vector<Real>& sample) {
  DistributionFit fit;
  fit.distribution = d;
  fit.sample_size = sample.size();
  const std::size_t n = sample.size();
  if (n < 5) {
    fit.message = "fewer than 5 flocs";
    return fit;
  }
  const bool positive = d != Distribution::normal;
  Real mean = 0, mean_log = 0;
  for (Real v : sample) {
    if (!std::isfinite(v) || (positive && !(v > 0))) {
      fit.message = "sample has values <= 0 or not finite";
      return fit;
    }
    mean += v;
    if (positive) mean_log += std::log(v);
  }
  mean /= static_cast<Real>(n);
  mean_log /= static_cast<Real>(n);
  const auto [mn, mx] = std::minmax_element(sample.begin(), sample.end());
  if (*mx - *mn <= 1e-12 * std::abs(*mx)) {
    fit.message = "all flocs have the same size (degenerate sample)";
    return fit;
  }
  Real var = 0, var_log = 0;
  for (Real v : sample) {
    var += (v - mean) * (v - mean);
    if (positive) var_log += (std::log(v) - mean_log) * (std::log(v) - mean_log);
  }
  var /= static_cast<Real>(n);
  var_log /= static_cast<Real>(n);
  switch (d) {
    case Distribution::lognormal:  // closed-form MLE on ln x
      fit.parameters[0] = mean_log;
      fit.parameters[1] = std::sqrt(var_log);
      break;
    case Distribution::normal:  // closed-form MLE (1/n variance)
      fit.parameters[0] = mean;
      fit.parameters[1] = std::sqrt(var);
      break;
    case Distribution::gamma: {
      const Real s = std::log(mean) - mean_log;  // > 0 by Jensen for a non-degenerate sample
      fit.parameters[0] = gamma_shape(s);
      fit.parameters[1] = mean / fit.parameters[0];
      break;
    }
    case Distribution::weibull: {
      const Real k = weibull_shape(sample);
      if (!std::isfinite(k)) {
        fit.message = "Weibull shape outside [1e-3, 1e3]";
        return fit;
      }
      Real m = 0;
      for (Real v : sample) m += std::pow(v, k);
      fit.parameters[0] = k;
      fit.parameters[1] = std::pow(m / static_cast<Real>(n), 1 / k);
      break;
    }
  }
  fit.log_likelihood = log_likelihood(d, fit.parameters, sample);
  fit.aic = 2 * 2 - 2 * fit.log_likelihood;
  fit.ks_statistic = ks_statistic(d, fit.parameters, sample);
  fit.ok = std::isfinite(fit.log_likelihood);
  if (!fit.ok) fit.message = "log-likelihood not finite";
  return fit;
}

// One draw from the family with parameters p.
Real draw(Distribution d, const Real p[2], std::mt19937_64& rng) {
  switch (d) {
    case Distribution::lognormal: return std::lognormal_distribution<Real>(p[0], p[1])(rng);
    case Distribution::normal: return std::normal_distribution<Real>(p[0], p[1])(rng);
    case Distribution::gamma: return std::gamma_distribution<Real>(p[0], p[1])(rng);
    case Distribution::weibull: return std::weibull_distribution<Real>(p[0], p[1])(rng);
  }
  return 0;
}

}  // namespace

DistributionFit fit_distribution(Distribution d, const std::vector<Real>& sample) {
  DistributionFit fit = fit_point_estimate(d, sample);
  if (fit.ok) standard_errors(fit, sample);
  return fit;
}

void bootstrap_ks_p_value(DistributionFit& fit, int replicates, std::uint64_t seed) {
  if (!fit.ok || replicates < 1) return;
  std::mt19937_64 rng(seed);
  std::vector<Real> x(fit.sample_size);
  int at_least = 0, done = 0;
  for (int b = 0; b < replicates; ++b) {
    for (Real& v : x) v = draw(fit.distribution, fit.parameters, rng);
    const DistributionFit refit = fit_point_estimate(fit.distribution, x);
    if (!refit.ok) continue;  // a replicate the family cannot fit (Weibull shape off its bracket): not counted
    ++done;
    at_least += refit.ks_statistic >= fit.ks_statistic;
  }
  fit.ks_replicates = done;
  fit.ks_p_value = done > 0 ? static_cast<Real>(1 + at_least) / static_cast<Real>(done + 1)
                            : std::numeric_limits<Real>::quiet_NaN();
}

DistributionChoice choose_distribution(const std::vector<Real>& sample, int bootstrap_replicates, std::uint64_t seed) {
  DistributionChoice c;
  for (Distribution d : all_distributions()) {
    c.fits.push_back(fit_distribution(d, sample));
    bootstrap_ks_p_value(c.fits.back(), bootstrap_replicates, seed + static_cast<std::uint64_t>(d));
  }
  for (std::size_t i = 0; i < c.fits.size(); ++i)
    if (c.fits[i].ok && (c.best_index < 0 || c.fits[i].aic < c.fits[c.best_index].aic))
      c.best_index = static_cast<int>(i);
  return c;
}

}  // namespace afloc::analysis
