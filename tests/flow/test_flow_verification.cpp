// Verification of the porous-flow library through the C API (C++ wrapper): closed forms, observed
// orders, conservation. Physical scene: the paper's oil and half channel (Table 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "flow/porous_flow_solver.hpp"
#include "flow/verify_flow.hpp"

using namespace afloc;
using namespace afloc::flow;

namespace {
constexpr Real kRho = 607.0, kMu = 2.4e-4, kW = 1.2e-4;

// Observed orders log2(e_k / e_{k+1}) over a sequence of halved grids.
std::vector<Real> orders(const std::vector<Real>& e) {
  std::vector<Real> p;
  for (std::size_t k = 1; k < e.size(); ++k) p.push_back(std::log2(e[k - 1] / e[k]));
  return p;
}
}  // namespace

// Plane Poiseuille flow, periodic x, both layouts: observed order within 0.25 of 2 over 3 grids.
TEST(PoiseuilleFlow, SecondOrderWallSymmetryAndWallWall) {
  for (const auto layout : {PoiseuilleLayout::WallSymmetry, PoiseuilleLayout::WallWall}) {
    std::vector<Real> e;
    for (const int ny : {12, 24, 48}) {
      const PoiseuilleResult r = solve_poiseuille(ny, layout);
      ASSERT_TRUE(r.converged);
      e.push_back(r.l2_error_rel);
    }
    for (const Real p : orders(e)) EXPECT_NEAR(p, 2.0, 0.25);
  }
}

// The wall-symmetry half channel equals the lower half of the wall-wall channel of twice the width:
// the discrete equations are the same by mirror symmetry, so the difference is the solver tolerance.
TEST(PoiseuilleFlow, HalfChannelEqualsWallWallHalf) {
  pf_options o = default_options();
  o.relax_u = 0.99;
  o.tolerance = 1e-11;
  o.max_outer_steady = 20000;
  const int ny = 16;
  const Real dy = kW / ny;
  PorousFlowSolver half(Grid{4, ny, 4 * dy, kW}, Fluid{kRho, kMu}, Boundaries{}, o);
  Boundaries ww;
  ww.y_high = Boundary::Wall;
  PorousFlowSolver full(Grid{4, 2 * ny, 4 * dy, 2 * kW}, Fluid{kRho, kMu}, ww, o);
  half.set_bulk_velocity(0.75);
  full.set_bulk_velocity(0.75);
  ASSERT_TRUE(half.solve_steady().converged);
  ASSERT_TRUE(full.solve_steady().converged);
  const FieldMap uh = half.field(Field::U), uf = full.field(Field::U);
  for (int j = 1; j <= ny; ++j) {
    EXPECT_NEAR(uh(2, j), uf(2, j), 1e-8 * 0.75) << "row " << j;         // 1e3 x the outer tolerance
    EXPECT_NEAR(uf(2, j), uf(2, 2 * ny + 1 - j), 1e-8 * 0.75) << "row " << j;  // mirror of the full channel
  }
  EXPECT_NEAR(half.pressure_gradient() / full.pressure_gradient(), 1.0, 1e-8);
}

// Body-force balance: gravity g drives exactly as a gradient G = rho g, and in the steady state
// the wall shear stress balances the body force of the half channel: tau_w = G W (discretely exact).
TEST(PoiseuilleFlow, BodyForceBalance) {
  pf_options o = default_options();
  o.relax_u = 0.99;
  o.tolerance = 1e-11;
  o.max_outer_steady = 20000;
  const int ny = 24;
  const Real dy = kW / ny, G = 3 * kMu * 0.75 / (kW * kW);
  PorousFlowSolver byg(Grid{4, ny, 4 * dy, kW}, Fluid{kRho, kMu}, Boundaries{}, o);
  PorousFlowSolver bygrad(Grid{4, ny, 4 * dy, kW}, Fluid{kRho, kMu}, Boundaries{}, o);
  byg.set_gravity(G / kRho, 0.0);
  bygrad.set_pressure_gradient(G, 1);
  ASSERT_TRUE(byg.solve_steady().converged);
  ASSERT_TRUE(bygrad.solve_steady().converged);
  const FieldMap ug = byg.field(Field::U), up = bygrad.field(Field::U);
  for (int j = 1; j <= ny; ++j) EXPECT_NEAR(ug(2, j), up(2, j), 1e-8 * 0.75);
  const Real tau_w = kMu * up(2, 1) / (dy / 2);  // wall stress of the ghost-cell wall condition
  EXPECT_NEAR(tau_w / (G * kW), 1.0, 1e-7);       // iteration error of a 1e-11 residual on 24 cells
}

