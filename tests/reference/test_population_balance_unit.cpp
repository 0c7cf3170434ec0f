// Population balance: analytic Jacobian, conservation, collision-count convention, and the
// stiff and degenerate cases of issue 6.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "reference/population_balance.hpp"

using namespace afloc;
using namespace afloc::reference;

namespace {
PopulationBalanceParameters orthokinetic_with_fragmentation(int N) {
  PopulationBalanceParameters p;  // paper-like: R_p 0.5 um, gamma 9375 1/s, beta 0.053
  p.grid.largest_size = N;
  p.physics.fractal_dimension = 1.7;
  p.efficiency.value = 0.053;
  p.breakage.name = "power_law";
  p.breakage.prefactor = 1e-3;  // S_i = 1e-3 gamma (R_i/R_p): comparable to aggregation
  return p;
}
constexpr Real kPrimariesPerM3 = 5.79e16;  // phi = 0.0303 with R_p = 0.5 um
}  // namespace

TEST(PopulationBalance, AnalyticJacobianMatchesCentralDifferences) {
  const PopulationBalance pbe(orthokinetic_with_fragmentation(12));
  const int N = 12;
  std::vector<Real> n(N);
  for (int k = 0; k < N; ++k) n[k] = kPrimariesPerM3 / (k + 1) / (k + 2);
  std::vector<Real> J(N * N, 0.0), fp(N), fm(N);
  pbe.jacobian(n.data(), J.data());
  Real jmax = 0;
  for (Real v : J) jmax = std::max(jmax, std::abs(v));
  for (int l = 0; l < N; ++l) {
    // Central difference with h ~ cbrt(eps) |n|: truncation and rounding both ~ eps^(2/3).
    const Real h = std::cbrt(std::numeric_limits<Real>::epsilon()) * n[l];
    auto np = n, nm = n;
    np[l] += h;
    nm[l] -= h;
    pbe.rhs(np.data(), fp.data());
    pbe.rhs(nm.data(), fm.data());
    for (int k = 0; k < N; ++k)
      EXPECT_NEAR(J[k + l * N], (fp[k] - fm[k]) / (2 * h), 1e-8 * jmax) << "k=" << k << " l=" << l;
  }
}

TEST(PopulationBalance, RightHandSideConservesMassToRounding) {
  const PopulationBalance pbe(orthokinetic_with_fragmentation(30));
  std::vector<Real> n(30), d(30);
  for (int k = 0; k < 30; ++k) n[k] = kPrimariesPerM3 * std::exp(-0.3 * k) / 10;
  pbe.rhs(n.data(), d.data());
  Real mass_rate = 0, scale = 0;
  for (int k = 0; k < 30; ++k) {
    mass_rate += (k + 1) * d[k];
    scale += (k + 1) * std::abs(d[k]);
  }
  EXPECT_LE(std::abs(mass_rate), 100 * std::numeric_limits<Real>::epsilon() * scale);
}

TEST(PopulationBalance, SolveConservesMassToSolverTolerance) {
  const PopulationBalance pbe(orthokinetic_with_fragmentation(60));
  CvodeOptions o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = 1e-14;
  auto h = pbe.solve(monodisperse_state(60, kPrimariesPerM3), {0.01, 0.1, 1.0}, o);
  for (const auto& n : h.number_density)
    EXPECT_NEAR(primary_number_density(n) / kPrimariesPerM3, 1.0, o.relative_tolerance);
  // Aggregation did happen: the mean size grew.
  EXPECT_GT(mean_primaries_per_floc(h.number_density.back()), 1.5);
}

TEST(PopulationBalance, LevichCountIsTwiceTheStrictPairCount) {
  // Monodisperse start: dN/dt = -(16/3) n^2 R_p^3 gamma beta (strict), -(32/3) (Levich, Eq 16).
  PopulationBalanceParameters p;
  p.grid.largest_size = 4;
  p.efficiency.value = 0.053;
  const Real n1 = kPrimariesPerM3;
  std::vector<Real> n = monodisperse_state(4, n1), d(4);
  const Real expected = (16.0 / 3.0) * n1 * n1 * std::pow(p.physics.primary_radius_m, 3) *
                        p.physics.shear_rate_1_per_s * p.efficiency.value;
  PopulationBalance(p).rhs(n.data(), d.data());
  EXPECT_NEAR(total_number_density(d), -expected, 1e-13 * expected);
  p.aggregation.collision_count = CollisionCount::levich;
  PopulationBalance(p).rhs(n.data(), d.data());
  EXPECT_NEAR(total_number_density(d), -2 * expected, 2e-13 * expected);
}

