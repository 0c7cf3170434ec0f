// Time per fluid step on the paper's scene: periodic x (7.2e-4 m), wall at y = 0, symmetry at
// y = W = 1.2e-4 m, oil (607 kg/m3, 2.4e-4 Pa s), bulk 0.75 m/s, dt = 1e-7 s, porosity 0.99 with a
// floc-like dip to 0.4 that moves each step (so d(eps)/dt of Eq 1 is exercised). Cells of 5 um:
// 144 x 24 (the chosen grid), plus 2.5 um (288 x 48) for the scaling. (Since 2026-12-15 the dip wraps
// round the periodic channel: before, after about 4400 steps it left the domain, the solid area fell and
// the steps returned PF_WARN_INCOMPATIBLE; the first 4400 steps are the same scene.)
//   BM_FluidStep/<nx>/1   default options (predictor, one-iteration acceptance, one momentum sweep)
//   BM_FluidStep/<nx>/2   the defaults with mass_tolerance_step = 1e-4, time_dominance = 0.25 (proposed
//                         for the coupled scene; off by default)
//   BM_FluidStep/<nx>/0   the landed algorithm's options (no predictor, two outer iterations at least,
//                         momentum_sweeps sweeps): the ratio of the two is measured in one run
// and the cost per cell of a steady solve for even and odd cell counts (the multigrid coarsens both):
//   BM_SteadyOuter/<n>    40 outer iterations of a steady lid-driven cavity on n x n cells.
// docs/performance_flow.md gives the commands and the figures.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "flow/porous_flow_solver.hpp"

using namespace afloc::flow;

namespace {
// Options of the landed algorithm (before the predictor and the one-iteration acceptance).
pf_options landed_options() {
  pf_options o = default_options();
  o.predictor = 0;
  o.momentum_sweeps_step = 0;
  o.rate_reuse_steps = 0;
  o.mass_tolerance_step = 0;
  o.time_dominance = 1;
  return o;
}
}  // namespace

static void BM_FluidStep(benchmark::State& state) {
  const int nx = static_cast<int>(state.range(0)), ny = nx / 6;
  pf_options o = state.range(1) == 0 ? landed_options() : default_options();
  if (state.range(1) == 2) {  // the options proposed for the coupled scene (docs/performance_flow.md)
    o.mass_tolerance_step = 1e-4;
    o.time_dominance = 0.25;
  }
  const double lx = 7.2e-4, w = 1.2e-4, dt = 1e-7;
  PorousFlowSolver s(Grid{nx, ny, lx, w}, Fluid{607, 2.4e-4}, Boundaries{}, o);
  s.set_bulk_velocity(0.75);
  std::vector<double> eps(nx * ny);
  auto fill = [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double x = (i + 0.5) * lx / nx - 3.6e-4 - 0.75 * dt * k;
        x -= lx * std::round(x / lx);  // the dip wraps round the periodic channel (long runs stay in it)
        const double y = (j + 0.5) * w / ny - 6e-5;
        eps[i + nx * j] = 0.99 - 0.59 * std::exp(-(x * x + y * y) / (1e-5 * 1e-5));
      }
  };
  fill(0);
  s.set_porosity(eps.data(), nx * ny);
  s.solve_steady();
  int k = 0, outer = 0, linear = 0, warnings = 0;
  for (auto _ : state) {
    fill(++k);
    s.set_porosity(eps.data(), nx * ny);
    const StepReport r = s.step(dt);
    outer += r.outer_iterations;
    linear += r.linear_iterations;
    warnings += r.code != PF_OK;
    benchmark::DoNotOptimize(r);
  }
  state.counters["outer_per_step"] = benchmark::Counter(outer, benchmark::Counter::kAvgIterations);
  state.counters["pcg_per_step"] = benchmark::Counter(linear, benchmark::Counter::kAvgIterations);
  state.counters["warnings"] = warnings;
}
BENCHMARK(BM_FluidStep)
    ->ArgsProduct({{144, 288}, {0, 1, 2}})
    ->ArgNames({"nx", "default"})
    ->Unit(benchmark::kMicrosecond);

// A fixed number of SIMPLE outer iterations of a steady lid-driven cavity (Re = 100 on the paper's
// oil: lid speed 100 mu / (rho L)), so that the cost per cell of 128 x 128 and 129 x 129 compares the
// same work; pcg_per_outer says how hard each pressure correction was.
static void BM_SteadyOuter(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double l = 1e-3, mu = 2.4e-4, rho = 607;
  pf_options o = default_options();
  o.max_outer_steady = 40;
  Boundaries bc;
  bc.x_low = bc.x_high = bc.y_low = bc.y_high = Boundary::Wall;
  int outer = 0, linear = 0;
  for (auto _ : state) {
    state.PauseTiming();
    PorousFlowSolver s(Grid{n, n, l, l}, Fluid{rho, mu}, bc, o);
    s.set_wall_speed(Side::YHigh, 100 * mu / (rho * l));
    state.ResumeTiming();
    const StepReport r = s.solve_steady();
    outer += r.outer_iterations;
    linear += r.linear_iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["pcg_per_outer"] = static_cast<double>(linear) / outer;
}
BENCHMARK(BM_SteadyOuter)->Arg(128)->Arg(129)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
