// Cost of one fluid step in the coupled scene, two sets of solver options on the same inputs.
//   build/bin/bench_coupled_fluid_step CASE SIMULATED_SECONDS [KEY=VALUE...]  (overrides of `new`)
// The scene runs with the proposed options (`new`). Before every fluid step the solver state is
// saved; after the coupled step (deposition, porosity of Eq 3, SIMPLE) its inputs (momentum source,
// porosity) are replayed from the saved states with each option set in turn, the order alternating
// from step to step (interleaved), and the replay's step is timed in thread CPU time:
//   old: the options of 2026-12-15 (pf_default_options before this study), on its own trajectory of
//        fluid states fed with the same particle inputs;
//   new: pf_default_options with mass_tolerance_step = 1e-4, time_dominance = 0.25 (plus any KEY=VALUE
//        overrides), from the state the scene itself stepped from (its replay reproduces the
//        scene's step exactly; checked).
// Prints CPU per step, outer and PCG iterations per step, the range of the driving gradient G and the
// largest difference of u between the two trajectories (in units of the bulk velocity).
// docs/performance_flow.md gives the figures.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/case_definition.hpp"
#include "app/scene_setup.hpp"
#include "io/case_schema.hpp"

namespace {
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// pf_default_options as they were before this study (commit 0e9f4eb), written out.
pf_options options_2026_12_15() {
  pf_options o = afloc::flow::default_options();
  o.time_scheme = PF_TIME_EULER;
  o.algorithm = PF_SIMPLEC;
  o.convection = PF_CONV_VANLEER;
  o.pressure_model = PF_PRESSURE_PAPER;
  o.max_outer = 50;
  o.max_outer_steady = 5000;
  o.momentum_sweeps = 2;
  o.max_linear = 200;
  o.relax_u = 0.8;
  o.relax_p = 1.0;
  o.tolerance = 1e-8;
  o.linear_tolerance = 1e-3;
  o.step_tolerance = 1e-3;
  o.relax_u_step = 1.0;
  o.predictor = 1;
  o.momentum_sweeps_step = 1;
  o.rate_reuse_steps = 16;
  o.mass_tolerance_step = 0;
  o.time_dominance = 1;
  return o;
}

// KEY=VALUE overrides of the `new` options (for trying alternatives).
void set_option(pf_options& o, const std::string& kv) {
  const auto eq = kv.find('=');
  const std::string k = kv.substr(0, eq);
  const double x = eq == std::string::npos ? 0 : std::atof(kv.c_str() + eq + 1);
  if (k == "momentum_sweeps_step") o.momentum_sweeps_step = static_cast<int>(x);
  else if (k == "momentum_sweeps") o.momentum_sweeps = static_cast<int>(x);
  else if (k == "rate_reuse_steps") o.rate_reuse_steps = static_cast<int>(x);
  else if (k == "predictor") o.predictor = static_cast<int>(x);
  else if (k == "step_tolerance") o.step_tolerance = x;
  else if (k == "mass_tolerance_step") o.mass_tolerance_step = x;
  else if (k == "time_dominance") o.time_dominance = x;
  else if (k == "linear_tolerance") o.linear_tolerance = x;
  else if (k == "tolerance") o.tolerance = x;
  else if (k == "max_outer") o.max_outer = static_cast<int>(x);
  else {
    std::fprintf(stderr, "unknown option override '%s'\n", kv.c_str());
    std::exit(2);
  }
}

struct Variant {
  const char* name;
  pf_options options;
  std::vector<double> state;
  double cpu_s = 0;
  long outer = 0, linear = 0, not_converged = 0;
  double g_min = 1e300, g_max = -1e300;
};
}  // namespace

