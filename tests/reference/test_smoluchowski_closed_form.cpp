// Constant-kernel population balance against Smoluchowski's solution, class by class.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/population_balance.hpp"
#include "reference/smoluchowski.hpp"
#include "reference/work_precision.hpp"

using namespace afloc;
using namespace afloc::reference;

TEST(SmoluchowskiClosedForm, ClassesSumToTotalAndMass) {
  // Identities of the closed form: sum n_k = N(t), sum k n_k = N0 (series truncated where the
  // terms are below 1e-17 of N0).
  const Real n0 = 1e16, K = 1e-17, t = 3.0 / (K * n0);
  Real total = 0, mass = 0;
  for (int k = 1; k <= 400; ++k) {
    const Real nk = smoluchowski_constant_kernel_class(k, n0, K, t);
    total += nk;
    mass += k * nk;
  }
  EXPECT_NEAR(total / n0, smoluchowski_constant_kernel_total(n0, K, t) / n0, 1e-14);
  EXPECT_NEAR(mass / n0, 1.0, 1e-13);
}

TEST(SmoluchowskiClosedForm, PopulationBalanceMatchesClassByClass) {
  PopulationBalanceParameters p;
  p.grid.largest_size = 60;  // tail beyond 60 at tau = 2 is 2^-60 of N0: below the tolerance
  p.aggregation.name = "constant";
  p.aggregation.rate_constant_m3_per_s = 1e-17;
  const Real K0 = p.aggregation.rate_constant_m3_per_s;
  const Real n0 = 5.79e16, unit = 1.0 / (K0 * n0);
  CvodeOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-13;
  const std::vector<Real> times = {0.5 * unit, 1.0 * unit, 2.0 * unit};
  auto h = PopulationBalance(p).solve(monodisperse_state(60, n0), times, o);
  for (std::size_t t = 0; t < times.size(); ++t) {
    for (int k = 1; k <= 60; ++k) {
      const Real exact = smoluchowski_constant_kernel_class(k, n0, K0, times[t]);
      // 100 x reltol relative to N0: the state is scaled by N0 (see PopulationBalance::solve).
      EXPECT_NEAR(h.number_density[t][k - 1] / n0, exact / n0, 100 * o.relative_tolerance)
          << "class " << k << " tau " << times[t] / unit;
    }
    EXPECT_NEAR(total_number_density(h.number_density[t]) / n0,
                smoluchowski_constant_kernel_total(n0, K0, times[t]) / n0,
                100 * o.relative_tolerance);
  }
}

TEST(SmoluchowskiClosedForm, ErrorFallsWithToleranceDenseAndBand) {
  for (auto kind : {LinearSolverKind::dense, LinearSolverKind::dense_sundials, LinearSolverKind::band}) {
    const auto rows = smoluchowski_work_precision({1e-4, 1e-7, 1e-10}, kind);
    for (const auto& r : rows) EXPECT_LE(r.max_error, 100 * r.relative_tolerance);
    EXPECT_LT(rows[2].max_error, rows[1].max_error);
    EXPECT_LT(rows[1].max_error, rows[0].max_error);
  }
}
