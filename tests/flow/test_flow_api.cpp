// The C API and the C++ wrapper: error codes and messages, handles, layout (unit tests).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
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

// pf_set_options: an invalid set is refused naming the option and changes nothing; a valid one keeps
// the fields and the time history (the next step from the same state gives the same answer as a solver
// created with those options).
TEST(FlowApi, SetOptionsIsCheckedAndKeepsTheState) {
  pf_options o = default_options();
  PorousFlowSolver a(Grid{24, 8, 3.6e-4, 1.2e-4}, Fluid{607, 2.4e-4}, Boundaries{}, o);
  a.set_bulk_velocity(0.75);
  ASSERT_TRUE(a.solve_steady().converged);
  ASSERT_GE(a.step(1e-7).code, 0);
  const std::vector<Real> state = a.save_state();
  pf_options bad = o;
  bad.mass_tolerance_step = 2;
  try {
    a.set_options(bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mass_tolerance_step"), std::string::npos) << e.what();
  }
  bad = o;
  bad.time_dominance = 0;
  EXPECT_THROW(a.set_options(bad), InputError);
  EXPECT_EQ(a.save_state(), state);  // nothing changed
  pf_options other = o;
  other.mass_tolerance_step = 1e-4;
  other.time_dominance = 0.25;
  a.set_options(other);
  EXPECT_EQ(a.save_state(), state);  // fields and history kept
  PorousFlowSolver b(Grid{24, 8, 3.6e-4, 1.2e-4}, Fluid{607, 2.4e-4}, Boundaries{}, other);
  b.set_bulk_velocity(0.75);
  b.load_state(state);
  ASSERT_GE(a.step(1e-7).code, 0);
  ASSERT_GE(b.step(1e-7).code, 0);
  EXPECT_EQ(a.save_state(), b.save_state());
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

// Read-only views: a const solver gives the same data through pf_get_field_view as the writable
// view, and its state can be saved (the coupled sampler and checkpoint writer need no const_cast).
TEST(FlowApi, ConstViewsAndConstSave) {
  PorousFlowSolver s(Grid{12, 6, 1e-4, 5e-5}, Fluid{607, 2.4e-4}, Boundaries{});
  s.set_pressure_gradient(100.0);
  ASSERT_TRUE(s.step(1e-7).converged);
  const PorousFlowSolver& cs = s;
  for (const Field f : {Field::U, Field::V, Field::P, Field::Eps, Field::SourceX, Field::SourceY}) {
    const ConstFieldMap view = cs.field(f);
    FieldMap writable = s.field(f);
    EXPECT_EQ(view.data(), writable.data());
    EXPECT_EQ(view.rows(), writable.rows());
    EXPECT_EQ(view.cols(), writable.cols());
  }
  const std::vector<Real> a = cs.save_state();
  const std::vector<Real> b = s.save_state();
  EXPECT_EQ(a, b);
  const double* data = nullptr;
  int n1 = 0, n2 = 0;
  EXPECT_EQ(pf_get_field_view(s.handle(), 99, &data, &n1, &n2), PF_ERR_ARGUMENT);
  EXPECT_NE(last_error(s.handle()).find("pf_get_field_view"), std::string::npos);
  EXPECT_EQ(pf_get_field_view(nullptr, PF_FIELD_U, &data, &n1, &n2), PF_ERR_STATE);
}

// A pressure correction that does not converge in max_linear PCG iterations is an error, not
// ignored: PF_ERR_LINEAR with its message, fields restored, NumericalFailure in C++.
TEST(FlowApi, LinearSolverFailureIsReported) {
  pf_options o = default_options();
  o.max_linear = 1;
  PorousFlowSolver s(Grid{24, 8, 3.6e-4, 1.2e-4}, Fluid{607, 2.4e-4}, Boundaries{}, o);
  std::vector<Real> eps(24 * 8, 1.0);
  for (int j = 0; j < 4; ++j)
    for (int i = 8; i < 14; ++i) eps[i + 24 * j] = 0.5;
  s.set_porosity(eps.data(), 24 * 8);
  s.set_bulk_velocity(0.1);
  const Eigen::ArrayXXd u0 = s.field(Field::U);
  EXPECT_EQ(pf_step(s.handle(), 1e-6), PF_ERR_LINEAR);
  EXPECT_NE(last_error(s.handle()).find("max_linear"), std::string::npos);
  EXPECT_TRUE((s.field(Field::U) == u0).all());
  EXPECT_THROW(s.step(1e-6), NumericalFailure);
}

#if !defined(__SANITIZE_ADDRESS__)
namespace {
// Runs pf_create(nx, 3) in a child process whose address space is limited to its current size plus
// 64 MB, so that allocations of more than that fail at once (nothing is touched; the limit also keeps
// a mistake from exhausting the machine). Returns the child's verdict: 0 when pf_create returned
// PF_ERR_ALLOC with `expected` in its message, 1 otherwise, 2 if the limit could not be set.
int create_under_memory_limit(int nx, const std::string& expected) {
  const pid_t pid = fork();
  if (pid == 0) {
    long pages = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
      std::fclose(f);
    }
    if (pages <= 0) _exit(2);
    const rlim_t limit = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (64u << 20);
    const rlimit rl{limit, limit};
    if (setrlimit(RLIMIT_AS, &rl) != 0) _exit(2);
    pf_options o;
    pf_default_options(&o);
    const int bc[4] = {PF_BC_PERIODIC, PF_BC_PERIODIC, PF_BC_WALL, PF_BC_SYMMETRY};
    pf_solver* h = nullptr;
    const int code = pf_create(&h, nx, 3, 1.0, 1.0, 1.0, 1.0, bc, &o);
    const bool ok = code == PF_ERR_ALLOC && h != nullptr && last_error(h).find(expected) != std::string::npos;
    pf_destroy(&h);
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 3;
}
}  // namespace

// Out of memory is a code, never an abort of the host: with the address space limited, the grid
// coordinates (2e7 cells: 160 MB per array) or the fields (1e6 x 3 cells: 40 MB per array, 25 arrays)
// cannot be allocated, and pf_create returns PF_ERR_ALLOC naming what failed.
TEST(FlowApi, OutOfMemoryIsACode) {
  EXPECT_EQ(create_under_memory_limit(20'000'000, "grid coordinates"), 0);
  EXPECT_EQ(create_under_memory_limit(1'000'000, "fields and work arrays"), 0);
}
#endif

// The checkpoint holds everything the step depends on, the predictor's level n-1 pressure and the
// reused contraction rate included: a solver re-created and loaded at step 5 continues bit for bit.
TEST(FlowApi, RestartContinuesBitForBit) {
  const int nx = 24, ny = 6;
  const Real lx = 1.2e-4, w = 3e-5, dt = 1e-7;
  auto make = [&] {
    auto s = std::make_unique<PorousFlowSolver>(Grid{nx, ny, lx, w}, Fluid{607, 2.4e-4}, Boundaries{});
    s->set_bulk_velocity(0.75);
    return s;
  };
  std::vector<Real> eps(nx * ny);
  auto fill = [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Real x = (i + 0.5) * lx / nx - 6e-5 - 0.75 * dt * k, y = (j + 0.5) * w / ny - 1.5e-5;
        eps[i + nx * j] = 0.99 - 0.59 * std::exp(-(x * x + y * y) / (1e-5 * 1e-5));
      }
  };
  auto a = make();
  std::vector<Real> saved;
  for (int k = 1; k <= 30; ++k) {
    fill(k);
    a->set_porosity(eps.data(), nx * ny);
    a->step(dt);
    if (k == 5) saved = a->save_state();
  }
  auto b = make();
  b->load_state(saved);
  for (int k = 6; k <= 30; ++k) {
    fill(k);
    b->set_porosity(eps.data(), nx * ny);
    b->step(dt);
  }
  EXPECT_TRUE((a->field(Field::U) == b->field(Field::U)).all());
  EXPECT_TRUE((a->field(Field::V) == b->field(Field::V)).all());
  EXPECT_TRUE((a->field(Field::P) == b->field(Field::P)).all());
}

// pf_set_momentum_exchange: a negative, non-finite or mis-sized coefficient is refused and changes
// nothing; a value written in place is checked at the next step.
TEST(FlowApi, MomentumExchangeIsChecked) {
  PorousFlowSolver s(Grid{8, 6, 1e-4, 1e-4}, Fluid{607, 2.4e-4}, Boundaries{});
  const int nkx = 9 * 8, nky = 10 * 7;
  std::vector<Real> kx(nkx, 1e6), ky(nky, 1e6);
  s.set_momentum_exchange(kx.data(), nkx, ky.data(), nky);
  EXPECT_EQ(s.field(Field::ExchangeX)(4, 3), 1e6);
  std::vector<Real> bad = kx;
  bad[9 * 3 + 4] = -1;
  EXPECT_THROW(s.set_momentum_exchange(bad.data(), nkx, ky.data(), nky), InputError);
  bad[9 * 3 + 4] = std::numeric_limits<Real>::quiet_NaN();
  EXPECT_THROW(s.set_momentum_exchange(bad.data(), nkx, ky.data(), nky), InputError);
  EXPECT_THROW(s.set_momentum_exchange(kx.data(), nkx - 1, ky.data(), nky), InputError);
  EXPECT_EQ(s.field(Field::ExchangeX)(4, 3), 1e6);  // nothing changed
  s.field(Field::ExchangeY)(3, 2) = -5;
  try {
    s.step(1e-7);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("momentum-exchange"), std::string::npos);
  }
  const auto [x, y] = s.coordinates(Field::ExchangeX);  // the u-face locations
  EXPECT_EQ(x.size(), 9);
  EXPECT_EQ(y.size(), 8);
}

