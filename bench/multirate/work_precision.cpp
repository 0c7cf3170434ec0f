// Work-precision of the DEM integrators on 2000 seeded two-body encounters (docs/multirate.md):
// the scenes of the multi-rate integrator's tests (tests/flocs/encounter_scene.hpp: pairs in the
// interior, at the wall, at the symmetry plane and across the periodic seam, single primaries
// against either boundary; Gidaspow drag in a shear of 2e4 1/s, gravity, friction, the Table 3
// coalescence barrier, fragmentation), integrated by the uniform step at several dt_p and by the
// multi-rate integrator at several macro steps and sub-step settings. Error: every primary's
// velocity after 1.5 us against the uniform step at dt_p = 2.5e-11 s, relative to its speed
// (floored at 1e-3 m/s); decisions: contacts and coalescence outcomes that differ from the
// reference. Cost: CPU seconds of the 20 scenes.
//   build/bin/bench_multirate_work_precision [scenes] > table.tsv
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "encounter_scene.hpp"

using namespace afloc;
using namespace afloc::flocs::encounters;

namespace {

struct Row {
  std::string name;
  Settings settings;
};

double cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

int main(int argc, char** argv) {
  const int scenes = argc > 1 ? std::stoi(argv[1]) : 20;
  auto uniform = [](Real dt) {
    Settings s;
    s.time_step_s = dt;
    return s;
  };
  auto multirate = [](Real dt, Real H, int ratio, bool scaled_margin = false) {
    Settings s;
    s.scaled_sub_step_margin = scaled_margin;
    s.integrator = dem::Integrator::multirate;
    s.time_step_s = dt;
    s.macro_step_s = H;
    s.sub_step_ratio = ratio;
    return s;
  };
  const std::vector<Row> rows = {
      {"uniform dt_p=2e-10", uniform(2e-10)},
      {"uniform dt_p=1e-10", uniform(1e-10)},
      {"uniform dt_p=5e-11", uniform(5e-11)},
      {"multirate dt_p=1e-10 H=1e-8 no sub-steps", multirate(1e-10, 1e-8, 0)},
      {"multirate dt_p=1e-10 H=1e-7 no sub-steps", multirate(1e-10, 1e-7, 0)},
      {"multirate dt_p=1e-10 H=1e-7 sub-steps 10", multirate(1e-10, 1e-7, 10)},
      {"multirate dt_p=1e-10 H=1e-6 sub-steps 10", multirate(1e-10, 1e-6, 10)},
      {"multirate dt_p=1e-10 H=1e-6 sub-steps 10 scaled margin", multirate(1e-10, 1e-6, 10, true)},
      {"multirate dt_p=5e-11 H=1e-7 sub-steps 10", multirate(5e-11, 1e-7, 10)},
      {"multirate dt_p=5e-11 H=1e-6 sub-steps 10", multirate(5e-11, 1e-6, 10)},
  };
  std::vector<SceneResult> reference;
  const double t0 = cpu_s();
  for (int s = 0; s < scenes; ++s) {
    reference.push_back(run_encounters(uniform(2.5e-11), 1000 + static_cast<unsigned>(s)));
  }
  std::fprintf(stderr, "reference (uniform dt_p = 2.5e-11 s): %.2f s CPU\n", cpu_s() - t0);
  std::printf("integrator\tcpu_s\tmax_velocity_error\trms_velocity_error\tcontact_count_differences\t"
              "coalescence_decision_differences\n");
  for (const Row& row : rows) {
    double worst = 0, sum2 = 0;
    long n = 0, contact_diff = 0, decision_diff = 0;
    const double start = cpu_s();
    std::vector<SceneResult> results;
    for (int s = 0; s < scenes; ++s) {
      results.push_back(run_encounters(row.settings, 1000 + static_cast<unsigned>(s)));
    }
    const double cpu = cpu_s() - start;
    for (int s = 0; s < scenes; ++s) {
      const SceneResult& r = reference[static_cast<std::size_t>(s)];
      const SceneResult& m = results[static_cast<std::size_t>(s)];
      contact_diff += std::labs(static_cast<long>(r.collisions) - static_cast<long>(m.collisions)) +
                      std::labs(static_cast<long>(r.wall_collisions) - static_cast<long>(m.wall_collisions));
      for (std::size_t k = 0; k < r.merged.size(); ++k) decision_diff += r.merged[k] != m.merged[k];
      for (std::size_t i = 0; i < r.vx.size(); ++i) {
        const Real scale = std::max(std::hypot(r.vx[i], r.vy[i]), Real(1e-3));
        const Real d = std::hypot(r.vx[i] - m.vx[i], r.vy[i] - m.vy[i]) / scale;
        worst = std::max(worst, d);
        sum2 += d * d;
        ++n;
      }
    }
    std::printf("%s\t%.3f\t%.3e\t%.3e\t%ld\t%ld\n", row.name.c_str(), cpu, worst,
                std::sqrt(sum2 / static_cast<double>(n)), contact_diff, decision_diff);
    std::fflush(stdout);
  }
  return 0;
}
