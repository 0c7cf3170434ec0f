// Statistics over seeds (analysis/ensemble_statistics.hpp): Student's t against tabulated
// quantiles and closed forms of the incomplete beta, one sample against hand-computed values,
// and, on synthetic members, the band narrowing as 1/sqrt(N) with 95 % coverage.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/ensemble_statistics.hpp"
#include "analysis/fractal_dimension.hpp"
#include "analysis/special_functions.hpp"
#include "core/error.hpp"

namespace afloc::analysis {
namespace {

TEST(SpecialFunctions, IncompleteBetaClosedForms) {
  for (Real x : {0.01, 0.2, 0.5, 0.73, 0.99}) {
    EXPECT_NEAR(regularized_incomplete_beta(1, 1, x), x, 1e-14);                       // uniform
    EXPECT_NEAR(regularized_incomplete_beta(3.5, 1, x), std::pow(x, 3.5), 1e-14);     // I_x(a,1) = x^a
    EXPECT_NEAR(regularized_incomplete_beta(1, 2.5, x), 1 - std::pow(1 - x, 2.5), 1e-14);
    // I_x(1/2, 1/2) = (2/pi) asin(sqrt x): the arcsine law
    EXPECT_NEAR(regularized_incomplete_beta(0.5, 0.5, x), 2 / M_PI * std::asin(std::sqrt(x)), 1e-13);
  }
}

TEST(SpecialFunctions, StudentTQuantilesMatchTables) {
  // t_{0.975, dof}: the values of any table (to the digits printed there), and the normal limit.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736174707, 1e-9);   // tan(0.475 pi)
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.302652729749464, 1e-9);    // closed form for dof 2
  EXPECT_NEAR(student_t_quantile(0.975, 3), 3.182446305284263, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.228138851986273, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.042272456301238, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 1e8), 1.959963984540054, 1e-6);
  // dof 1 is Cauchy: F(t) = 1/2 + atan(t)/pi; dof 2: t_p = (2p - 1) sqrt(2 / (4p(1-p))).
  for (Real p : {0.6, 0.9, 0.99}) {
    EXPECT_NEAR(student_t_quantile(p, 1), std::tan(M_PI * (p - 0.5)), 1e-9 * std::tan(M_PI * (p - 0.5)));
    EXPECT_NEAR(student_t_quantile(p, 2), (2 * p - 1) * std::sqrt(2 / (4 * p * (1 - p))), 1e-10);
  }
  EXPECT_DOUBLE_EQ(student_t_quantile(0.025, 5), -student_t_quantile(0.975, 5));
}

TEST(EnsembleStatistics, OneSampleByHand) {
  const SampleStatistics s = sample_statistics({1, 2, 3, 4, std::nan("")});
  EXPECT_EQ(s.count, 4u);  // the NaN is left out
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  const Real se = std::sqrt(5.0 / 3.0) / 2;  // sample sd sqrt(5/3), over sqrt(4)
  EXPECT_NEAR(s.standard_error, se, 1e-15);
  EXPECT_NEAR(s.upper_95 - s.mean, 3.182446305284263 * se, 1e-12);
  EXPECT_NEAR(s.mean - s.lower_95, 3.182446305284263 * se, 1e-12);
  const SampleStatistics one = sample_statistics({7});
  EXPECT_DOUBLE_EQ(one.mean, 7);
  EXPECT_TRUE(std::isnan(one.standard_error));
}

// Members as run folders with one column `x` of iid normal values (mean mu, sd sigma) in each of
// `rows` shared time rows.
std::vector<RunFolder> synthetic_members(std::size_t n, std::size_t rows, Real mu, Real sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(0, 1);
  std::vector<RunFolder> members(n);
  for (std::size_t k = 0; k < n; ++k) {
    Table& t = members[k].timeseries;
    t.names = {"time_s", "x", "wall_time_s"};
    for (std::size_t r = 0; r < rows; ++r) {
      // Box-Muller: one normal from two uniforms
      const Real z = std::sqrt(-2 * std::log(1 - u(rng))) * std::cos(2 * M_PI * u(rng));
      t.columns["time_s"].push_back(1e-7 * static_cast<Real>(r));
      t.columns["x"].push_back(mu + sigma * z);
      t.columns["wall_time_s"].push_back(u(rng));
    }
    members[k].path = "member" + std::to_string(k);
  }
  return members;
}

// E[s] = c4(n) sigma for normal samples: c4(n) = sqrt(2 / (n - 1)) Gamma(n/2) / Gamma((n - 1)/2).
Real c4(Real n) { return std::sqrt(2 / (n - 1)) * std::exp(std::lgamma(n / 2) - std::lgamma((n - 1) / 2)); }

TEST(EnsembleStatistics, BandsShrinkAsOneOverSqrtN) {
  const Real mu = 3.0, sigma = 0.5;
  const std::size_t rows = 2000;
  std::vector<Real> log_n, log_se;
  for (std::size_t n : {4u, 16u, 64u, 256u}) {
    auto members = synthetic_members(n, rows, mu, sigma, 1234 + n);
    std::vector<const RunFolder*> ptrs;
    for (const auto& m : members) ptrs.push_back(&m);
    const TimeSeriesAggregate a = aggregate_timeseries(ptrs);
    ASSERT_EQ(a.columns, std::vector<std::string>{"x"});  // time and wall time are not aggregated
    Real se_sum = 0, se_sq = 0;
    std::size_t covered = 0;
    for (const SampleStatistics& s : a.statistics[0]) {
      se_sum += s.standard_error;
      se_sq += s.standard_error * s.standard_error;
      covered += (s.lower_95 <= mu && mu <= s.upper_95) ? 1 : 0;
    }
    const Real mean_se = se_sum / rows;
    const Real sd_of_mean_se = std::sqrt((se_sq / rows - mean_se * mean_se) / rows);
    // The mean standard error is c4(n) sigma / sqrt(n), within 4 of its own standard errors.
    EXPECT_NEAR(mean_se, c4(static_cast<Real>(n)) * sigma / std::sqrt(static_cast<Real>(n)), 4 * sd_of_mean_se) << n;
    // The band holds the true mean in 95 % of the rows (binomial sd sqrt(0.95 0.05 / rows) = 0.0049).
    EXPECT_NEAR(static_cast<Real>(covered) / rows, 0.95, 4 * std::sqrt(0.95 * 0.05 / rows)) << n;
    log_n.push_back(std::log(static_cast<Real>(n)));
    log_se.push_back(std::log(mean_se / c4(static_cast<Real>(n))));
  }
  // Observed order of the standard error in N: -1/2.
  const FractalFit order = fit_log_log(log_n, log_se);
  EXPECT_NEAR(order.fractal_dimension, -0.5, 0.01);
}

TEST(EnsembleStatistics, MembersWithDifferentTimeRowsAreRefused) {
  auto members = synthetic_members(2, 5, 0, 1, 7);
  members[1].timeseries.columns["time_s"][3] += 1e-12;
  std::vector<const RunFolder*> ptrs{&members[0], &members[1]};
  try {
    (void)aggregate_timeseries(ptrs);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("member1/timeseries.csv: row 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace afloc::analysis