// Start-up flow from rest under a fixed gradient (wall-symmetry) against the series solution
// u = G/(2 mu) [W^2 - s^2 - sum 32 W^2 (-1)^n/((2n+1)^3 pi^3) cos(l_n s) exp(-nu l_n^2 t)],
// l_n = (2n+1) pi/(2W). BDF2 with dt proportional to h: the error falls at second order.
TEST(StartupFlow, SeriesSolutionSecondOrder) {
  const Real G = 3 * kMu * 0.75 / (kW * kW), nu = kMu / kRho, t_end = 0.1 * kW * kW / nu;
  std::vector<Real> e;
  for (const int ny : {12, 24, 48}) {
    pf_options o = default_options();
    o.time_scheme = PF_TIME_BDF2;
    o.relax_u = 1.0;
    o.tolerance = 1e-10;
    o.max_outer = 500;
    const Real dy = kW / ny;
    PorousFlowSolver s(Grid{4, ny, 4 * dy, kW}, Fluid{kRho, kMu}, Boundaries{}, o);
    s.set_pressure_gradient(G, 1);
    const int steps = ny;  // dt = t_end / ny, proportional to h
    for (int k = 0; k < steps; ++k) {
      const StepReport r = s.step(t_end / steps);
      ASSERT_TRUE(r.converged) << r.warning;
    }
    const FieldMap u = s.field(Field::U);
    const auto [xu, yu] = s.coordinates(Field::U);
    Real sum = 0;
    for (int j = 1; j <= ny; ++j) {
      const Real sd = kW - yu(j);
      Real series = 0;
      for (int n = 0; n < 200; ++n) {
        const Real l = (2 * n + 1) * std::numbers::pi / (2 * kW);
        series += 32 * kW * kW * (n % 2 ? -1.0 : 1.0) / std::pow((2 * n + 1) * std::numbers::pi, 3) *
                  std::cos(l * sd) * std::exp(-nu * l * l * t_end);
      }
      const Real exact = G / (2 * kMu) * (kW * kW - sd * sd - series);
      sum += (u(2, j) - exact) * (u(2, j) - exact);
    }
    e.push_back(std::sqrt(sum / ny) / 0.75);
  }
  for (const Real p : orders(e)) EXPECT_NEAR(p, 2.0, 0.25);
}

// Mass conservation (Eq 1) with a non-uniform porosity that moves each step: a floc-like dip
// (eps down to 0.4) advected along the periodic channel, its solid area held constant. The test
// recomputes the discrete continuity residual from the fields itself.
TEST(MassConservation, MovingPorosityField) {
  const int nx = 48, ny = 16;
  const Real lx = 3 * kW, dt = 1e-6, h = kW / ny;
  pf_options o = default_options();
  o.tolerance = 1e-8;
  PorousFlowSolver s(Grid{nx, ny, lx, kW}, Fluid{kRho, kMu}, Boundaries{}, o);
  s.set_bulk_velocity(0.75);
  std::vector<Real> eps(nx * ny), eps_old;
  Real solid0 = 0;
  auto make_eps = [&](Real t) {
    Real solid = 0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        Real dx = (i + 0.5) * lx / nx - (0.3 * lx + 5.0 * t);
        dx -= lx * std::round(dx / lx);
        const Real dyc = (j + 0.5) * h - 0.5 * kW;
        eps[i + nx * j] = std::exp(-(dx * dx + dyc * dyc) / (2e-5 * 2e-5));
        solid += eps[i + nx * j];
      }
    if (solid0 == 0) solid0 = solid;
    const Real scale = 0.6 * solid0 / solid;  // constant total solid area (closed domain); eps >= 0.4
    for (Real& e : eps) e = 1 - scale * e;
  };
  make_eps(0);
  s.set_porosity(eps.data(), nx * ny);
  ASSERT_GE(s.step(dt).code, 0);
  for (int k = 1; k <= 10; ++k) {
    eps_old = eps;
    make_eps(k * dt);
    s.set_porosity(eps.data(), nx * ny);
    const StepReport r = s.step(dt);
    ASSERT_EQ(r.code, PF_OK) << r.warning;
    const FieldMap u = s.field(Field::U), v = s.field(Field::V), e = s.field(Field::Eps);
    Real worst = 0, umax = u.abs().maxCoeff();
    for (int j = 1; j <= ny; ++j)
      for (int i = 1; i <= nx; ++i) {
        const auto ef = [&](int a, int b, int c, int d) { return 0.5 * (e(a, b) + e(c, d)); };
        const Real div = kRho * ((ef(i, j, i + 1, j) * u(i, j) - ef(i - 1, j, i, j) * u(i - 1, j)) * h +
                                 (ef(i, j, i, j + 1) * v(i, j) - ef(i, j - 1, i, j) * v(i, j - 1)) * h);
        const Real rate = kRho * h * h * (eps[(i - 1) + nx * (j - 1)] - eps_old[(i - 1) + nx * (j - 1)]) / dt;
        worst = std::max(worst, std::abs(div + rate));
      }
    EXPECT_LE(worst / (kRho * umax * h), o.tolerance) << "step " << k;  // the solver's tolerance
    EXPECT_NEAR(s.bulk_velocity(), 0.75, 1e-6);  // held by the adjusted gradient
  }
}

