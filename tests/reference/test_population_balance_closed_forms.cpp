// Population balance against closed forms (cpp/reference/smoluchowski.hpp): Smoluchowski's
// constant, sum and product kernels (classes and the moments M0, M1, M2), random scission and
// the equal binary cascade (pure breakage), and the steady state of constant aggregation with
// random scission (known total number). CVODE BDF, dense analytic Jacobian, reltol 1e-10 and
// abstol 1e-13 on the state scaled by the total mass; every error is asserted within
// 100 x reltol relative to the scale of the quantity (N0 for densities, the exact value for
// moments): CVODE controls the local error, the global error is a modest multiple of it.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/population_balance.hpp"
#include "reference/smoluchowski.hpp"

using namespace afloc;
using namespace afloc::reference;

namespace {

constexpr Real kN0 = 5.79e16;  // primaries per m^3 at phi = 0.0303, R_p = 0.5 um
constexpr Real kRtol = 1e-10;
constexpr Real kBound = 100 * kRtol;

CvodeOptions tight() {
  CvodeOptions o;
  o.relative_tolerance = kRtol;
  o.absolute_tolerance = 1e-13;
  return o;
}

PopulationBalanceParameters aggregation_only(const char* kernel, long classes, Real k0) {
  PopulationBalanceParameters p;
  p.grid.largest_size = classes;
  p.aggregation.name = kernel;
  p.aggregation.rate_constant_m3_per_s = k0;
  return p;
}

using ClassFn = Real (*)(int, Real, Real, Real);
using MomentFn = Real (*)(Real, Real, Real);

// Classes, number, mass and second moment at the given dimensionless times K0 N0 t.
void expect_aggregation_closed_form(const char* kernel, long classes, const std::vector<Real>& scaled_times,
                                    ClassFn cls, MomentFn total, MomentFn second) {
  const Real k0 = 1e-17;
  const PopulationBalance pbe(aggregation_only(kernel, classes, k0));
  std::vector<Real> times;
  for (Real s : scaled_times) times.push_back(s / (k0 * kN0));
  const auto h = pbe.solve(pbe.monodisperse(kN0), times, tight());
  for (std::size_t t = 0; t < times.size(); ++t) {
    const auto& n = h.number_density[t];
    for (int k = 1; k <= classes; ++k)
      EXPECT_NEAR(n[k - 1] / kN0, cls(k, kN0, k0, times[t]) / kN0, kBound) << kernel << " class " << k;
    EXPECT_NEAR(pbe.moment(n, 0) / total(kN0, k0, times[t]), 1.0, kBound) << kernel << " M0";
    EXPECT_NEAR(pbe.moment(n, 1) / kN0, 1.0, kBound) << kernel << " M1";
    EXPECT_NEAR(pbe.moment(n, 2) / second(kN0, k0, times[t]), 1.0, kBound) << kernel << " M2";
  }
}

}  // namespace

TEST(PopulationBalanceClosedForm, ConstantKernelClassesAndMoments) {
  // Tail beyond 80 classes at tau = 2: 80^2 2^-81 of N0.
  expect_aggregation_closed_form("constant", 80, {0.5, 1.0, 2.0}, smoluchowski_constant_kernel_class,
                                 smoluchowski_constant_kernel_total, smoluchowski_constant_kernel_second_moment);
}

TEST(PopulationBalanceClosedForm, SumKernelClassesAndMoments) {
  // At K0 N0 t = 0.7, T = 0.50: n_k ~ (T e^(1-T))^k = 0.83^k, so k^2 n_k at 150 is ~1e-12 of N0.
  expect_aggregation_closed_form("sum", 150, {0.2, 0.4, 0.7}, smoluchowski_sum_kernel_class,
                                 smoluchowski_sum_kernel_total, smoluchowski_sum_kernel_second_moment);
}

TEST(PopulationBalanceClosedForm, ProductKernelClassesAndMomentsBeforeGelation) {
  // Gelation at K0 N0 t = 1; at 0.5 the tail k^(-1/2) 0.82^k at 150 is ~1e-14.
  expect_aggregation_closed_form("product", 150, {0.1, 0.3, 0.5}, smoluchowski_product_kernel_class,
                                 smoluchowski_product_kernel_total, smoluchowski_product_kernel_second_moment);
}

