// The stepper that owns both clocks (Figure 2): the fluid clock ticks at whole multiples of
// dt_f, a stop inside a fluid step moves to the step's end, only the end time shortens the
// last step, and the DEM and the flow solver keep the same time.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "coupling/scene_stepper.hpp"
#include "dem/placement.hpp"

namespace afloc::coupling {
namespace {

constexpr Real kLength = 40e-6, kWidth = 20e-6, kDtF = 1e-7;

struct CoupledScene {
  std::unique_ptr<dem::DemSystem> dem;
  CoupledFlow* flow = nullptr;
};

CoupledScene make_scene(bool with_flow = true) {
  dem::DemParameters q;
  q.domain.length_m = kLength;
  q.domain.width_m = kWidth;
  CoupledScene s;
  s.dem = std::make_unique<dem::DemSystem>(q);
  dem::PlacementRequest r;
  r.count = 20;
  r.radius_m = 0.5e-6;
  for (const Vec2& c : dem::place_primaries_at_random(q.domain, r)) s.dem->add_primary(c.x(), c.y(), 0.5e-6, 1200, 0, 0);
  if (!with_flow) return s;  // the DEM's own (quiescent) fluid
  flow::Grid grid{8, 4, kLength, kWidth};
  flow::PorousFlowSolver solver(grid, {607, 2.4e-4}, flow::Boundaries{});
  solver.set_bulk_velocity(0.5);
  auto flow = std::make_unique<CoupledFlow>(std::move(solver), CellGrid{8, 4, kLength, kWidth}, CoupledFlowParameters{});
  s.flow = flow.get();
  s.flow->start(s.dem->primaries());
  s.dem->set_fluid(std::move(flow));
  return s;
}

TEST(SceneStepper, StopsMoveToTheEndOfTheFluidStepTheyFallIn) {
  CoupledScene s = make_scene();
  const SceneStepper stepper(*s.dem, s.flow, kDtF, 9.5e-7);
  EXPECT_DOUBLE_EQ(stepper.stop_time_for(2.5e-7), 3e-7);
  EXPECT_DOUBLE_EQ(stepper.stop_time_for(3e-7), 3e-7);             // on a boundary: stays
  EXPECT_DOUBLE_EQ(stepper.stop_time_for(3e-7 * (1 + 1e-14)), 3e-7);  // round-off above it: stays
  EXPECT_DOUBLE_EQ(stepper.stop_time_for(3.0001e-7), 4e-7);
  EXPECT_DOUBLE_EQ(stepper.stop_time_for(9.2e-7), 9.5e-7);  // the end time shortens the last step
  EXPECT_DOUBLE_EQ(stepper.stop_time_for(5e-6), 9.5e-7);
}

TEST(SceneStepper, BothClocksAdvanceTogetherInWholeFluidSteps) {
  CoupledScene s = make_scene();
  SceneStepper stepper(*s.dem, s.flow, kDtF, 9.5e-7);
  stepper.start();
  stepper.advance_to(2.5e-7);
  EXPECT_NEAR(stepper.time_s(), 3e-7, 1e-20);
  EXPECT_EQ(stepper.counters().steps, 3u);
  EXPECT_NEAR(s.flow->solver().time(), stepper.time_s(), 1e-20);
  stepper.advance_to(1e-6);  // beyond the end: 4e-7 ... 9e-7, then one step of 5e-8 s
  EXPECT_NEAR(stepper.time_s(), 9.5e-7, 1e-20);
  EXPECT_EQ(stepper.counters().steps, 10u);
  EXPECT_NEAR(s.flow->solver().time(), 9.5e-7, 1e-20);
  stepper.advance_to(1e-6);  // at the end: nothing more
  EXPECT_EQ(stepper.counters().steps, 10u);
}

TEST(SceneStepper, WithoutAFlowItIsTheDemClockAlone) {
  CoupledScene s = make_scene(false);
  SceneStepper stepper(*s.dem, nullptr, 0, 1e-6);
  stepper.start();
  EXPECT_DOUBLE_EQ(stepper.stop_time_for(2.5e-7), 2.5e-7);
  stepper.advance_to(2.5e-7);
  EXPECT_NEAR(stepper.time_s(), 2.5e-7, 1e-20);
  EXPECT_EQ(stepper.counters().steps, 0u);
}

TEST(SceneStepper, ACoupledSceneNeedsAPositiveFluidStep) {
  CoupledScene s = make_scene();
  EXPECT_THROW({ const SceneStepper stepper(*s.dem, s.flow, 0, 1e-6); }, InputError);
}

}  // namespace
}  // namespace afloc::coupling