TEST(PopulationBalance, FastFragmentationReachesClosedFormSteadyState) {
  // N = 2, fragmentation 1e6 x the aggregation rate K M: the stiff case. Steady state of
  // dn2/dt = K/2 n1^2 - S n2 with n1 + 2 n2 = M:  n1 = 2 S M / (S + sqrt(S^2 + 4 K S M)).
  PopulationBalanceParameters p;
  p.grid.largest_size = 2;
  p.aggregation.name = "constant";
  p.aggregation.rate_constant_m3_per_s = 1e-17;
  const Real M = kPrimariesPerM3, K = p.aggregation.rate_constant_m3_per_s;
  p.breakage.name = "power_law";
  p.breakage.prefactor = 1e6 * K * M;
  p.breakage.shear_exponent = 0;
  p.breakage.size_exponent = 0;
  const PopulationBalance pbe(p);
  CvodeOptions o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = 1e-16;
  auto h = pbe.solve(monodisperse_state(2, M), {1e3 / (K * M)}, o);
  const Real S = pbe.fragmentation_rate_1_per_s(2);
  const Real n1 = 2 * S * M / (S + std::sqrt(S * S + 4 * K * S * M));
  EXPECT_NEAR(h.number_density.back()[0] / M, n1 / M, 100 * o.relative_tolerance);
  EXPECT_NEAR(h.number_density.back()[1] / M, (M - n1) / 2 / M, 100 * o.relative_tolerance);
  EXPECT_LT(h.stats.steps, 5000);  // BDF steps over the stiff transient: no hang
}

TEST(PopulationBalance, OneClassAndNoParticlesStayPut) {
  PopulationBalanceParameters p;
  p.grid.largest_size = 1;
  auto h = PopulationBalance(p).solve(monodisperse_state(1, kPrimariesPerM3), {1.0}, {});
  EXPECT_EQ(h.number_density.back()[0], kPrimariesPerM3);  // dn/dt = 0 exactly
  p.grid.largest_size = 20;
  auto z = PopulationBalance(p).solve(std::vector<Real>(20, 0.0), {1.0}, {});
  EXPECT_EQ(total_number_density(z.number_density.back()), 0.0);
}

TEST(PopulationBalance, BandSolverAgreesWithDense) {
  const PopulationBalance pbe(orthokinetic_with_fragmentation(40));
  CvodeOptions dense;
  dense.relative_tolerance = 1e-9;
  dense.absolute_tolerance = 1e-15;
  CvodeOptions band = dense;
  band.linear_solver = LinearSolverKind::band;
  band.band_upper = band.band_lower = 3;
  auto a = pbe.solve(monodisperse_state(40, kPrimariesPerM3), {0.5}, dense);
  auto b = pbe.solve(monodisperse_state(40, kPrimariesPerM3), {0.5}, band);
  // Both solve the same ODE to reltol 1e-9; 100 x reltol (relative to the mass) covers both.
  for (int k = 0; k < 40; ++k)
    EXPECT_NEAR(a.number_density[0][k] / kPrimariesPerM3, b.number_density[0][k] / kPrimariesPerM3, 100 * dense.relative_tolerance);
}

TEST(PopulationBalance, EigenLuAgreesWithSundialsLuAtCompareSize) {
  // compare's population balance: 300 discrete classes, dense Jacobian, its tolerances. The two
  // dense solvers factorise the same Newton matrices with the same pivoting; only round-off
  // differs, and with it CVODE's step sequence a little. Both meet reltol 1e-6, so the
  // solutions agree within 100 x reltol of the mass (as the band test above).
  const int N = 300;
  const PopulationBalance pbe(orthokinetic_with_fragmentation(N));
  CvodeOptions eigen_lu;
  eigen_lu.relative_tolerance = 1e-6;
  eigen_lu.absolute_tolerance = 1e-12;
  CvodeOptions sundials_lu = eigen_lu;
  sundials_lu.linear_solver = LinearSolverKind::dense_sundials;
  const std::vector<Real> times = {0.05, 0.5};
  auto a = pbe.solve(monodisperse_state(N, kPrimariesPerM3), times, eigen_lu);
  auto b = pbe.solve(monodisperse_state(N, kPrimariesPerM3), times, sundials_lu);
  for (std::size_t t = 0; t < times.size(); ++t) {
    // the state has moved well away from the monodisperse start (a test of something)
    ASSERT_GT(mean_primaries_per_floc(a.number_density[t]), 1.5);
    for (int k = 0; k < N; ++k)
      EXPECT_NEAR(a.number_density[t][k] / kPrimariesPerM3, b.number_density[t][k] / kPrimariesPerM3,
                  100 * eigen_lu.relative_tolerance)
          << "class " << k + 1 << " at t = " << times[t];
    EXPECT_NEAR(mean_primaries_per_floc(a.number_density[t]), mean_primaries_per_floc(b.number_density[t]),
                100 * eigen_lu.relative_tolerance * mean_primaries_per_floc(b.number_density[t]));
  }
}

TEST(PopulationBalance, BadInputIsRefused) {
  PopulationBalanceParameters p;
  p.grid.largest_size = 0;
  EXPECT_THROW(PopulationBalance{p}, InputError);
  p.grid.largest_size = 5;
  p.efficiency.value = 2;
  EXPECT_THROW(PopulationBalance{p}, InputError);
  p.efficiency.value = 0.1;
  const PopulationBalance pbe(p);
  EXPECT_THROW(pbe.solve(std::vector<Real>(4, 1.0), {1.0}, {}), InputError);
  EXPECT_THROW(pbe.solve(std::vector<Real>(5, -1.0), {1.0}, {}), InputError);
  EXPECT_THROW(pbe.solve(std::vector<Real>(5, 1.0), {1.0, 0.5}, {}), InputError);
}
