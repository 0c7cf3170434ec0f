// Eq 20 is the exact solution of Eq 19 (corrected, pi in the denominator), Eq 18 of Eq 17:
// CVODE's results must match them to a small multiple of its tolerance.
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "reference/chimmili_model.hpp"
#include "reference/work_precision.hpp"

using namespace afloc;
using namespace afloc::reference;

namespace {
ChimmiliParameters paper_like() {
  ChimmiliParameters p;
  p.equilibrium_radius_m = 10 * p.primary_radius_m;
  return p;
}
std::vector<Real> times_over(Real t_end, int n) {
  std::vector<Real> t;
  for (int i = 0; i <= n; ++i) t.push_back(t_end * i / n);
  return t;
}
}  // namespace

TEST(ChimmiliClosedForm, Eq20MatchesCvodeOnEq19) {
  const auto p = paper_like();
  CvodeOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-13;
  const auto t = times_over(5 / chimmili_rate_constant_1_per_s(p), 50);
  const auto h = solve_chimmili_ode(p, t, o);
  // Global error bound: 100 x reltol (CVODE controls the local error per step).
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(h.radius_m[i] / chimmili_radius_m(p, t[i]), 1.0, 100 * o.relative_tolerance) << t[i];
}

TEST(ChimmiliClosedForm, Eq18MatchesCvodeOnEq17) {
  const auto p = paper_like();
  CvodeOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-16;
  const auto t = times_over(6 / chimmili_rate_constant_1_per_s(p), 30);
  const auto h = solve_no_fragmentation_ode(p, t, o);
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(h.radius_m[i] / no_fragmentation_radius_m(p, t[i]), 1.0, 100 * o.relative_tolerance) << t[i];
}

TEST(ChimmiliClosedForm, Eq20LimitsAreRpAtStartReqAtEndAndEq18ForLargeReq) {
  auto p = paper_like();
  const Real k = chimmili_rate_constant_1_per_s(p);
  EXPECT_NEAR(k, 8 * 0.0303 * 9375 * 0.053 / kPi, 1e-14 * k);
  EXPECT_NEAR(chimmili_radius_m(p, 0.0), p.primary_radius_m, 4e-16 * p.primary_radius_m);
  EXPECT_NEAR(chimmili_radius_m(p, 60 / k), p.equilibrium_radius_m, 1e-15 * p.equilibrium_radius_m);
  // R_eq -> infinity: Eq 20 -> Eq 18, relative gap ~ (R_p/R_eq)^3 e^(k t) / 3 = 1e-12 e / 3.
  p.equilibrium_radius_m = 1e4 * p.primary_radius_m;
  EXPECT_NEAR(chimmili_radius_m(p, 1 / k) / no_fragmentation_radius_m(p, 1 / k), 1.0, 1e-11);
}

TEST(ChimmiliClosedForm, StartAtEquilibriumStaysThere) {
  auto p = paper_like();
  p.equilibrium_radius_m = p.primary_radius_m;
  const auto h = solve_chimmili_ode(p, {0.0, 1.0, 100.0}, {});
  for (Real r : h.radius_m) EXPECT_DOUBLE_EQ(r, p.primary_radius_m);  // dx/dt = 0 exactly
}

TEST(ChimmiliClosedForm, ErrorFallsWithToleranceOverTheWorkPrecisionSweep) {
  const auto rows = chimmili_work_precision({1e-4, 1e-7, 1e-10});
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& r : rows) EXPECT_LE(r.max_error, 100 * r.relative_tolerance);
  EXPECT_LT(rows[1].max_error, rows[0].max_error);
  EXPECT_LT(rows[2].max_error, rows[1].max_error);
  EXPECT_GT(rows[2].stats.steps, rows[0].stats.steps);  // more work for more precision
}

TEST(ChimmiliClosedForm, BadParametersAreInputErrors) {
  auto p = paper_like();
  p.collision_efficiency = 1.5;
  EXPECT_THROW(chimmili_radius_m(p, 1.0), InputError);
  p = paper_like();
  p.equilibrium_radius_m = 0;
  EXPECT_THROW(solve_chimmili_ode(p, {1.0}, {}), InputError);
  EXPECT_NO_THROW(no_fragmentation_radius_m(p, 1.0));  // Eq 18 has no R_eq
  p = paper_like();
  EXPECT_THROW(solve_chimmili_ode(p, {1.0, 0.5}, {}), InputError);
}
