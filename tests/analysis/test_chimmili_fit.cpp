// Eq 20 fitted by Levenberg-Marquardt: exact recovery from exact data, recovery within the
// reported uncertainty from noisy data, coverage of the reported standard errors and of the
// profile-likelihood intervals; parameters the data cannot determine (no plateau, no growth
// phase) reported as not determined, with the open side named.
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
// Eq 20 with the truth at 61 times k t in [k_t0, k_t1]. The default [0, 10] holds growth,
// slowdown and plateau (R/R_p = 7.94 of 8 at k t = 10); up to k t = 5 only (R/R_p = 4.9) an
// exponential would miss the noise-free curve by just 12 sigma^2 in SSR, so R_eq would be
// determined in only ~94 % of noisy replicates.
void synthetic(std::vector<Real>& t, std::vector<Real>& y, Real noise, unsigned seed, Real k_t0 = 0, Real k_t1 = 10) {
  const auto p = truth();
  const Real k = reference::chimmili_rate_constant_1_per_s(p);
  std::mt19937_64 rng(seed);
  std::normal_distribution<Real> n(0, noise);
  t.clear();
  y.clear();
  for (int i = 0; i <= 60; ++i) {
    t.push_back((k_t0 + (k_t1 - k_t0) * i / 60) / k);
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
  // Growth, slowdown and plateau are all in the data: both parameters are determined, and the
  // truth lies inside each closed 95 % profile interval.
  ASSERT_TRUE(f.equilibrium_radius_id.determined) << f.equilibrium_radius_id.reason;
  ASSERT_TRUE(f.collision_efficiency_id.determined) << f.collision_efficiency_id.reason;
  EXPECT_LT(f.equilibrium_radius_id.lower_95, 8.0);
  EXPECT_GT(f.equilibrium_radius_id.upper_95, 8.0);
  EXPECT_LT(f.collision_efficiency_id.lower_95, 0.05);
  EXPECT_GT(f.collision_efficiency_id.upper_95, 0.05);
  // Near the optimum the model is close to linear in its parameters, so the profile interval's
  // half-width is the Wald t se; t_{0.975,59} = 2.001 and the profile's curvature make it ~2 %
  // wider than 1.96 se over 200 replicates: 5 % bounds it.
  const auto& r = f.equilibrium_radius_id;
  EXPECT_NEAR(0.5 * (r.upper_95 - r.lower_95), 1.96 * f.equilibrium_radius_over_Rp_se,
              0.05 * 1.96 * f.equilibrium_radius_over_Rp_se);
  EXPECT_NEAR(f.equilibrium_radius_over_Rp, 8.0, 3 * f.equilibrium_radius_over_Rp_se);
  EXPECT_NEAR(f.collision_efficiency, 0.05, 3 * f.collision_efficiency_se);
  EXPECT_NEAR(f.rms_residual, 0.1, 0.03);  // the noise level, within its sampling spread
}

TEST(ChimmiliFit, ReportedStandardErrorsHaveNominalCoverage) {
  // Over 200 noisy replicates, |estimate - truth| <= 1.96 se should hold ~95 % of the time;
  // binomial spread at n = 200 is 1.5 %, so [0.90, 0.99] is a > 3-sigma band.
  int inside_r = 0, inside_b = 0, profile_r = 0, profile_b = 0;
  const int reps = 200;
  std::vector<Real> t, y;
  for (int s = 0; s < reps; ++s) {
    synthetic(t, y, 0.1, 1000 + s);
    const auto f = fit_chimmili(t, y, truth());
    ASSERT_TRUE(f.ok) << f.message;
    inside_r += std::abs(f.equilibrium_radius_over_Rp - 8.0) <= 1.96 * f.equilibrium_radius_over_Rp_se;
    inside_b += std::abs(f.collision_efficiency - 0.05) <= 1.96 * f.collision_efficiency_se;
    profile_r += f.equilibrium_radius_id.lower_95 <= 8.0 && 8.0 <= f.equilibrium_radius_id.upper_95;
    profile_b += f.collision_efficiency_id.lower_95 <= 0.05 && 0.05 <= f.collision_efficiency_id.upper_95;
  }
  EXPECT_GE(profile_r, 0.90 * reps);
  EXPECT_LE(profile_r, 0.99 * reps);
  EXPECT_GE(profile_b, 0.90 * reps);
  EXPECT_LE(profile_b, 0.99 * reps);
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

TEST(ChimmiliFit, PureExponentialGrowthLeavesTheEquilibriumRadiusNotDetermined) {
  // Eq 18 (no fragmentation): R/R_p = exp(k t / 3), k = 8 phi gamma beta / pi, up to R/R_p = 6,
  // with noise 0.05 R_p. No slowdown: any R_eq/R_p above the data fits as well.
  const auto p = truth();
  const Real k = reference::chimmili_rate_constant_1_per_s(p);
  std::mt19937_64 rng(7);
  std::normal_distribution<Real> n(0, 0.05);
  std::vector<Real> t, y;
  for (int i = 0; i <= 60; ++i) {
    t.push_back(3 * std::log(6.0) / k * i / 60);
    y.push_back(std::exp(k * t.back() / 3) + n(rng));
  }
  const auto f = fit_chimmili(t, y, p);
  ASSERT_TRUE(f.ok) << f.message;
  const auto& r = f.equilibrium_radius_id;
  EXPECT_FALSE(r.determined);
  EXPECT_TRUE(std::isinf(r.upper_95));
  EXPECT_GT(r.lower_95, 1.0);  // the data do bound it from below: flocs reach 6 R_p
  EXPECT_NE(r.reason.find("only bounded from below"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("no slowdown"), std::string::npos) << r.reason;
  // The growth rate is in the data: beta is determined and recovered.
  ASSERT_TRUE(f.collision_efficiency_id.determined) << f.collision_efficiency_id.reason;
  EXPECT_NEAR(f.collision_efficiency, 0.05, 3 * f.collision_efficiency_se);
}

TEST(ChimmiliFit, PlateauOnlyLeavesTheEfficiencyNotDetermined) {
  // k t in [12, 20]: Eq 20 is within 3e-3 R_p of R_eq, far below the noise 0.1 R_p, so the
  // data hold the plateau but no growth phase: beta is only bounded from below.
  std::vector<Real> t, y;
  synthetic(t, y, 0.1, 5, 12, 20);
  const auto f = fit_chimmili(t, y, truth());
  ASSERT_TRUE(f.ok) << f.message;
  const auto& b = f.collision_efficiency_id;
  EXPECT_FALSE(b.determined);
  EXPECT_TRUE(std::isinf(b.upper_95));
  EXPECT_NE(b.reason.find("no growth phase"), std::string::npos) << b.reason;
  ASSERT_TRUE(f.equilibrium_radius_id.determined) << f.equilibrium_radius_id.reason;
  EXPECT_NEAR(f.equilibrium_radius_over_Rp, 8.0, 3 * f.equilibrium_radius_over_Rp_se);
}
