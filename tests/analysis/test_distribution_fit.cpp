// ML fits recover known parameters within their reported standard errors; the chooser picks
// log-normal for log-normal samples and not for gamma samples; special functions at known values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/distribution_fit.hpp"
#include "analysis/special_functions.hpp"
#include "core/constants.hpp"

using namespace afloc;
using namespace afloc::analysis;

namespace {
template <class Dist>
std::vector<Real> draw(Dist d, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<Real> x(n);
  for (auto& v : x) v = d(rng);
  return x;
}
// |estimate - truth| <= 3 standard errors: a 99.7 % band for an asymptotically normal MLE.
void expect_recovered(const DistributionFit& f, Real p0, Real p1) {
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.parameters[0], p0, 3 * f.standard_errors[0]) << distribution_name(f.distribution);
  EXPECT_NEAR(f.parameters[1], p1, 3 * f.standard_errors[1]) << distribution_name(f.distribution);
  EXPECT_GT(f.standard_errors[0], 0);
  EXPECT_GT(f.standard_errors[1], 0);
}
}  // namespace

TEST(SpecialFunctions, KnownValues) {
  const Real euler_gamma = 0.57721566490153286;
  EXPECT_NEAR(digamma(1.0), -euler_gamma, 1e-14);
  EXPECT_NEAR(digamma(0.5), -euler_gamma - 2 * std::log(2.0), 1e-14);
  EXPECT_NEAR(trigamma(1.0), kPi * kPi / 6, 1e-13);
  for (Real x : {0.1, 1.0, 3.0, 20.0}) {
    EXPECT_NEAR(regularized_gamma_p(1.0, x), -std::expm1(-x), 1e-14) << x;      // exponential
    EXPECT_NEAR(regularized_gamma_p(0.5, x), std::erf(std::sqrt(x)), 1e-14) << x;  // chi-square 1
  }
}

TEST(DistributionFit, LogNormalRecoversParameters) {
  const auto x = draw(std::lognormal_distribution<Real>(0.8, 0.4), 2000, 1);
  const auto f = fit_distribution(Distribution::lognormal, x);
  expect_recovered(f, 0.8, 0.4);
  // Closed-form standard errors of the log-normal MLE: sigma/sqrt(n), sigma/sqrt(2n); the
  // numerical Hessian must reproduce them (finite differences: 1e-3 relative).
  EXPECT_NEAR(f.standard_errors[0], f.parameters[1] / std::sqrt(2000.0), 1e-3 * f.standard_errors[0]);
  EXPECT_NEAR(f.standard_errors[1], f.parameters[1] / std::sqrt(4000.0), 1e-3 * f.standard_errors[1]);
}

TEST(DistributionFit, NormalGammaWeibullRecoverParameters) {
  expect_recovered(fit_distribution(Distribution::normal, draw(std::normal_distribution<Real>(5, 1.5), 2000, 2)), 5, 1.5);
  expect_recovered(fit_distribution(Distribution::gamma, draw(std::gamma_distribution<Real>(2.5, 1.2), 2000, 3)), 2.5, 1.2);
  expect_recovered(fit_distribution(Distribution::weibull, draw(std::weibull_distribution<Real>(1.8, 3.0), 2000, 4)), 1.8, 3.0);
}

TEST(DistributionFit, KsStatisticIsSmallForTheTrueFamilyAndLargeOtherwise) {
  const auto x = draw(std::lognormal_distribution<Real>(0.0, 0.9), 3000, 5);
  const auto ln = fit_distribution(Distribution::lognormal, x);
  const auto nm = fit_distribution(Distribution::normal, x);
  // Kolmogorov: sqrt(n) D < 1.63 with probability 99 % for the true family.
  EXPECT_LT(std::sqrt(3000.0) * ln.ks_statistic, 1.63);
  EXPECT_GT(std::sqrt(3000.0) * nm.ks_statistic, 1.63);
}

TEST(DistributionChooser, PicksLogNormalForLogNormalSamples) {
  for (unsigned seed : {11u, 12u, 13u}) {
    const auto c = choose_distribution(draw(std::lognormal_distribution<Real>(0.5, 0.6), 1000, seed));
    ASSERT_GE(c.best_index, 0);
    EXPECT_EQ(c.fits[c.best_index].distribution, Distribution::lognormal) << seed;
  }
}

TEST(DistributionChooser, DoesNotPickLogNormalForGammaSamples) {
  for (unsigned seed : {21u, 22u, 23u}) {
    const auto c = choose_distribution(draw(std::gamma_distribution<Real>(2.0, 1.5), 1000, seed));
    ASSERT_GE(c.best_index, 0);
    EXPECT_NE(c.fits[c.best_index].distribution, Distribution::lognormal) << seed;
  }
}

TEST(DistributionFit, DegenerateAndSmallSamplesAreReportedNotFitted) {
  const auto c = choose_distribution(std::vector<Real>(50, 1.0));  // t = 0: all singlets
  EXPECT_EQ(c.best_index, -1);
  for (const auto& f : c.fits) EXPECT_FALSE(f.ok);
  EXPECT_FALSE(fit_distribution(Distribution::gamma, {1.0, 2.0}).ok);
  EXPECT_FALSE(fit_distribution(Distribution::lognormal, {1.0, 2.0, -1.0, 3.0, 4.0, 5.0}).ok);
}