// The step-relative mass criterion (mass_tolerance_step): on the moving dip of MovingPorosityField the
// discrete continuity residual, recomputed here as a face velocity max|imbalance| / (rho h), is within
// max(tolerance x U_ref, mass_tolerance_step x max|u^(n+1) - u^n|) at every step, and the criterion saves
// outer iterations against the absolute tolerance alone.
TEST(MassConservation, StepRelativeMassTolerance) {
  const int nx = 48, ny = 16;
  const Real lx = 3 * kW, dt = 1e-6, h = kW / ny;
  auto run = [&](Real mass_tolerance_step, bool check) {
    pf_options o = default_options();
    o.tolerance = 1e-8;
    o.mass_tolerance_step = mass_tolerance_step;
    PorousFlowSolver s(Grid{nx, ny, lx, kW}, Fluid{kRho, kMu}, Boundaries{}, o);
    s.set_bulk_velocity(0.75);
    std::vector<Real> eps(nx * ny), eps_old;
    Real solid0 = 0;
    auto make_eps = [&](Real t) {
      Real solid = 0;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          Real dx = (i + 0.5) * lx / nx - (0.3 * lx + 5.0 * t);
          dx -= lx * std::round(dx / lx);
          const Real dyc = (j + 0.5) * h - 0.5 * kW;
          eps[i + nx * j] = std::exp(-(dx * dx + dyc * dyc) / (2e-5 * 2e-5));
          solid += eps[i + nx * j];
        }
      if (solid0 == 0) solid0 = solid;
      const Real scale = 0.6 * solid0 / solid;
      for (Real& e : eps) e = 1 - scale * e;
    };
    make_eps(0);
    s.set_porosity(eps.data(), nx * ny);
    EXPECT_GE(s.step(dt).code, 0);
    int outer = 0;
    for (int k = 1; k <= 10; ++k) {
      eps_old = eps;
      make_eps(k * dt);
      s.set_porosity(eps.data(), nx * ny);
      const Eigen::ArrayXXd u0 = s.field(Field::U), v0 = s.field(Field::V);
      const StepReport r = s.step(dt);
      EXPECT_EQ(r.code, PF_OK) << r.warning;
      outer += r.outer_iterations;
      if (!check) continue;
      const FieldMap u = s.field(Field::U), v = s.field(Field::V), e = s.field(Field::Eps);
      const Real change = std::max((u - u0).abs().maxCoeff(), (v - v0).abs().maxCoeff());
      const Real uref = std::max({u.abs().maxCoeff(), v.abs().maxCoeff(), Real(0.75)});
      Real worst = 0;
      for (int j = 1; j <= ny; ++j)
        for (int i = 1; i <= nx; ++i) {
          const auto ef = [&](int a, int b, int c, int d) { return 0.5 * (e(a, b) + e(c, d)); };
          const Real div = kRho * ((ef(i, j, i + 1, j) * u(i, j) - ef(i - 1, j, i, j) * u(i - 1, j)) * h +
                                   (ef(i, j, i, j + 1) * v(i, j) - ef(i, j - 1, i, j) * v(i, j - 1)) * h);
          const Real rate = kRho * h * h * (eps[(i - 1) + nx * (j - 1)] - eps_old[(i - 1) + nx * (j - 1)]) / dt;
          worst = std::max(worst, std::abs(div + rate));
        }
      EXPECT_LE(worst / (kRho * h), (1 + 1e-9) * std::max(o.tolerance * uref, mass_tolerance_step * change))
          << "step " << k;
      EXPECT_GT(worst / (kRho * h), o.tolerance * uref) << "step " << k << ": the relative bound did not bind";
    }
    return outer;
  };
  const int relative = run(1e-4, true), absolute = run(0, false);
  EXPECT_LT(relative, absolute);
}

