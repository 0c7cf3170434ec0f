// Eq 23 regression: exact on exact fractal data, within its standard error on noisy data;
// d_f of deterministic fractal clusters of discs (Vicsek, Sierpinski) of known dimension
// recovered within 0.03 through the radius of gyration the DEM writes; fits outside their
// validity (small flocs only, means dominated by singlets, equivalent-area radius) reported as
// not determined with the reason.
#include <gtest/gtest.h>

#include <array>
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
  FractalValidity all;
  all.min_mean_primaries = 1;  // exact power law: every point is valid
  const auto f = fit_fractal_dimension_over_time(t, r, n, 0, 1, all);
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
  FractalValidity v;
  v.min_mean_primaries = 1;
  v.min_points = 3;
  const auto f = fit_fractal_dimension_over_time(t, r, n, 1.5, 4.5, v);  // t = 2, 3, 4
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_EQ(f.points_used, 3u);
  EXPECT_DOUBLE_EQ(f.window_start, 2);
  EXPECT_DOUBLE_EQ(f.window_end, 4);
  const auto none = fit_fractal_dimension_over_time({0, 1}, {1, 1}, {1, 1}, 0, 10);
  EXPECT_FALSE(none.ok);  // only singlets: d_f undefined
  // The default window needs mean primaries per floc >= 5: here n = 9, 16, 25 at t = 3..5,
  // three points, fewer than the five required.
  const auto short_window = fit_fractal_dimension_over_time(t, r, n, 0, 10);
  EXPECT_FALSE(short_window.ok);
  EXPECT_NE(short_window.message.find("singlets and small flocs dominate"), std::string::npos) << short_window.message;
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
  FractalValidity v;
  v.min_primaries = 2;
  const auto f = fit_fractal_dimension_per_floc(np, r, v);
  ASSERT_TRUE(f.ok) << f.message;
  // Noise in x biases OLS slightly toward zero (attenuation ~ var(noise)/var(ln r) ~ 0.6 %);
  // the 3-sigma band (SE ~ 0.01) covers it at this size.
  EXPECT_NEAR(f.fractal_dimension, 1.75, 3 * f.standard_error + 0.006 * 1.75);
  EXPECT_GT(f.standard_error, 0);
}

namespace {

using Disc = std::array<Real, 2>;  // centre of a primary of radius R_p = 1

// R_F/R_p as the DEM writes it (flocs/floc_measures.hpp, gyration definition): equal primaries,
// R_g^2 = mean |r_k - r_CG|^2 + R_p^2, so a singlet has R_F = R_p.
Real gyration_radius_over_Rp(const std::vector<Disc>& c) {
  Real mx = 0, my = 0;
  for (const auto& d : c) {
    mx += d[0];
    my += d[1];
  }
  mx /= static_cast<Real>(c.size());
  my /= static_cast<Real>(c.size());
  Real s = 0;
  for (const auto& d : c) s += (d[0] - mx) * (d[0] - mx) + (d[1] - my) * (d[1] - my);
  return std::sqrt(s / static_cast<Real>(c.size()) + 1);
}

// Generation g of a self-similar cluster of touching discs (diameter 2): the union of copies of
// generation g-1 shifted by offsets * (size of generation g-1 in diameters) * 2.
std::vector<Disc> self_similar(int g, const std::vector<Disc>& offsets, Real scale) {
  std::vector<Disc> c = {{0, 0}};
  for (int k = 1; k <= g; ++k) {
    const Real L = 2 * std::pow(scale, k - 1);
    std::vector<Disc> next;
    for (const auto& o : offsets)
      for (const auto& d : c) next.push_back({d[0] + L * o[0], d[1] + L * o[1]});
    c = std::move(next);
  }
  return c;
}

// Per-floc Eq 23 over generations [g0, g1] of one fractal, as flocs of one snapshot.
FractalFit fit_generations(int g0, int g1, const std::vector<Disc>& offsets, Real scale) {
  std::vector<long> np;
  std::vector<Real> r;
  for (int g = g0; g <= g1; ++g) {
    const auto c = self_similar(g, offsets, scale);
    np.push_back(static_cast<long>(c.size()));
    r.push_back(gyration_radius_over_Rp(c));
  }
  // Singlets and dimers as a real snapshot has them: the default validity leaves them out.
  for (int i = 0; i < 50; ++i) {
    np.push_back(1);
    r.push_back(1);
    np.push_back(2);
    r.push_back(std::sqrt(2.0));
  }
  return fit_fractal_dimension_per_floc(np, r);
}

}  // namespace

TEST(FractalDimension, VicsekClustersOfDiscsGiveLn5OverLn3) {
  // Vicsek cross: 5 copies (centre and the 4 neighbours at one cluster width), 5^g discs at a
  // width of 3^g diameters, d_f = ln 5 / ln 3 = 1.4650. Generations 0-6 (1 to 15625 discs); the
  // default validity keeps the flocs of >= 10 primaries (generations 2-6).
  const auto f = fit_generations(0, 6, {{{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}}}, 3);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_EQ(f.points_used, 5u);
  EXPECT_NEAR(f.fractal_dimension, std::log(5.0) / std::log(3.0), 0.03);
}

TEST(FractalDimension, SierpinskiClustersOfDiscsGiveLn3OverLn2) {
  // Sierpinski gasket: 3 copies at the corners of a triangle of side one cluster width, 3^g
  // discs at a side of 2^g diameters, d_f = ln 3 / ln 2 = 1.5850. Generations 0-8 (1 to 6561).
  const Real h = std::sqrt(3.0) / 2;
  const auto f = fit_generations(0, 8, {{{0, 0}, {1, 0}, {0.5, h}}}, 2);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_EQ(f.points_used, 6u);  // generations 3-8: 27 to 6561 discs
  EXPECT_NEAR(f.fractal_dimension, std::log(3.0) / std::log(2.0), 0.03);
}

TEST(FractalDimension, SmallFlocsOnlyAreNotDetermined) {
  // Flocs of 2 to 9 primaries: below the default 10, whatever their radii.
  std::vector<long> np;
  std::vector<Real> r;
  for (long n = 2; n < 10; ++n)
    for (int k = 0; k < 5; ++k) {
      np.push_back(n);
      r.push_back(std::pow(static_cast<Real>(n), 1 / 1.7));
    }
  const auto f = fit_fractal_dimension_per_floc(np, r);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.message.find("0 flocs of >= 10 primaries (largest floc 9)"), std::string::npos) << f.message;
}

TEST(FractalDimension, EquivalentAreaRadiusIsNotAFractalMeasure) {
  // R_A = R_p sqrt(n_p) for equal primaries: the slope is 2 by construction, not a measurement.
  std::vector<long> np;
  std::vector<Real> r;
  for (long n = 10; n < 200; n += 7) {
    np.push_back(n);
    r.push_back(std::sqrt(static_cast<Real>(n)));
  }
  const auto f = fit_fractal_dimension_per_floc(np, r);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.message.find("equivalent-area"), std::string::npos) << f.message;
}
