// ML fits recover known parameters within their reported standard errors; the chooser picks
// log-normal for log-normal samples and not for gamma samples; the bootstrap KS p-value is
// uniform under the fitted family; singlets set apart from a log-normal PSD leave the log-normal
// recovered with a small KS; special functions at known values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/distribution_fit.hpp"
#include "analysis/psd.hpp"
#include "analysis/special_functions.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"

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

TEST(DistributionFit, BootstrapKsPValueIsUniformUnderTheFittedFamily) {
  // 200 log-normal samples of 150: with estimated parameters the p-value must still be
  // ~uniform, so P(p <= 0.1) = 0.1 (binomial sd 0.021 at 200: [0.04, 0.16] is ~3 sd); the
  // naive Kolmogorov table would give far fewer small p-values (Lilliefors).
  int small = 0;
  const int reps = 200;
  for (int r = 0; r < reps; ++r) {
    auto f = fit_distribution(Distribution::lognormal, draw(std::lognormal_distribution<Real>(0.4, 0.5), 150, 500 + r));
    bootstrap_ks_p_value(f, 99, 9000 + r);
    ASSERT_EQ(f.ks_replicates, 99);
    small += f.ks_p_value <= 0.1;
  }
  EXPECT_GE(small, 0.04 * reps);
  EXPECT_LE(small, 0.16 * reps);
  // A normal fitted to a skewed log-normal sample of 1000 is rejected: p at its floor 1/(B+1).
  auto bad = fit_distribution(Distribution::normal, draw(std::lognormal_distribution<Real>(0.0, 0.9), 1000, 77));
  bootstrap_ks_p_value(bad, 99, 1);
  EXPECT_DOUBLE_EQ(bad.ks_p_value, 1.0 / 100);
}

TEST(DistributionFit, SingletsSetApartLeaveTheLogNormalOfTheFlocs) {
  // A PSD as the DEM writes it: 1200 singlets at R_F = R_p exactly and 800 flocs of >= 2
  // primaries with R_F/R_p log-normal (mu 0.9, sigma 0.35; n_p = max(2, round(1.3 R^1.7))).
  std::mt19937_64 rng(31);
  std::lognormal_distribution<Real> ln(0.9, 0.35);
  std::vector<FlocRecord> flocs;
  for (int i = 0; i < 1200; ++i) flocs.push_back({i, 1, 0.5e-6, 1.0});
  for (int i = 0; i < 800; ++i) {
    const Real r = ln(rng);
    flocs.push_back({1200 + i, std::max(2L, std::lround(1.3 * std::pow(r, 1.7))), 0.5e-6 * r, r});
  }
  const SplitSample s = split_singlets(flocs, 2);  // no dimer atom in this sample: only singlets apart
  EXPECT_EQ(s.floc_count, 2000);
  EXPECT_EQ(s.singlet_count, 1200);
  EXPECT_EQ(s.fitted.size(), 800u);
  EXPECT_DOUBLE_EQ(s.singlet_fraction(), 0.6);
  const auto c = choose_distribution(s.fitted, 99, 3);
  ASSERT_GE(c.best_index, 0);
  const auto& best = c.fits[c.best_index];
  EXPECT_EQ(best.distribution, Distribution::lognormal);
  expect_recovered(best, 0.9, 0.35);
  // KS small: sqrt(n) D below Kolmogorov's 1 % point, and the bootstrap does not reject.
  EXPECT_LT(std::sqrt(800.0) * best.ks_statistic, 1.63);
  EXPECT_GT(best.ks_p_value, 0.05);
  // With the singlets left in, the point mass of 60 % at R_p gives D ~ 0.5 and p at its floor.
  std::vector<Real> all;
  for (const auto& f : flocs) all.push_back(f.radius_over_Rp);
  auto mixed = fit_distribution(Distribution::lognormal, all);
  bootstrap_ks_p_value(mixed, 99, 3);
  EXPECT_GT(mixed.ks_statistic, 0.3);
  EXPECT_DOUBLE_EQ(mixed.ks_p_value, 1.0 / 100);
  EXPECT_THROW(split_singlets(flocs, 1), InputError);
}