// A steady solution is independent of the time step: stepping to steady state with two different
// dt gives the steady solve's answer, on a 2D flow through a porous block (eps = 0.5).
TEST(SteadyState, IndependentOfTimeStep) {
  const int nx = 24, ny = 8;
  const Real lx = 3 * kW;
  std::vector<Real> eps(nx * ny, 1.0);
  for (int j = 0; j < 4; ++j)
    for (int i = 8; i < 14; ++i) eps[i + nx * j] = 0.5;
  auto run = [&](Real dt) {
    pf_options o = default_options();
    o.relax_u = 0.95;
    o.tolerance = 1e-10;
    o.max_outer_steady = 50000;
    o.max_outer = 1000;
    auto s = std::make_unique<PorousFlowSolver>(Grid{nx, ny, lx, kW}, Fluid{kRho, kMu}, Boundaries{}, o);
    s->set_porosity(eps.data(), nx * ny);
    s->set_bulk_velocity(0.1);
    if (dt > 0) {
      Eigen::ArrayXXd prev = s->field(Field::U);
      for (int k = 0; k < 2000; ++k) {
        EXPECT_TRUE(s->step(dt).converged);
        Eigen::ArrayXXd now = s->field(Field::U);
        if ((now - prev).abs().maxCoeff() < 1e-13) break;
        prev = now;
      }
    } else {
      EXPECT_TRUE(s->solve_steady().converged);
    }
    return std::make_pair(Eigen::ArrayXXd(s->field(Field::U)), s->pressure_gradient());
  };
  const auto steady = run(0);
  const auto a = run(2e-3);
  const auto b = run(5e-3);
  const Real scale = steady.first.abs().maxCoeff();
  EXPECT_LE((a.first - steady.first).abs().maxCoeff() / scale, 1e-7);  // 1e3 x tolerance: iteration error
  EXPECT_LE((b.first - steady.first).abs().maxCoeff() / scale, 1e-7);
  EXPECT_NEAR(a.second / steady.second, 1.0, 1e-7);
  EXPECT_NEAR(b.second / steady.second, 1.0, 1e-7);
}

namespace {
// The benchmark's scene on 48 x 8 cells of 5 um (bench/flow/bench_flow_step.cpp): periodic channel,
// wall and symmetry plane, bulk 0.75 m/s, dt = 1e-7 s, porosity 0.99 with a dip to 0.4 that moves with
// the flow, from the steady solution. Runs `steps` steps with options o; returns u after them and,
// per step, max |u^{n+1} - u^n| and the outer iterations.
struct MovingDipRun {
  Eigen::ArrayXXd u;
  std::vector<Real> change;
  std::vector<int> outer;
};
MovingDipRun run_moving_dip(const pf_options& o, int steps) {
  const int nx = 48, ny = 8;
  const Real lx = 2.4e-4, w = 4e-5, dt = 1e-7;
  PorousFlowSolver s(Grid{nx, ny, lx, w}, Fluid{kRho, kMu}, Boundaries{}, o);
  s.set_bulk_velocity(0.75);
  std::vector<Real> eps(nx * ny);
  auto fill = [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Real x = (i + 0.5) * lx / nx - 1.2e-4 - 0.75 * dt * k, y = (j + 0.5) * w / ny - 2e-5;
        eps[i + nx * j] = 0.99 - 0.59 * std::exp(-(x * x + y * y) / (1e-5 * 1e-5));
      }
  };
  fill(0);
  s.set_porosity(eps.data(), nx * ny);
  EXPECT_TRUE(s.solve_steady().converged);
  MovingDipRun r;
  Eigen::ArrayXXd prev = s.field(Field::U);
  for (int k = 1; k <= steps; ++k) {
    fill(k);
    s.set_porosity(eps.data(), nx * ny);
    const StepReport rep = s.step(dt);
    EXPECT_EQ(rep.code, PF_OK) << rep.warning;
    EXPECT_LE(rep.residual_mass, o.tolerance) << "step " << k;  // mass conserved to tolerance every step
    const Eigen::ArrayXXd now = s.field(Field::U);
    r.change.push_back((now - prev).abs().maxCoeff());
    r.outer.push_back(rep.outer_iterations);
    prev = now;
  }
  r.u = prev;
  return r;
}
}  // namespace

