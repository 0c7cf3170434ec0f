// The C API and the C++ wrapper: error codes and messages, handles, layout (unit tests).
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "core/error.hpp"
#include "flow/porous_flow_solver.hpp"

using namespace afloc;
using namespace afloc::flow;

TEST(FlowApi, BadArgumentsGiveCodeAndMessage) {
  pf_options o;
  pf_default_options(&o);
  const int bc[4] = {PF_BC_PERIODIC, PF_BC_WALL, PF_BC_WALL, PF_BC_SYMMETRY};  // unpaired periodic
  pf_solver* h = nullptr;
  EXPECT_EQ(pf_create(&h, 8, 8, 1.0, 1.0, 1.0, 1.0, bc, &o), PF_ERR_ARGUMENT);
  ASSERT_NE(h, nullptr);
  EXPECT_NE(last_error(h).find("periodic"), std::string::npos);
  EXPECT_EQ(pf_step(h, 1e-3), PF_ERR_STATE);  // a failed handle refuses work
  EXPECT_EQ(pf_destroy(&h), PF_OK);
  EXPECT_EQ(h, nullptr);
  EXPECT_EQ(pf_step(nullptr, 1e-3), PF_ERR_STATE);
  EXPECT_THROW(PorousFlowSolver(Grid{2, 8, 1.0, 1.0}, Fluid{1.0, 1.0}, Boundaries{}), InputError);
  EXPECT_THROW(PorousFlowSolver(Grid{8, 8, 1.0, 1.0}, Fluid{-1.0, 1.0}, Boundaries{}), InputError);
}

TEST(FlowApi, InvalidInputsAreRefusedNotPropagated) {
  PorousFlowSolver s(Grid{8, 8, 1e-4, 1e-4}, Fluid{607, 2.4e-4}, Boundaries{});
  std::vector<Real> eps(64, 0.99);
  eps[10] = 1.5;
  EXPECT_THROW(s.set_porosity(eps.data(), 64), InputError);
  EXPECT_THROW(s.set_porosity(eps.data(), 63), InputError);
  EXPECT_THROW(s.step(-1.0), InputError);
  EXPECT_THROW(s.set_bulk_velocity(1.0, 2), InputError);  // y is not periodic here
  EXPECT_THROW(s.set_wall_speed(Side::YHigh, 1.0), InputError);  // a symmetry plane, not a wall
  // A NaN written in place into the source is caught before it can reach the fields.
  FieldMap fx = s.field(Field::SourceX);
  fx(3, 3) = std::numeric_limits<Real>::quiet_NaN();
  try {
    s.step(1e-7);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos);
  }
  EXPECT_TRUE(s.field(Field::U).allFinite());
}

TEST(FlowApi, LayoutAndCoordinates) {
  PorousFlowSolver s(Grid{6, 4, 6.0, 2.0}, Fluid{1, 1}, Boundaries{});
  EXPECT_EQ(s.field(Field::U).rows(), 7);
  EXPECT_EQ(s.field(Field::U).cols(), 6);
  EXPECT_EQ(s.field(Field::V).rows(), 8);
  EXPECT_EQ(s.field(Field::V).cols(), 5);
  EXPECT_EQ(s.field(Field::P).rows(), 8);
  const auto [xu, yu] = s.coordinates(Field::U);
  EXPECT_DOUBLE_EQ(xu(0), 0.0);
  EXPECT_DOUBLE_EQ(xu(6), 6.0);
  EXPECT_DOUBLE_EQ(yu(1), 0.25);  // first cell centre: dy / 2
  const auto [xv, yv] = s.coordinates(Field::V);
  EXPECT_DOUBLE_EQ(xv(1), 0.5);
  EXPECT_DOUBLE_EQ(yv(4), 2.0);
}

TEST(FlowApi, SeveralSolversAndMoves) {
  PorousFlowSolver a(Grid{8, 8, 1e-4, 1e-4}, Fluid{607, 2.4e-4}, Boundaries{});
  PorousFlowSolver b(Grid{12, 6, 1e-4, 1e-4}, Fluid{607, 2.4e-4}, Boundaries{});
  a.set_pressure_gradient(100.0);
  b.set_pressure_gradient(200.0);
  EXPECT_DOUBLE_EQ(a.pressure_gradient(), 100.0);
  EXPECT_DOUBLE_EQ(b.pressure_gradient(), 200.0);
  PorousFlowSolver c = std::move(a);
  EXPECT_EQ(a.handle(), nullptr);
  EXPECT_DOUBLE_EQ(c.pressure_gradient(), 100.0);
  EXPECT_EQ(c.nx(), 8);
}

// The divergence path: a finite but absurd body force (g = 1e30 m/s2 along the periodic channel) drives
// the velocity past the runaway limit (1e8 m/s) in the first outer iteration. The C API returns
// PF_ERR_DIVERGED with its message, the fields and the clock are those of the start of the step, and
// the solver stays usable; the C++ wrapper throws NumericalFailure.
TEST(FlowApi, DivergenceIsReportedAndFieldsRestored) {
  PorousFlowSolver s(Grid{12, 6, 1e-4, 5e-5}, Fluid{607, 2.4e-4}, Boundaries{});
  s.set_pressure_gradient(100.0);
  ASSERT_TRUE(s.step(1e-7).converged);
  const Eigen::ArrayXXd u0 = s.field(Field::U), p0 = s.field(Field::P);
  double t0 = 0;
  pf_get_time(s.handle(), &t0);
  s.set_gravity(1e30, 0.0);
  EXPECT_EQ(pf_step(s.handle(), 1e-3), PF_ERR_DIVERGED);
  EXPECT_NE(last_error(s.handle()).find("diverged"), std::string::npos);
  EXPECT_TRUE((s.field(Field::U) == u0).all());  // restored exactly, not approximately
  EXPECT_TRUE((s.field(Field::P) == p0).all());
  double t1 = -1;
  pf_get_time(s.handle(), &t1);
  EXPECT_EQ(t1, t0);
  EXPECT_THROW(s.step(1e-3), NumericalFailure);
  s.set_gravity(0.0, 0.0);
  EXPECT_TRUE(s.step(1e-7).converged);  // still usable after the refused step
  EXPECT_TRUE(s.field(Field::U).allFinite());
}
