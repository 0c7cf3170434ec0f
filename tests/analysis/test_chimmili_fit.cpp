// Eq 20 fitted by Levenberg-Marquardt: exact recovery from exact data, recovery within the
// reported uncertainty from noisy data, and coverage of the reported standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/chimmili_fit.hpp"
#include "reference/chimmili_model.hpp"

using namespace afloc;
using namespace afloc::analysis;

namespace {
reference::ChimmiliParameters truth() {
  reference::ChimmiliParameters p;  // R_p 0.5 um, phi 0.0303, gamma 9375 1/s
  p.equilibrium_radius_m = 8 * p.primary_radius_m;
  p.collision_efficiency = 0.05;
  return p;
}
void synthetic(std::vector<Real>& t, std::vector<Real>& y, Real noise, unsigned seed) {
  const auto p = truth();
  const Real k = reference::chimmili_rate_constant_1_per_s(p);
  std::mt19937_64 rng(seed);
  std::normal_distribution<Real> n(0, noise);
  t.clear();
  y.clear();
  for (int i = 0; i <= 60; ++i) {
    t.push_back(5 / k * i / 60);
    y.push_back(reference::chimmili_radius_m(p, t.back()) / p.primary_radius_m + (noise > 0 ? n(rng) : 0));
  }
}
}  // namespace

TEST(ChimmiliFit, ExactDataRecoveredToSolverTolerance) {
  std::vector<Real> t, y;
  synthetic(t, y, 0, 0);
  const auto f = fit_chimmili(t, y, truth());
  ASSERT_TRUE(f.ok) << f.message;
  // LM stops at xtol = 1e-12 relative; 1e-8 leaves room for the conditioning of J^T J.
  EXPECT_NEAR(f.equilibrium_radius_over_Rp, 8.0, 1e-8 * 8);
  EXPECT_NEAR(f.collision_efficiency, 0.05, 1e-8 * 0.05);
  EXPECT_LT(f.rms_residual, 1e-9);
}

TEST(ChimmiliFit, NoisyDataRecoveredWithinThreeStandardErrors) {
  std::vector<Real> t, y;
  synthetic(t, y, 0.1, 42);
  const auto f = fit_chimmili(t, y, truth());
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_NEAR(f.equilibrium_radius_over_Rp, 8.0, 3 * f.equilibrium_radius_over_Rp_se);
  EXPECT_NEAR(f.collision_efficiency, 0.05, 3 * f.collision_efficiency_se);
  EXPECT_NEAR(f.rms_residual, 0.1, 0.03);  // the noise level, within its sampling spread
}

TEST(ChimmiliFit, ReportedStandardErrorsHaveNominalCoverage) {
  // Over 200 noisy replicates, |estimate - truth| <= 1.96 se should hold ~95 % of the time;
  // binomial spread at n = 200 is 1.5 %, so [0.90, 0.99] is a > 3-sigma band.
  int inside_r = 0, inside_b = 0;
  const int reps = 200;
  std::vector<Real> t, y;
  for (int s = 0; s < reps; ++s) {
    synthetic(t, y, 0.1, 1000 + s);
    const auto f = fit_chimmili(t, y, truth());
    ASSERT_TRUE(f.ok) << f.message;
    inside_r += std::abs(f.equilibrium_radius_over_Rp - 8.0) <= 1.96 * f.equilibrium_radius_over_Rp_se;
    inside_b += std::abs(f.collision_efficiency - 0.05) <= 1.96 * f.collision_efficiency_se;
  }
  EXPECT_GE(inside_r, 0.90 * reps);
  EXPECT_LE(inside_r, 0.99 * reps);
  EXPECT_GE(inside_b, 0.90 * reps);
  EXPECT_LE(inside_b, 0.99 * reps);
}

TEST(ChimmiliFit, TooFewPointsIsReportedNotFitted) {
  const auto f = fit_chimmili({0, 1, 2}, {1, 2, 3}, truth());
  EXPECT_FALSE(f.ok);
  EXPECT_FALSE(f.message.empty());
}