TEST(PopulationBalanceClosedForm, RandomScissionClassByClass) {
  // Chains of 40 primaries, every bond breaking at A: selection linear in the bonds, uniform
  // daughters.
  const int L = 40;
  const Real A = 2.0, n0 = kN0 / L;
  PopulationBalanceParameters p;
  p.grid.largest_size = L;
  p.aggregation.name = "none";
  p.breakage.name = "linear_bonds";
  p.breakage.prefactor = A;
  p.breakage.shear_exponent = 0;
  p.daughters.name = "uniform";
  const PopulationBalance pbe(p);
  std::vector<Real> start(L, 0.0);
  start[L - 1] = n0;
  const std::vector<Real> times = {0.01, 0.1, 0.5, 2.0};
  const auto h = pbe.solve(start, times, tight());
  for (std::size_t t = 0; t < times.size(); ++t) {
    for (int k = 1; k <= L; ++k)
      EXPECT_NEAR(h.number_density[t][k - 1] / kN0, random_scission_class(k, L, n0, A, times[t]) / kN0, kBound)
          << "class " << k << " t " << times[t];
    EXPECT_NEAR(pbe.moment(h.number_density[t], 1) / kN0, 1.0, kBound);
  }
}

TEST(PopulationBalanceClosedForm, EqualBinaryCascadeLevels) {
  // Flocs of 64 primaries halving at a constant rate S (power law with exponents 0).
  const int m = 6;
  const Real S = 3.0, n0 = kN0 / 64;
  PopulationBalanceParameters p;
  p.grid.largest_size = 64;
  p.aggregation.name = "none";
  p.breakage.name = "power_law";
  p.breakage.prefactor = S;
  p.breakage.shear_exponent = 0;
  p.breakage.size_exponent = 0;
  p.daughters.name = "equal_binary";
  const PopulationBalance pbe(p);
  std::vector<Real> start(64, 0.0);
  start[63] = n0;
  const std::vector<Real> times = {0.1, 0.7, 3.0};
  const auto h = pbe.solve(start, times, tight());
  for (std::size_t t = 0; t < times.size(); ++t)
    for (int j = 0; j <= m; ++j) {
      const int size = 1 << (m - j);
      EXPECT_NEAR(h.number_density[t][size - 1] / kN0, equal_binary_cascade_level(j, m, n0, S, times[t]) / kN0, kBound)
          << "size " << size << " t " << times[t];
    }
}

TEST(PopulationBalanceClosedForm, AggregationScissionSteadyTotalNumber) {
  // Constant K0 against random scission A with 2A/K0 = M/12: the steady state is geometric,
  // n_k = a x^k with x = 3/4 (mean 4 primaries); x^120 = 1e-15, so 120 classes hold it.
  const Real k0 = 1e-17, A = k0 * kN0 / 24;
  PopulationBalanceParameters p;
  p.grid.largest_size = 120;
  p.aggregation.name = "constant";
  p.aggregation.rate_constant_m3_per_s = k0;
  p.breakage.name = "linear_bonds";
  p.breakage.prefactor = A;
  p.breakage.shear_exponent = 0;
  const PopulationBalance pbe(p);
  const auto h = pbe.solve(pbe.monodisperse(kN0), {300 / (k0 * kN0)}, tight());
  const auto& n = h.number_density.back();
  const Real exact_total = aggregation_scission_steady_total(k0, A, kN0);
  EXPECT_NEAR(exact_total / kN0, 0.25, 1e-15);  // x = 3/4 by the choice of A
  EXPECT_NEAR(pbe.moment(n, 0) / exact_total, 1.0, kBound);
  for (int k = 1; k <= 120; ++k)
    EXPECT_NEAR(n[k - 1] / kN0, aggregation_scission_steady_class(k, k0, A, kN0) / kN0, kBound) << "class " << k;
}