// The exchange is implicit: a uniform fluid in a box without walls (periodic x, symmetry planes in
// y, no drive) with f = k (U - u) takes, per implicit Euler step, the closed form
//   u^{n+1} = (rho u^n / dt + k U) / (rho / dt + k),
// stable and monotone for any k dt / rho (here 0.5 and 50: the explicit form overshoots at 50), to
// the outer tolerance 1e-8 U (an error in the coefficient's placement would show at order 1).
TEST(FlowApi, MomentumExchangeRelaxesTheUniformFlowImplicitly) {
  const Real rho = 607, dt = 1e-7, target = 0.3;
  for (const Real ratio : {0.5, 50.0}) {
    const Real k = ratio * rho / dt;  // N s/m4
    pf_options o = default_options();
    o.step_tolerance = 0;  // the absolute outer tolerance only (the step-relative stop allows 1e-3 of the change)
    PorousFlowSolver s(Grid{8, 6, 1e-4, 6e-5}, Fluid{rho, 2.4e-4},
                       Boundaries{Boundary::Periodic, Boundary::Periodic, Boundary::Symmetry, Boundary::Symmetry}, o);
    s.set_pressure_gradient(0);
    auto kx = s.field(Field::ExchangeX);
    auto sx = s.field(Field::SourceX);
    kx.setConstant(k);
    sx.setConstant(k * target);
    Real expected = 0;
    for (int n = 0; n < 5; ++n) {
      s.step(dt);
      expected = (rho * expected / dt + k * target) / (rho / dt + k);
      const auto u = s.field(Field::U);
      for (int j = 1; j <= 6; ++j) {
        // to the solver's outer tolerance, 1e-8 of the speed (measured: 2e-11 m/s)
        for (int i = 1; i <= 8; ++i) EXPECT_NEAR(u(i, j), expected, 1e-8 * target) << ratio << " " << n;
      }
      EXPECT_LE(expected, target);
    }
    // no cross flow, to the continuity tolerance of the pressure correction (1e-8 U)
    EXPECT_NEAR(s.field(Field::V).abs().maxCoeff(), 0, 1e-8 * target);
  }
}