// The one-iteration steps of the defaults (predictor, rate reuse, lines along y only) follow the same
// discrete solution as the landed iteration (no predictor, two outer iterations at least, full sweeps)
// and as a reference iterated to 1e-13: each step's iteration error is below step_tolerance times the
// step's change, and the time stepping does not amplify it, so after N steps the difference from the
// reference is at most step_tolerance x sum of the changes. The defaults take at most 1.2 outer
// iterations per step on average (the point of them), the landed options 2.
TEST(TransientStep, FastDefaultsFollowTheConvergedSolution) {
  const int steps = 60;
  pf_options fast = default_options();
  pf_options landed = default_options();
  landed.predictor = 0;
  landed.momentum_sweeps_step = 0;
  landed.rate_reuse_steps = 0;
  pf_options ref = landed;
  ref.tolerance = 1e-13;
  ref.step_tolerance = 0;  // absolute residuals only
  ref.linear_tolerance = 1e-8;
  ref.max_outer = 200;
  const MovingDipRun a = run_moving_dip(fast, steps), b = run_moving_dip(landed, steps), c = run_moving_dip(ref, steps);
  Real total_change = 0;
  for (const Real d : c.change) total_change += d;
  ASSERT_GT(total_change, 0);
  const Real bound = fast.step_tolerance * total_change;
  EXPECT_LE((a.u - c.u).abs().maxCoeff(), bound);
  EXPECT_LE((b.u - c.u).abs().maxCoeff(), bound);
  double outer_fast = 0, outer_landed = 0;
  for (int k = 0; k < steps; ++k) {
    outer_fast += a.outer[k];
    outer_landed += b.outer[k];
  }
  EXPECT_LE(outer_fast / steps, 1.2);
  EXPECT_GE(outer_landed / steps, 2.0);
}

// A steady solution is a fixed point of the transient step: from the steady Poiseuille channel and
// from the steady flow through a porous block (eps = 0.5), 40 steps of the paper's dt with the
// default options (predictor and one-iteration acceptance) leave u and the driving gradient unchanged
// to 1e3 x the outer tolerance (the iteration error of a 1e-10 residual, as in IndependentOfTimeStep).
TEST(SteadyState, TransientStepsKeepTheSteadySolution) {
  const int nx = 24, ny = 8;
  const Real lx = 3 * kW;
  for (const bool block : {false, true}) {
    std::vector<Real> eps(nx * ny, 1.0);
    if (block)
      for (int j = 0; j < 4; ++j)
        for (int i = 8; i < 14; ++i) eps[i + nx * j] = 0.5;
    pf_options o = default_options();
    o.relax_u = 0.95;
    o.tolerance = 1e-10;
    o.max_outer_steady = 50000;
    PorousFlowSolver s(Grid{nx, ny, lx, kW}, Fluid{kRho, kMu}, Boundaries{}, o);
    s.set_porosity(eps.data(), nx * ny);
    s.set_bulk_velocity(0.75);
    ASSERT_TRUE(s.solve_steady().converged);
    const Eigen::ArrayXXd u0 = s.field(Field::U);
    const Real g0 = s.pressure_gradient();
    for (int k = 0; k < 40; ++k) {
      s.set_porosity(eps.data(), nx * ny);
      ASSERT_EQ(s.step(1e-7).code, PF_OK);
    }
    const Real scale = u0.abs().maxCoeff();
    EXPECT_LE((s.field(Field::U) - u0).abs().maxCoeff() / scale, 1e3 * o.tolerance) << "block " << block;
    EXPECT_NEAR(s.pressure_gradient() / g0, 1.0, 1e3 * o.tolerance) << "block " << block;
  }
}