TEST(PopulationBalanceClosedForm, FixedPivotKeepsNumberAndMassMomentsExactly) {
  // On a geometric grid (ratio 2, 21 pivots to 2^20) the fixed-pivot equations keep M0 and M1
  // exact for the constant and the sum kernel: dM0/dt = -K0 M0^2/2 and -K0 M1 M0 hold on any
  // pivots. The classes are not resolved, the two moments are (to the solver tolerance). The
  // grid reaches far: the fixed pivot spreads mass toward large sizes (for the sum kernel a grid
  // to 1024 loses 2e-5 of M0 at K0 N0 t = 1 through the truncation).
  for (const char* kernel : {"constant", "sum"}) {
    PopulationBalanceParameters p = aggregation_only(kernel, 1L << 20, 1e-17);
    p.grid.kind = "geometric";
    p.grid.ratio = 2;
    const PopulationBalance pbe(p);
    ASSERT_EQ(pbe.class_count(), 21);
    const Real unit = 1 / (1e-17 * kN0);
    const std::vector<Real> scaled = {0.25, 0.5, 1.0};
    std::vector<Real> times;
    for (Real s : scaled) times.push_back(s * unit);
    const auto h = pbe.solve(pbe.monodisperse(kN0), times, tight());
    for (std::size_t t = 0; t < times.size(); ++t) {
      const Real exact = std::string(kernel) == "constant" ? smoluchowski_constant_kernel_total(kN0, 1e-17, times[t])
                                                           : smoluchowski_sum_kernel_total(kN0, 1e-17, times[t]);
      EXPECT_NEAR(pbe.moment(h.number_density[t], 0) / exact, 1.0, kBound) << kernel;
      EXPECT_NEAR(pbe.moment(h.number_density[t], 1) / kN0, 1.0, kBound) << kernel;
    }
  }
}

TEST(PopulationBalanceSectional, ConvergesToTheDiscreteGridAsTheRatioFalls) {
  // The problem of `afloc_reference_verify`'s sectional table on a smaller range: perikinetic
  // aggregation with power-law breakage to 300 primaries. The fixed pivot keeps M0 and M1 but
  // not the higher moments: its error in the mean radius must fall with the ratio r and be
  // below 1e-3 at r = 1.1 (measured 2e-4 on the 800-primary problem, docs/verification_reference.md).
  PopulationBalanceParameters p;
  p.grid.largest_size = 300;
  p.aggregation.name = "perikinetic";
  p.breakage.name = "power_law";
  p.breakage.prefactor = 0.01;
  p.breakage.shear_exponent = 0;
  const std::vector<Real> times = {5, 20};
  const PopulationBalance discrete(p);
  const auto ref = discrete.solve(discrete.monodisperse(kN0), times, tight());
  std::vector<Real> errors;
  for (Real r : {2.0, 1.3, 1.1}) {
    p.grid.kind = "geometric";
    p.grid.ratio = r;
    const PopulationBalance s(p);
    const auto h = s.solve(s.monodisperse(kN0), times, tight());
    Real e = 0;
    for (std::size_t t = 0; t < times.size(); ++t) {
      const Real exact = discrete.mean_radius_over_primary(ref.number_density[t], 1.7);
      e = std::max(e, std::abs(s.mean_radius_over_primary(h.number_density[t], 1.7) - exact) / exact);
      EXPECT_NEAR(s.moment(h.number_density[t], 1) / kN0, 1.0, kBound);  // primaries kept exactly
    }
    errors.push_back(e);
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 1e-3);
}

TEST(PopulationBalanceSectional, StiffWideRangeBreakageFinishesAndKeepsMass) {
  // Breakage ~100 x faster than aggregation on a grid to 1e5 primaries (29 pivots): BDF with
  // the dense analytic Jacobian takes a bounded number of steps and keeps the primaries.
  PopulationBalanceParameters p;
  p.grid.kind = "geometric";
  p.grid.ratio = 1.5;
  p.grid.largest_size = 100000;
  p.efficiency.value = 0.053;
  p.breakage.name = "power_law";
  p.breakage.prefactor = 0.1;
  const PopulationBalance pbe(p);
  CvodeOptions o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = 1e-14;
  const auto h = pbe.solve(pbe.monodisperse(kN0), {0.01, 1.0, 100.0}, o);
  EXPECT_NEAR(pbe.moment(h.number_density.back(), 1) / kN0, 1.0, 100 * o.relative_tolerance);
  EXPECT_LT(h.stats.steps, 2000);
  EXPECT_GT(pbe.mean_primaries(h.number_density.back()), 1.0);  // some aggregation survives
}
