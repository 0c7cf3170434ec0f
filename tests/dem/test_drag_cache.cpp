// The cached Re^0.687 of the drag laws equals std::pow to round-off, along slowly and
// suddenly changing Reynolds-number histories (the cache must never return a stale value).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "dem/placement.hpp"
#include "drag/drag_correlations.hpp"
#include "drag/reynolds_power_cache.hpp"

namespace afloc::drag {
namespace {

TEST(ReynoldsPowerCache, EqualsStdPowToRoundOff) {
  ReynoldsPowerCache cache;
  cache.resize(3);
  dem::SeededUniform u(5);
  Real re[3] = {1e-6, 0.03, 50};
  Real worst = 0;
  for (int step = 0; step < 200000; ++step) {
    re[0] *= 1 + 1e-5 * (u.next() - 0.5);                 // slow drift: cache holds
    re[1] = step % 1000 == 0 ? 0.03 * (1 + u.next()) : re[1] * (1 + 1e-4 * (u.next() - 0.5));
    re[2] = 1e-3 + 900 * u.next();                        // jumps every step: always exact
    for (std::size_t i = 0; i < 3; ++i) {
      const Real p = cache.power(i, re[i]);
      const Real exact = std::pow(re[i], 0.687);
      // the drag factor 1 + 0.15 p is what matters (Table 1 C_D Re_p)
      worst = std::max(worst, std::abs(0.15 * (p - exact)) / (1 + 0.15 * exact));
    }
  }
  EXPECT_LT(worst, 4e-16);  // two units of double round-off on a factor of order one
  // and the cache did spare most of the pow calls of the slowly varying histories
  EXPECT_LT(cache.evaluations(), 200000u + 60000u);
}

TEST(ReynoldsPowerCache, VoidageFactorEqualsStdPowToRoundOff) {
  ReynoldsPowerCache cache(-2.65);
  cache.resize(2);
  dem::SeededUniform u(8);
  Real eps[2] = {0.99, 0.5};
  Real worst = 0;
  for (int step = 0; step < 100000; ++step) {
    eps[0] = std::min(1.0, eps[0] * (1 + 2e-7 * (u.next() - 0.5)));  // a primary drifting in a cell
    eps[1] = 0.3 + 0.69 * u.next();                                    // jumps: always exact
    for (std::size_t i = 0; i < 2; ++i) {
      const Real exact = std::pow(eps[i], -2.65);
      worst = std::max(worst, std::abs(cache.power_relative(i, eps[i]) - exact) / exact);
    }
  }
  // budget: the omitted Taylor term (< 1e-16), the rounding of the cubic's evaluation (about
  // 2 ulp) and std::pow's own (0.5 ulp): 3 ulp.
  EXPECT_LT(worst, 3 * std::numeric_limits<Real>::epsilon());
  EXPECT_LT(cache.evaluations(), 100000u + 20000u);
}

// A restart takes the same hits and misses as the run it resumes (bit-identical restarts), and
// a checkpoint of the older form (the admissible d^2 where the admissible d^6 is now kept) still
// gives std::pow to round-off.
TEST(ReynoldsPowerCache, CheckpointStateRoundTripsAndReadsTheOlderForm) {
  ReynoldsPowerCache run;
  run.resize(4);
  dem::SeededUniform u(11);
  Real re[4] = {0.01, 0.03, 0.2, 3};
  auto drift = [&]() {
    for (Real& r : re) r *= 1 + 2e-3 * (u.next() - 0.5);  // hits and, now and then, misses
  };
  for (int step = 0; step < 1000; ++step) {
    drift();
    for (std::size_t i = 0; i < 4; ++i) (void)run.power(i, re[i]);
  }
  const std::vector<Real> saved = run.state();
  ReynoldsPowerCache resumed;
  resumed.set_state(saved);
  EXPECT_EQ(resumed.state(), saved);
  // the older form: the third entry was min(0.01, cbrt(d6_max)) >= 0
  std::vector<Real> older = saved;
  for (std::size_t k = 2; k < older.size(); k += 3) older[k] = std::min(Real(0.01), std::cbrt(-older[k]));
  ReynoldsPowerCache from_older;
  from_older.set_state(older);
  Real worst = 0;
  for (int step = 0; step < 1000; ++step) {
    drift();
    for (std::size_t i = 0; i < 4; ++i) {
      const Real p = run.power(i, re[i]);
      EXPECT_EQ(resumed.power(i, re[i]), p);
      const Real exact = std::pow(re[i], 0.687);
      worst = std::max(worst, std::abs(0.15 * (from_older.power(i, re[i]) - exact)) / (1 + 0.15 * exact));
    }
  }
  EXPECT_LT(worst, 4e-16);  // as EqualsStdPowToRoundOff
}

TEST(ReynoldsPowerCache, DragCorrelationsMeetAtTheDiluteLimit) {
  // Wen-Yu at eps = 1 is Stokes drag 3 pi mu D times the Schiller-Naumann factor.
  const FluidProperties f{607, 2.4e-4};
  const Real d = 1e-6, slip = 1e-3;
  const Real re = 607 * d * slip / 2.4e-4;
  EXPECT_NEAR(wen_yu_drag(f, 1.0, d, slip) / stokes_drag(f, 1.0, d, 0), 1 + 0.15 * std::pow(re, 0.687), 1e-15);
  // no 0/0 for a particle moving with the fluid
  EXPECT_TRUE(std::isfinite(gidaspow_drag(f, 0.5, d, 0.0)));
  EXPECT_TRUE(std::isfinite(gidaspow_drag(f, 0.95, d, 0.0)));
  // Gidaspow's switch jumps at eps = 0.8 by about 15 %; the blend is continuous there.
  const Real below = gidaspow_drag(f, 0.8 - 1e-9, d, 0.01), above = gidaspow_drag(f, 0.8, d, 0.01);
  EXPECT_GT(std::abs(below - above) / above, 0.05);
  const Real b1 = blended_gidaspow_drag(f, 0.8 - 1e-9, d, 0.01), b2 = blended_gidaspow_drag(f, 0.8, d, 0.01);
  EXPECT_LT(std::abs(b1 - b2) / b2, 1e-6);
  // Ergun stays finite as the porosity is driven towards zero inside a dense floc
  EXPECT_TRUE(std::isfinite(gidaspow_drag(f, 1e-3, d, 0.01)));
}

}  // namespace
}  // namespace afloc::drag
