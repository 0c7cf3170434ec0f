// The semi-implicit exchange (docs/coupling.md): what it conserves, exactly, and how its mismatch
// with the particles falls with the fluid step. The scene of test_momentum_exchange.cpp: a cloud of
// primaries pulled by a body force through still fluid (symmetry planes, no driving gradient).
// Per fluid step the fluid receives the drag impulse J of the step plus the correction
// K_eff dt ((u^{n+1} - u^n) - (v^{n+1} - v^n)); the corrections' sum is the particle-fluid momentum
// mismatch, and it telescopes to K_eff dt times the change of the slip: first order in dt_f.
#include <gtest/gtest.h>

#include <cmath>

#include "pulled_cloud.hpp"

namespace afloc::coupling {
namespace {

using testing::Exchanged;
using testing::run_cloud;

// Exactly conserved: the particles' drag impulse is what is deposited (round-off), and the fluid's
// momentum changes by minus the deposit plus the corrections (to the SIMPLE tolerance, as for the
// explicit exchange). The correction is the whole particle-fluid mismatch, and it is not negligible
// at this step (so the accounting above is not trivially the explicit one).
TEST(SemiImplicitExchange, FluidReceivesTheImpulsePlusTheStatedCorrection) {
  const Exchanged e = run_cloud(ExchangeScheme::semi_implicit, 1e-7, 2e-6);
  ASSERT_LT(e.drag_impulse, 0);
  EXPECT_NEAR(e.deposited, e.drag_impulse, 1e-10 * std::abs(e.drag_impulse));
  EXPECT_NEAR(e.fluid_gain, -(e.deposited + e.correction), 1e-5 * std::abs(e.drag_impulse));
  EXPECT_GT(std::abs(e.correction), 1e-3 * std::abs(e.drag_impulse));
}

// The mismatch (the corrections' sum) over a fixed time falls at first order in dt_f: halving the
// fluid step halves it (observed order within 0.15 of 1 on both halvings).
TEST(SemiImplicitExchange, MismatchFallsAtFirstOrderInTheFluidStep) {
  const Real end = 1.6e-6;
  const Real m1 = run_cloud(ExchangeScheme::semi_implicit, 4e-8, end).correction;
  const Real m2 = run_cloud(ExchangeScheme::semi_implicit, 2e-8, end).correction;
  const Real m3 = run_cloud(ExchangeScheme::semi_implicit, 1e-8, end).correction;
  const Real order1 = std::log2(m1 / m2), order2 = std::log2(m2 / m3);
  EXPECT_NEAR(order1, 1, 0.15) << m1 << " " << m2 << " " << m3;
  EXPECT_NEAR(order2, 1, 0.15) << m1 << " " << m2 << " " << m3;
}

// The explicit scheme has no correction (its exact conservation is test_momentum_exchange.cpp).
TEST(SemiImplicitExchange, ExplicitSchemeHasNoCorrection) {
  const Exchanged e = run_cloud(ExchangeScheme::explicit_impulse, 1e-7, 5e-7);
  EXPECT_EQ(e.correction, 0);
  EXPECT_NEAR(e.fluid_gain, -e.deposited, 1e-5 * std::abs(e.drag_impulse));
}

}  // namespace
}  // namespace afloc::coupling
