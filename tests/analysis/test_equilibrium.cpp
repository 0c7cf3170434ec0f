// Dynamic equilibrium (docs/analysis.md, "Dynamic equilibrium") on synthetic series of known
// shape with AR(1) noise x_k = rho x_k-1 + sqrt(1 - rho^2) sigma w_k, whose integrated
// autocorrelation time is (1 + rho) / (1 - rho) samples.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "analysis/equilibrium.hpp"

using namespace afloc;
using namespace afloc::analysis;

namespace {

/// AR(1) noise of standard deviation sigma and lag-1 correlation rho, started stationary.
std::vector<Real> ar1_noise(std::size_t n, Real rho, Real sigma, std::mt19937_64& rng) {
  std::normal_distribution<Real> w(0, 1);
  std::vector<Real> x(n);
  x[0] = sigma * w(rng);
  for (std::size_t i = 1; i < n; ++i) x[i] = rho * x[i - 1] + std::sqrt(1 - rho * rho) * sigma * w(rng);
  return x;
}

std::vector<Real> uniform_times(std::size_t n, Real dt_s) {
  std::vector<Real> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = dt_s * static_cast<Real>(i);
  return t;
}

}  // namespace

TEST(Equilibrium, AutocorrelationTimeOfAr1MatchesClosedForm) {
  std::mt19937_64 rng(11);
  for (Real rho : {0.0, 0.5, 0.8}) {
    const auto x = ar1_noise(200000, rho, 1.0, rng);
    const Real expected = (1 + rho) / (1 - rho);
    // Sokal's estimate of the estimator's relative sd, sqrt(2 (2M + 1) / n) with the cut M of
    // a few tau, is 1-3 % here: 10 % is more than three of them.
    EXPECT_NEAR(integrated_autocorrelation_time(x), expected, 0.1 * expected) << "rho " << rho;
  }
  const std::vector<Real> constant(100, 2.5);
  EXPECT_EQ(integrated_autocorrelation_time(constant), 1.0);
}

