#pragma once
// Maximum-likelihood fits of two-parameter distributions to a PSD sample (R_F/R_p), with
// standard errors from the observed information (inverse Hessian of -ln L), the
// Kolmogorov-Smirnov statistic with its parametric-bootstrap p-value, and AIC = 2 k - 2 ln L;
// the best fit is the lowest AIC. The sample should hold the flocs of two or more primaries
// (psd.hpp split_singlets): singlets sit at exactly R_F = R_p, a point mass no continuous
// family can fit (docs/analysis.md, "PSD fits").
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/real.hpp"

namespace afloc::analysis {

/// Distribution families tried on the PSD (the paper reports log-normal fits best).
enum class Distribution { lognormal, normal, gamma, weibull };

/// All families, in report order.
std::vector<Distribution> all_distributions();
/// "lognormal", "normal", "gamma", "weibull".
std::string distribution_name(Distribution d);
/// Names of the two parameters: lognormal (mu, sigma) of ln x; normal (mean, sd);
/// gamma (shape k, scale theta); weibull (shape k, scale lambda).
std::vector<std::string> parameter_names(Distribution d);

/// One ML fit.
struct DistributionFit {
  Distribution distribution = Distribution::lognormal;  ///< family
  bool ok = false;                 ///< false: sample too small or degenerate (message says)
  std::string message;             ///< why not ok
  Real parameters[2] = {0, 0};     ///< see parameter_names()
  Real standard_errors[2] = {0, 0};///< sqrt(diag(H^-1)), H the Hessian of -ln L at the MLE
  Real log_likelihood = 0;         ///< ln L at the MLE
  Real aic = 0;                    ///< 2*2 - 2 ln L
  Real ks_statistic = 0;           ///< sup |F_n - F|
  Real ks_p_value = std::numeric_limits<Real>::quiet_NaN();  ///< parametric-bootstrap p-value of ks_statistic (NaN: not computed)
  int ks_replicates = 0;           ///< bootstrap replicates behind ks_p_value
  std::size_t sample_size = 0;     ///< n
};

/// pdf of the family at x with parameters p.
Real distribution_pdf(Distribution d, const Real p[2], Real x);
/// cdf of the family at x with parameters p.
Real distribution_cdf(Distribution d, const Real p[2], Real x);

/// ML fit of one family to `sample` (all values must be > 0 for lognormal, gamma, weibull).
DistributionFit fit_distribution(Distribution d, const std::vector<Real>& sample);

/// Kolmogorov-Smirnov statistic sup |F_n - F| of `sample` against the family with parameters p
/// (ties, such as many flocs of one size, count as one jump of the empirical cdf).
Real ks_statistic(Distribution d, const Real p[2], std::vector<Real> sample);

/// Parametric-bootstrap p-value of an ok fit's KS statistic (the parameters were estimated from
/// the sample, so Kolmogorov's table does not apply: Lilliefors' problem). Each of `replicates`
/// samples of the same size is drawn from the fitted distribution, refitted by ML, and its KS
/// statistic taken against its own fit; p = (1 + #{D_b >= D}) / (replicates + 1). Fills
/// fit.ks_p_value and fit.ks_replicates; `seed` makes it reproducible.
void bootstrap_ks_p_value(DistributionFit& fit, int replicates, std::uint64_t seed);

/// Fits of every family; best_index is the lowest AIC among the ok fits (-1 if none).
struct DistributionChoice {
  std::vector<DistributionFit> fits;  ///< in all_distributions() order
  int best_index = -1;                ///< index into fits
};

/// Fits all families and picks the best by AIC; with bootstrap_replicates > 0 every ok fit also
/// gets its bootstrap KS p-value.
DistributionChoice choose_distribution(const std::vector<Real>& sample, int bootstrap_replicates = 0,
                                       std::uint64_t seed = 1);

}  // namespace afloc::analysis
