// Time per fluid step on the paper's scene: periodic x (7.2e-4 m), wall at y = 0, symmetry at
// y = W = 1.2e-4 m, oil (607 kg/m3, 2.4e-4 Pa s), bulk 0.75 m/s, dt = 1e-7 s, porosity 0.99 with a
// floc-like dip to 0.4 that moves each step (so d(eps)/dt of Eq 1 is exercised). Cells of 5 um:
// 144 x 24 (the chosen grid), plus 2.5 um (288 x 48) for the scaling.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "flow/porous_flow_solver.hpp"

using namespace afloc::flow;

static void BM_FluidStep(benchmark::State& state) {
  const int nx = static_cast<int>(state.range(0)), ny = nx / 6;
  const double lx = 7.2e-4, w = 1.2e-4, dt = 1e-7;
  PorousFlowSolver s(Grid{nx, ny, lx, w}, Fluid{607, 2.4e-4}, Boundaries{});
  s.set_bulk_velocity(0.75);
  std::vector<double> eps(nx * ny);
  auto fill = [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = (i + 0.5) * lx / nx - 3.6e-4 - 0.75 * dt * k, y = (j + 0.5) * w / ny - 6e-5;
        eps[i + nx * j] = 0.99 - 0.59 * std::exp(-(x * x + y * y) / (1e-5 * 1e-5));
      }
  };
  fill(0);
  s.set_porosity(eps.data(), nx * ny);
  s.solve_steady();
  int k = 0, outer = 0;
  for (auto _ : state) {
    fill(++k);
    s.set_porosity(eps.data(), nx * ny);
    const StepReport r = s.step(dt);
    outer += r.outer_iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["outer_per_step"] = benchmark::Counter(outer, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_FluidStep)->Arg(144)->Arg(288)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