TEST(Equilibrium, ExponentialGrowthWithoutPlateauIsNotReached) {
  std::mt19937_64 rng(3);
  const std::size_t n = 1000;
  const Real dt = 1e-6, growth_time_s = 2e-4;  // five e-foldings over the series
  const auto t = uniform_times(n, dt);
  const auto noise = ar1_noise(n, 0.9, 0.01, rng);
  std::vector<Real> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = std::exp(t[i] / growth_time_s) * (1 + noise[i]);
  const auto v = detect_equilibrium(t, y);
  EXPECT_FALSE(v.reached) << v.reason;
  EXPECT_TRUE(std::isnan(v.time_reached_s));
  EXPECT_TRUE(std::isnan(v.plateau_value));
  EXPECT_GT(v.last_window.slope_per_s, 0);
  // The last quarter spans 1.25 e-foldings: the line's change is far above the 5 % limit.
  EXPECT_GT(v.last_window.relative_change, 1.0);
  EXPECT_NE(v.reason.find("not reached"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("grows"), std::string::npos) << v.reason;
}

TEST(Equilibrium, GrowthToPlateauIsReachedAfterTheKnee) {
  std::mt19937_64 rng(5);
  const std::size_t n = 3000;
  const Real dt = 1e-6, knee_s = 1e-4, plateau = 4.0;  // 30 knee times
  const auto t = uniform_times(n, dt);
  const auto noise = ar1_noise(n, 0.9, 0.05, rng);  // tau_int = 19 samples
  std::vector<Real> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = plateau - (plateau - 1) * std::exp(-t[i] / knee_s) + noise[i];
  const auto v = detect_equilibrium(t, y);
  ASSERT_TRUE(v.reached) << v.reason;
  // The autocorrelation seen in the last window is that of the noise (within its ~15 %
  // sampling error at n_eff of about 40 over 750 points).
  EXPECT_NEAR(v.last_window.autocorrelation_time, 19.0, 0.35 * 19.0);
  // Recovered within three of its standard errors (the deterministic rest of the rise in the
  // last window is 3 exp(-22) of the plateau, nothing).
  EXPECT_NEAR(v.plateau_value, plateau, 3 * v.plateau_standard_error);
  EXPECT_GT(v.plateau_standard_error, 0);
  // After the knee. The windows are 7.5 knee times long (a quarter of the series); from s
  // (in knee times) on, the rest of the rise is 3 exp(-s), and the least-squares line over
  // [s, s + 7.5] changes by 0.586 of it: 0.14 at s = 2.5, while the noise allows about
  // t se_b L = 2.0 x 0.05 sqrt(12 / 40) = 0.055 (n_eff about 40), so the slope is significant
  // there. From s = 7 on the rest is 0.003, far below the noise of a window (se of its mean
  // about 0.01).
  EXPECT_GT(v.time_reached_s, 2.5 * knee_s);
  EXPECT_LT(v.time_reached_s, 7 * knee_s);
  EXPECT_EQ(v.onset_window.window_start_s, v.time_reached_s);
  EXPECT_TRUE(v.onset_window.passes);
  EXPECT_NE(v.reason.find("reached"), std::string::npos);
}

TEST(Equilibrium, NoiseAboutAConstantIsReachedFromTheFirstJudgedWindow) {
  std::mt19937_64 rng(7);
  const std::size_t n = 2000;
  const Real level = 1.7;
  const auto t = uniform_times(n, 2.5e-6);
  auto y = ar1_noise(n, 0.5, 0.02, rng);
  for (Real& v : y) v += level;
  EquilibriumOptions o;
  const auto v = detect_equilibrium(t, y, o);
  ASSERT_TRUE(v.reached) << v.reason;
  EXPECT_NEAR(v.plateau_value, level, 3 * v.plateau_standard_error);
  // The whole series is flat: the onset is its first sample, unless the window from there
  // fails by chance (5 %), and then one a little later passes.
  EXPECT_LT(v.time_reached_s, 0.1 * t.back());
}

TEST(Equilibrium, SlopeTestAndPlateauErrorHaveTheirCoverageUnderCorrelatedNoise) {
  // 400 windows of 1200 points of AR(1) noise with rho = 0.8 (tau_int = 9): the slope's 95 %
  // interval holds zero, and the plateau's 95 % interval the level, in about 95 % of them
  // (binomial sd 1.1 %). With the plain OLS errors (tau = 1) both would hold in about 50 %.
  std::mt19937_64 rng(13);
  const std::size_t n = 1200, replicates = 400;
  const auto t = uniform_times(n, 1e-6);
  EquilibriumOptions o;
  o.window_s = 1.0;  // the whole series
  int slope_covered = 0, mean_covered = 0;
  for (std::size_t r = 0; r < replicates; ++r) {
    auto y = ar1_noise(n, 0.8, 0.1, rng);
    for (Real& v : y) v += 2.0;
    const auto w = judge_equilibrium_window(t, y, n - 1, o);
    ASSERT_TRUE(w.judged);
    ASSERT_EQ(w.points, n);
    if (std::abs(w.slope_per_s) <= w.critical_t * w.slope_standard_error_per_s) ++slope_covered;
    if (std::abs(w.mean - 2.0) <= w.critical_t * w.mean_standard_error) ++mean_covered;
  }
  const Real slope_rate = slope_covered / static_cast<Real>(replicates);
  const Real mean_rate = mean_covered / static_cast<Real>(replicates);
  // 0.95 +- 3 binomial sd.
  EXPECT_NEAR(slope_rate, 0.95, 0.033);
  EXPECT_NEAR(mean_rate, 0.95, 0.033);
}

TEST(Equilibrium, BlockMeansOfALongWindowGiveTheSameVerdict) {
  std::mt19937_64 rng(17);
  const std::size_t n = 20000;
  const auto t = uniform_times(n, 1e-7);
  auto y = ar1_noise(n, 0.95, 0.05, rng);
  for (Real& v : y) v += 3.0;
  EquilibriumOptions full;
  full.window_s = 1.0;
  full.max_window_points = n;
  EquilibriumOptions blocked = full;
  blocked.max_window_points = 1000;  // blocks of 20 samples
  const auto a = judge_equilibrium_window(t, y, n - 1, full);
  const auto b = judge_equilibrium_window(t, y, n - 1, blocked);
  ASSERT_TRUE(a.judged);
  ASSERT_TRUE(b.judged);
  // Equal blocks: the mean of the block means is the mean (rounding only).
  EXPECT_NEAR(a.mean, b.mean, 1e-12);
  // The slope of block means differs by the within-block scatter; the standard errors agree
  // within the estimators' ~10-15 % sampling error. (The block means' own autocorrelation
  // time, times 20, is not the samples' one: blocks of 20 samples are shorter than the
  // correlation, so their variance is less than sigma^2 tau / 20, and the two make up.)
  EXPECT_NEAR(a.slope_per_s, b.slope_per_s, 0.2 * a.slope_standard_error_per_s);
  EXPECT_NEAR(b.slope_standard_error_per_s, a.slope_standard_error_per_s, 0.2 * a.slope_standard_error_per_s);
  EXPECT_NEAR(b.mean_standard_error, a.mean_standard_error, 0.2 * a.mean_standard_error);
}

TEST(Equilibrium, TooNoisyOrTooShortIsNotDetermined) {
  std::mt19937_64 rng(19);
  const std::size_t n = 200;
  const auto t = uniform_times(n, 1e-6);
  auto y = ar1_noise(n, 0.0, 0.5, rng);  // 50 % white noise on a level of 1
  for (Real& v : y) v += 1.0;
  const auto noisy = detect_equilibrium(t, y);
  EXPECT_FALSE(noisy.reached);
  EXPECT_NE(noisy.reason.find("too noisy"), std::string::npos) << noisy.reason;

  const std::vector<Real> t_short = {0, 1, 2}, y_short = {1, 1, 1};
  const auto short_series = detect_equilibrium(t_short, y_short);
  EXPECT_FALSE(short_series.reached);
  EXPECT_NE(short_series.reason.find("not determined"), std::string::npos);

  // One slow oscillation of 1 % over the window: the residuals are correlated over a
  // quarter of it, too few independent points to judge, and a change of 1 % is below the
  // 5 % that would be no plateau whatever its error.
  std::vector<Real> wave(n);
  for (std::size_t i = 0; i < n; ++i) wave[i] = 1.0 + 0.01 * std::sin(2 * M_PI * t[i] / t.back()) + 1e-4 * y[i];
  EquilibriumOptions o;
  o.window_s = 1.0;
  const auto correlated = detect_equilibrium(t, wave, o);
  EXPECT_FALSE(correlated.reached);
  EXPECT_NE(correlated.reason.find("independent points"), std::string::npos) << correlated.reason;
}

TEST(Equilibrium, BadInputIsRefused) {
  const std::vector<Real> t = {0, 1, 2}, y = {1, 2};
  EXPECT_THROW(detect_equilibrium(t, y), std::invalid_argument);
  const std::vector<Real> t_back = {0, 2, 1}, y3 = {1, 1, 1};
  EXPECT_THROW(detect_equilibrium(t_back, y3), std::invalid_argument);
  EquilibriumOptions o;
  o.confidence = 1.0;
  EXPECT_THROW(detect_equilibrium(std::vector<Real>{0, 1, 2}, y3, o), std::invalid_argument);
}
