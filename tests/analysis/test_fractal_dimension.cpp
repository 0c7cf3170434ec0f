// Eq 23 regression: exact on exact fractal data, within its standard error on noisy data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/fractal_dimension.hpp"

using namespace afloc;
using namespace afloc::analysis;

TEST(FractalDimension, ExactFractalDataGiveTheExponent) {
  std::vector<Real> t, r, n;
  for (int i = 0; i < 30; ++i) {
    t.push_back(1e-3 * i);
    r.push_back(1 + 0.3 * i);
    n.push_back(1.3 * std::pow(r.back(), 1.696));  // k = 1.3, d_f = 1.696 (the paper's value)
  }
  const auto f = fit_fractal_dimension_over_time(t, r, n, 0, 1);
  ASSERT_TRUE(f.ok) << f.message;
  // The first point has n = 1.3 > 1, so all 30 are used; identities to rounding (1e-12).
  EXPECT_EQ(f.points_used, 30u);
  EXPECT_NEAR(f.fractal_dimension, 1.696, 1e-12);
  EXPECT_NEAR(f.prefactor, 1.3, 1e-12);
  EXPECT_LT(f.standard_error, 1e-12);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
}

TEST(FractalDimension, WindowExcludesEarlyAndOutOfRangePoints) {
  std::vector<Real> t = {0, 1, 2, 3, 4, 5}, r = {1, 1.5, 2, 3, 4, 5}, n(6);
  for (int i = 0; i < 6; ++i) n[i] = std::pow(r[i], 2.0);
  const auto f = fit_fractal_dimension_over_time(t, r, n, 1.5, 4.5);  // t = 2, 3, 4
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.points_used, 3u);
  EXPECT_DOUBLE_EQ(f.window_start, 2);
  EXPECT_DOUBLE_EQ(f.window_end, 4);
  const auto none = fit_fractal_dimension_over_time({0, 1}, {1, 1}, {1, 1}, 0, 10);
  EXPECT_FALSE(none.ok);  // only singlets: d_f undefined
}

TEST(FractalDimension, NoisyDataWithinThreeStandardErrors) {
  std::mt19937_64 rng(3);
  std::normal_distribution<Real> noise(0, 0.05);
  std::vector<long> np;
  std::vector<Real> r;
  for (int i = 0; i < 400; ++i) {
    const Real ri = 1.2 + 10.0 * i / 400;
    r.push_back(ri * std::exp(noise(rng)));
    np.push_back(std::max<long>(2, std::lround(2 * std::pow(ri, 1.75))));
  }
  const auto f = fit_fractal_dimension_per_floc(np, r);
  ASSERT_TRUE(f.ok);
  // Noise in x biases OLS slightly toward zero (attenuation ~ var(noise)/var(ln r) ~ 0.6 %);
  // the 3-sigma band (SE ~ 0.01) covers it at this size.
  EXPECT_NEAR(f.fractal_dimension, 1.75, 3 * f.standard_error + 0.006 * 1.75);
  EXPECT_GT(f.standard_error, 0);
}
