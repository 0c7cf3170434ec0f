// Benchmark of the coupled paper scene (cases/paper_u075.nml: 5000 primaries, two-way coupling
// on 144 x 24 cells, coalescence and fragmentation): wall time per simulated microsecond on one
// core and the share of each module.
//   build/bin/bench_coupled_paper [CASE] [SIMULATED_SECONDS] [THREADS] [FROM_RUN]
//   (default 2e-6 s after 1e-7 s warm-up, one thread; THREADS: dem/parallel.hpp). FROM_RUN: a run
//   folder whose checkpoint gives the state to start from (a late state of a long run; CASE may
//   differ from its case in numerical options, as for run CASE --from RUN).
// A case on the multi-rate integrator (the default since it matched the uniform step's
// statistics, docs/multirate.md) also reports the multi-rate parts; the uniform step of the
// same scene is bench/coupled/paper_u075_uniform.nml.
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "app/case_definition.hpp"
#include "app/checkpoint.hpp"
#include "app/scene_setup.hpp"
#include "coupling/scene_stepper.hpp"
#include "dem/parallel.hpp"
#include "io/case_schema.hpp"

// CPU time of the main thread, s: with OMP_WAIT_POLICY=passive it leaves out the waits at the
// passes' ends, so one thread's against two's is the work split without the scheduling delays
// of a loaded machine (docs/performance.md, Threads).
static double main_thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

int main(int argc, char** argv) {
  using namespace afloc;
  using clock = std::chrono::steady_clock;
  const std::string path = argc > 1 ? argv[1] : std::string(AFLOC_SOURCE_DIR) + "/cases/paper_u075.nml";
  const double span = argc > 2 ? std::atof(argv[2]) : 2e-6;
  const int threads = dem::parallel::set_threads(argc > 3 ? std::atoi(argv[3]) : 1);
  const io::Case c = io::load_case(path, app::case_schema());
  const auto t_setup = clock::now();
  app::Scene scene = app::build_scene(c);
  const double setup = std::chrono::duration<double>(clock::now() - t_setup).count();
  dem::DemSystem& dem = *scene.dem;
  const double dt_f = scene.coupled_flow ? scene.fluid_time_step_s : 1e-7;
  const double warm_up = 1e-7;  // caches, first contact-list rebuilds
  Real start = 0;
  if (argc > 4) {
    std::string differences;
    (void)app::read_checkpoint(argv[4], c, scene, &differences);
    start = dem.time_s();
    std::printf("from the checkpoint of %s at t = %.6g s; the case differs in: %s\n", argv[4], start,
                differences.empty() ? "nothing" : differences.c_str());
  }
  coupling::SceneStepper stepper(dem, scene.coupled_flow, scene.fluid_time_step_s, start + warm_up + span);
  if (argc <= 4) stepper.start();
  stepper.advance_to(start + warm_up);
  dem.set_profiling(true);
  stepper.set_profiling(true);
  const double t0 = dem.time_s();
  const auto fine_body_steps0 = dem.counters().fine_body_steps;
  const auto w0 = clock::now();
  const double cpu0 = main_thread_cpu_s();
  stepper.advance_to(t0 + span);
  const double wall = std::chrono::duration<double>(clock::now() - w0).count();
  const double cpu = main_thread_cpu_s() - cpu0;
  const dem::DemTimers& m = dem.timers();
  const double n = dem.primaries().size();
  const double steps = span / dem.parameters().time_step_s;
  std::printf("case %s: %.0f primaries, %.3g s simulated (%.0f DEM steps, %.0f fluid steps), setup %.2f s\n",
              path.c_str(), n, span, steps, span / dt_f, setup);
  std::printf("wall time per simulated microsecond: %.3f s   particle-steps per second: %.3g   threads: %d\n",
              wall / (span * 1e6), n * steps / wall, threads);
  std::printf("main thread CPU per simulated microsecond: %.3f s\n", cpu / (span * 1e6));
  auto row = [&](const char* name, double t) { std::printf("  %-34s %8.3f s  %5.1f %%\n", name, t, 100 * t / wall); };
  row("integration (kicks, drift)", m.integrate);
  row("contact search (NBS rebuilds)", m.contact_search);
  row("contact forces (pairs, walls)", m.contact_forces);
  row("coalescence", m.coalescence);
  row("fluid sampling (interpolation)", m.fluid_sample);
  row("drag", m.drag);
  row("force sums", m.force_sum);
  row("reaction accumulation", m.coupling_exchange);
  row("SIMPLE + porosity + deposition", stepper.fluid_step_wall_s());
  row("fragmentation", m.fragmentation);
  if (dem.parameters().integrator == dem::Integrator::multirate) {
    row("multirate: free flights", m.free_flight);
    row("multirate: reach test", m.reach_test);
    row("multirate: free bodies' end state", m.free_end_state);
    const auto& f = dem.free_flight();
    std::printf("  free primaries flown in pieces %llu, flocs flown %llu, pieces %llu\n",
                static_cast<unsigned long long>(f.pieced_primaries),
                static_cast<unsigned long long>(f.pieced_flocs),
                static_cast<unsigned long long>(f.pieces_flown));
    std::printf("  macro steps %llu, share of bodies on fine steps %.4f, missed contacts %llu\n",
                static_cast<unsigned long long>(dem.counters().macro_steps), dem.counters().fine_share(),
                static_cast<unsigned long long>(dem.counters().missed_contacts));
    std::printf("  fine steps of a body in the span %llu\n",
                static_cast<unsigned long long>(dem.counters().fine_body_steps - fine_body_steps0));
  }
  return 0;
}