// Taylor-Green vortex on a doubly periodic square (no porosity, no drive): an exact solution of the
// Navier-Stokes equations in which convection is balanced by the pressure,
//   u = U0 sin(kx) cos(ky) f(t), v = -U0 cos(kx) sin(ky) f(t), f = exp(-2 nu k^2 t).
// It checks what the channel tests cannot, where u . grad u = 0: the convection terms with the van
// Leer correction, v's momentum cells along a periodic y (the assembly's periodic images in both
// directions), and the pressure-velocity coupling. Re = U0 L / nu = 25, to a quarter of the decay
// time, BDF2 with dt proportional to h (CFL 0.16; four times more steps change the errors by less
// than 25 %: the error is spatial). Observed L2 orders (16 -> 32 -> 64 cells a side): van Leer 1.96
// and 1.45, as a TVD limiter gives: it clips to first order in a band of a few cells at each
// extremum of sin, an error h over a measure h, so h^1.5 in L2 once the smooth part's h^2 is
// smaller; first-order upwind 0.85 and 0.94; van Leer's error on the finest grid is 1 % of upwind's.
TEST(TaylorGreenVortex, ConvectionConvergesWithTheVanLeerCorrection) {
  const Real L = 1e-3, U0 = 0.01, k = 2 * std::numbers::pi / L, nu = kMu / kRho;
  const Real t_end = 0.25 / (2 * nu * k * k);
  auto l2_error = [&](int n, int convection) {
    pf_options o = default_options();
    o.time_scheme = PF_TIME_BDF2;
    o.convection = convection;
    o.tolerance = 1e-10;
    o.step_tolerance = 0;    // every step converged to the absolute tolerance: the iteration error
    o.rate_reuse_steps = 0;  // stays far below the discretisation error being measured
    o.max_outer = 200;
    Boundaries bc;
    bc.y_low = bc.y_high = Boundary::Periodic;
    PorousFlowSolver s(Grid{n, n, L, L}, Fluid{kRho, kMu}, bc, o);
    FieldMap u = s.field(Field::U), v = s.field(Field::V), p = s.field(Field::P);
    const auto [xu, yu] = s.coordinates(Field::U);
    const auto [xv, yv] = s.coordinates(Field::V);
    const auto [xp, yp] = s.coordinates(Field::P);
    for (Eigen::Index j = 0; j < u.cols(); ++j)
      for (Eigen::Index i = 0; i < u.rows(); ++i) u(i, j) = U0 * std::sin(k * xu(i)) * std::cos(k * yu(j));
    for (Eigen::Index j = 0; j < v.cols(); ++j)
      for (Eigen::Index i = 0; i < v.rows(); ++i) v(i, j) = -U0 * std::cos(k * xv(i)) * std::sin(k * yv(j));
    for (Eigen::Index j = 0; j < p.cols(); ++j)
      for (Eigen::Index i = 0; i < p.rows(); ++i)
        p(i, j) = kRho * U0 * U0 / 4 * (std::cos(2 * k * xp(i)) + std::cos(2 * k * yp(j)));
    const int steps = n / 2;
    for (int m = 0; m < steps; ++m) {
      const StepReport r = s.step(t_end / steps);
      EXPECT_TRUE(r.converged) << r.warning;
    }
    const Real f = std::exp(-2 * nu * k * k * t_end);
    const FieldMap uu = s.field(Field::U), vv = s.field(Field::V);
    Real sum = 0;
    int count = 0;
    for (int j = 1; j <= n; ++j)
      for (int i = 1; i <= n; ++i) {
        const Real eu = uu(i, j) - U0 * f * std::sin(k * xu(i)) * std::cos(k * yu(j));
        const Real ev = vv(i, j) + U0 * f * std::cos(k * xv(i)) * std::sin(k * yv(j));
        sum += eu * eu + ev * ev;
        count += 2;
      }
    return std::sqrt(sum / count) / (U0 * f);
  };
  std::vector<Real> vanleer, upwind;
  for (const int n : {16, 32, 64}) {
    vanleer.push_back(l2_error(n, PF_CONV_VANLEER));
    upwind.push_back(l2_error(n, PF_CONV_UPWIND));
  }
  for (const Real q : orders(vanleer)) EXPECT_GT(q, 1.35) << "van Leer";
  for (const Real q : orders(upwind)) EXPECT_NEAR(q, 1.0, 0.25) << "upwind";
  EXPECT_LT(vanleer.back(), 0.05 * upwind.back());
  EXPECT_LT(vanleer.back(), 2e-4);
  std::cout << "Taylor-Green L2 errors: van Leer " << vanleer[0] << " " << vanleer[1] << " " << vanleer[2]
            << ", upwind " << upwind[0] << " " << upwind[1] << " " << upwind[2] << "\n";
}