// pf_set_threads: the momentum assembly on two threads gives the same fields bit for bit (every
// face's coefficients are its own; the residual is a maximum). The grid is above the assembly's
// threading threshold (1024 faces), with a moving porosity blob so that every term is active.
TEST(FlowApi, ThreadsGiveTheSameFieldsBitForBit) {
  const int nx = 72, ny = 24;
  const Real lx = 3.6e-4, w = 1.2e-4, dt = 1e-7;
  auto run = [&](int threads) {
    auto s = std::make_unique<PorousFlowSolver>(Grid{nx, ny, lx, w}, Fluid{607, 2.4e-4}, Boundaries{});
    s->set_bulk_velocity(0.75);
    s->set_threads(threads);
    std::vector<Real> eps(nx * ny);
    for (int k = 1; k <= 12; ++k) {
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const Real x = (i + 0.5) * lx / nx - 1.8e-4 - 0.75 * dt * k, y = (j + 0.5) * w / ny - 4e-5;
          eps[i + nx * j] = 0.99 - 0.59 * std::exp(-(x * x + y * y) / (2e-5 * 2e-5));
        }
      s->set_porosity(eps.data(), nx * ny);
      s->step(dt);
    }
    return s;
  };
  const auto one = run(1);
  const auto two = run(2);
  EXPECT_TRUE((one->field(Field::U) == two->field(Field::U)).all());
  EXPECT_TRUE((one->field(Field::V) == two->field(Field::V)).all());
  EXPECT_TRUE((one->field(Field::P) == two->field(Field::P)).all());
  EXPECT_GT(one->field(Field::V).abs().maxCoeff(), 0.0);  // the blob drives a transverse flow
  EXPECT_EQ(pf_set_threads(one->handle(), 0), PF_ERR_ARGUMENT);
  EXPECT_NE(last_error(one->handle()).find("thread"), std::string::npos);
}