int main(int argc, char** argv) {
  using namespace afloc;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CASE SIMULATED_SECONDS\n", argv[0]);
    return 2;
  }
  const io::Case c = io::load_case(argv[1], app::case_schema());
  const double span = std::atof(argv[2]);
  app::Scene scene = app::build_scene(c);
  if (!scene.coupled_flow) {
    std::fprintf(stderr, "%s: the case has no &coupling group (no solved flow)\n", argv[1]);
    return 2;
  }
  dem::DemSystem& dem = *scene.dem;
  dem.initialise();
  coupling::CoupledFlow& flow = *scene.coupled_flow;
  flow.prime(dem.primaries());
  flow::PorousFlowSolver& solver = flow.solver();
  const double dt_f = scene.fluid_time_step_s;
  const double u_bulk = c.real("fluid", "bulk_velocity_m_per_s");

  pf_options fresh = flow::default_options();  // the proposed options for the coupled scene
  fresh.mass_tolerance_step = 1e-4;
  fresh.time_dominance = 0.25;
  for (int a = 3; a < argc; ++a) set_option(fresh, argv[a]);
  Variant v[2] = {{"old (2026-12-15)", options_2026_12_15(), {}}, {"new (proposed)", fresh, {}}};
  solver.set_options(v[1].options);  // the scene itself steps with `new`
  v[0].state = solver.save_state();
  auto copy = [](auto m) { return std::vector<double>(m.data(), m.data() + m.size()); };
  double du_max = 0, du_rms_last = 0, replay_mismatch = 0;
  const long steps = std::lround(span / dt_f);
  for (long k = 0; k < steps; ++k) {
    const std::vector<double> start = solver.save_state();
    dem.advance_to(dem.time_s() + dt_f);
    flow.fluid_step(dem.primaries(), dt_f);
    const std::vector<double> scene_u = copy(solver.field(flow::Field::U));
    const std::vector<double> sx = copy(solver.field(flow::Field::SourceX));
    const std::vector<double> sy = copy(solver.field(flow::Field::SourceY));
    const std::vector<double> eps = flow.porosity_2d_cells();
    v[1].state = start;
    for (int n = 0; n < 2; ++n) {
      Variant& w = v[(n + k) % 2];  // alternate which option set runs first
      solver.set_options(w.options);
      solver.load_state(w.state);
      auto fx = solver.field(flow::Field::SourceX);
      auto fy = solver.field(flow::Field::SourceY);
      std::copy(sx.begin(), sx.end(), fx.data());
      std::copy(sy.begin(), sy.end(), fy.data());
      solver.set_porosity(eps.data(), static_cast<int>(eps.size()));
      const double t0 = thread_cpu_s();
      const flow::StepReport r = solver.step(dt_f);
      w.cpu_s += thread_cpu_s() - t0;
      w.outer += r.outer_iterations;
      w.linear += r.linear_iterations;
      w.not_converged += !r.converged;
      const double g = solver.pressure_gradient();
      w.g_min = std::min(w.g_min, g);
      w.g_max = std::max(w.g_max, g);
      w.state = solver.save_state();
    }
    // The scene continues from its own step (options `new`): compare the replays with it.
    solver.set_options(v[0].options);
    solver.load_state(v[0].state);
    const std::vector<double> old_u = copy(solver.field(flow::Field::U));
    solver.set_options(v[1].options);
    solver.load_state(v[1].state);
    const auto nu = solver.field(flow::Field::U);
    double s2 = 0;
    for (std::size_t i = 0; i < old_u.size(); ++i) {
      const double d = std::abs(old_u[i] - nu.data()[i]) / u_bulk;
      du_max = std::max(du_max, d);
      s2 += d * d;
      replay_mismatch = std::max(replay_mismatch, std::abs(scene_u[i] - nu.data()[i]));
    }
    du_rms_last = std::sqrt(s2 / static_cast<double>(old_u.size()));
  }
  std::printf("case %s: dt_f %.3g s, %ld fluid steps, U_bulk %.3g m/s\n", argv[1], dt_f, steps, u_bulk);
  for (const Variant& w : v)
    std::printf("  %-18s CPU per step %8.1f us   outer per step %5.2f   pcg per step %5.2f   "
                "not converged %ld   G in [%.3g, %.3g] N/m3\n",
                w.name, 1e6 * w.cpu_s / steps, static_cast<double>(w.outer) / steps,
                static_cast<double>(w.linear) / steps, w.not_converged, w.g_min, w.g_max);
  std::printf("  ratio old / new CPU per step: %.2f\n", v[0].cpu_s / v[1].cpu_s);
  std::printf("  |u_old - u_new| / U_bulk: max over the run %.3g, rms at the end %.3g; "
              "replay vs scene step %.3g m/s\n",
              du_max, du_rms_last, replay_mismatch);
  return 0;
}
