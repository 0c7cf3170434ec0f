// Two-way coupling conserves momentum: a cloud of primaries accelerated by a body force in
// still fluid (symmetry planes on both sides, no driving gradient, so nothing else acts on the
// fluid) hands the fluid exactly the momentum the drag takes from it.
#include <gtest/gtest.h>

#include <cmath>

#include "pulled_cloud.hpp"

namespace afloc::coupling {
namespace {

TEST(MomentumExchange, ParticleAndFluidMomentaChangeByEqualAndOppositeAmounts) {
  // 20 fluid steps of 1e-7 s: a strong pull gives a clear exchange in 2 us
  const testing::Exchanged e = testing::run_cloud(ExchangeScheme::explicit_impulse, 1e-7, 2e-6);
  ASSERT_LT(e.drag_impulse, 0);  // the fluid held the cloud back
  EXPECT_GT(std::abs(e.drag_impulse), 0.3 * e.pull);  // and the exchange is not small
  // The impulse handed to the fluid is the drag's share of the kicks: round-off.
  EXPECT_NEAR(e.deposited, e.drag_impulse, 1e-10 * std::abs(e.drag_impulse));
  // The fluid's momentum grew by that amount, to the SIMPLE tolerance.
  EXPECT_NEAR(e.fluid_gain, -e.drag_impulse, 1e-5 * std::abs(e.drag_impulse));
}

}  // namespace
}  // namespace afloc::coupling
