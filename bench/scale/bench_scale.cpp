// Cost per particle-step and memory per primary against the primary count (issue 12).
// The scene is the paper's (Table 2 primaries, Table 2 contacts, dt_p = 1e-10 s, the laminar
// half-channel profile at 0.75 m/s, gravity -9.81 m/s^2 along x) with the channel made longer
// in proportion to the count, so that the area fraction stays the paper's (5000 primaries in
// 7.2e-4 x 1.2e-4 m, 0.045) and the width, the profile and the boundaries are unchanged.
//   --floc-size 1 : primaries at random (dem::place_primaries_at_random, seed 2024);
//   --floc-size n : every primary in a rigid floc of n touching primaries (random trees grown
//                   as in bench/flocs/floc_channel_scene.hpp, with a cell grid so that the
//                   placement is O(N)), coalescence and fragmentation on.
// One run per process, so that the peak resident set is this scene's.
//   bench_scale --primaries N [--integrator uniform|multirate] [--drag gidaspow|stokes]
//               [--floc-size n] [--steps S] [--macro-steps M] [--profile 0|1] [--threads T]
//               [--resort R]
// --resort R: re-sort the stores into spatial order at the start and after every R contact-list
// rebuilds (DemParameters::resort_interval_rebuilds; 0, the default, keeps creation order),
// and time one more re-sort after the timed part (resort_ns_per_primary).
// With --threads T > 1 the CPU time counts one thread only: compare wall_s.
// Prints one line of key=value: CPU time of the thread per particle-step (uniform: per primary
// and dt_p step; multi-rate: per primary and simulated dt_p, and per primary and macro step)
// after an untimed warm-up (a tenth of the steps, or one macro step), the wall time, the
// contact-list rebuilds in the timed part, and the resident set after setup, at the end and
// its peak (getrusage), per primary above the resident set at the start. --profile 1 adds a
// line with the DEM's per-part timers (wall time) in ns per particle-step.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "dem/dem_system.hpp"
#include "dem/parallel.hpp"
#include "dem/placement.hpp"
#include "drag/drag_law.hpp"
#include "flocs/floc_modules.hpp"
#include "flocs/floc_state.hpp"
#include "flow/fluid_profiles.hpp"

namespace {

using namespace afloc;

struct Options {
  std::int64_t primaries = 5000;
  std::string integrator = "uniform";
  std::string drag = "gidaspow";
  int floc_size = 1;
  int steps = 1000;        // uniform: dt_p steps timed
  int macro_steps = 10;    // multi-rate: macro steps of 1e-7 s timed
  bool profile = false;    // the DEM's per-part timers (two clock reads per part)
  int threads = 1;         // threads of the DEM passes (dem/parallel.hpp); compare wall_s
  int resort = 0;          // contact-list rebuilds between re-sorts into spatial order; 0: off
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "bench_scale: %s\nusage: bench_scale --primaries N [--integrator uniform|multirate] "
               "[--drag gidaspow|stokes] [--floc-size n] [--steps S] [--macro-steps M] [--profile 0|1] "
               "[--threads T] [--resort R]\n",
               why);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    const std::string key = argv[a];
    if (a + 1 >= argc) usage(("no value after " + key).c_str());
    const char* v = argv[++a];
    if (key == "--primaries") o.primaries = std::atoll(v);
    else if (key == "--integrator") o.integrator = v;
    else if (key == "--drag") o.drag = v;
    else if (key == "--floc-size") o.floc_size = std::atoi(v);
    else if (key == "--steps") o.steps = std::atoi(v);
    else if (key == "--macro-steps") o.macro_steps = std::atoi(v);
    else if (key == "--profile") o.profile = std::string(v) == "1";
    else if (key == "--threads") o.threads = std::atoi(v);
    else if (key == "--resort") o.resort = std::atoi(v);
    else usage(("unknown option " + key).c_str());
  }
  if (o.primaries < 20 || o.floc_size < 1 || o.steps < 1 || o.macro_steps < 1) usage("bad value");
  if (o.integrator != "uniform" && o.integrator != "multirate") usage("bad --integrator");
  return o;
}

double resident_MiB() {  // current resident set, /proc/self/statm (pages)
  std::ifstream f("/proc/self/statm");
  long size = 0, resident = 0;
  f >> size >> resident;
  return static_cast<double>(resident) * 4096.0 / (1024.0 * 1024.0);
}

double cpu_s() {  // CPU time of this thread (the machine is shared: wall time is not ours)
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double peak_resident_MiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // KiB on Linux
}

/// Random trees of n touching primaries (gap 1e-6 R) at random places; a cell grid of side
/// >= 2R finds the neighbours of a candidate in O(1).
struct TreeScene {
  std::vector<Vec2> centres;
  std::vector<std::pair<dem::Index, dem::Index>> edges;  // (child, parent)
};

TreeScene grow_trees(const dem::Domain& d, std::int64_t count, int n, Real r, std::uint64_t seed) {
  TreeScene s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<Real> u(0, 1);
  const Real contact = 2 * r * (1 + Real(1e-6));
  const int nx = std::max(1, static_cast<int>(d.length_m / contact));
  const int ny = std::max(1, static_cast<int>(d.width_m / contact));
  const Real cx = d.length_m / nx, cy = d.width_m / ny;
  std::vector<dem::Index> head(static_cast<std::size_t>(nx) * ny, dem::kNone), next;
  auto cell_of = [&](const Vec2& c) {
    const int i = std::min(nx - 1, static_cast<int>(c.x() / cx));
    const int j = std::min(ny - 1, std::max(0, static_cast<int>(c.y() / cy)));
    return std::pair{i, j};
  };
  auto free_at = [&](const Vec2& c) {
    if (c.y() < 1.5 * r || c.y() > d.width_m - 1.5 * r) return false;
    const auto [ci, cj] = cell_of(c);
    for (int dj = -1; dj <= 1; ++dj) {
      const int j = cj + dj;
      if (j < 0 || j >= ny) continue;
      for (int di = -1; di <= 1; ++di) {
        const int i = (ci + di + nx) % nx;
        for (dem::Index k = head[static_cast<std::size_t>(j) * nx + i]; k != dem::kNone; k = next[k]) {
          const Vec2& o = s.centres[static_cast<std::size_t>(k)];
          const Real dx = d.min_image_dx(c.x() - o.x()), dy = c.y() - o.y();
          if (dx * dx + dy * dy < 4 * r * r * (1 + 1e-6)) return false;
        }
      }
    }
    return true;
  };
  auto add = [&](const Vec2& c) {
    const auto [i, j] = cell_of(c);
    const auto k = static_cast<dem::Index>(s.centres.size());
    s.centres.push_back(c);
    next.push_back(head[static_cast<std::size_t>(j) * nx + i]);
    head[static_cast<std::size_t>(j) * nx + i] = k;
  };
  while (static_cast<std::int64_t>(s.centres.size()) + n <= count) {
    const auto start = static_cast<dem::Index>(s.centres.size());
    const Vec2 c(u(rng) * d.length_m, u(rng) * d.width_m);
    if (!free_at(c)) continue;
    add(c);
    int tries = 0;
    while (static_cast<int>(s.centres.size()) - start < n && tries < 10000) {
      ++tries;
      const auto parent = start + static_cast<dem::Index>(u(rng) * (s.centres.size() - start));
      const Real a = 2 * kPi * u(rng);
      const Vec2& pc = s.centres[static_cast<std::size_t>(parent)];
      Vec2 q(d.wrap_x(pc.x() + contact * std::cos(a)), pc.y() + contact * std::sin(a));
      if (!free_at(q)) continue;
      s.edges.emplace_back(static_cast<dem::Index>(s.centres.size()), parent);
      add(q);
    }
  }
  return s;
}

struct Scene {
  std::unique_ptr<dem::DemSystem> dem;
  std::shared_ptr<flocs::FlocState> state;
};

Scene make_scene(const Options& o) {
  dem::DemParameters q;
  q.domain.length_m = 7.2e-4 * static_cast<Real>(o.primaries) / 5000;
  q.contact.normal_stiffness_N_per_m = 800;
  q.contact.normal_damping_ratio = dem::damping_ratio_from_restitution(0.5);
  q.contact.tangential = true;
  q.contact.tangential_stiffness_N_per_m = 800.0 * 2 / 7;
  q.contact.tangential_damping_ratio = q.contact.normal_damping_ratio;
  q.contact.friction_coefficient = 0.64;
  q.time_step_s = 1e-10;
  if (o.integrator == "multirate") q.integrator = dem::Integrator::multirate;
  q.resort_interval_rebuilds = o.resort;
  Scene s;
  s.dem = std::make_unique<dem::DemSystem>(q);
  flow::ProfileParameters profile;
  profile.bulk_velocity_m_per_s = 0.75;
  profile.width_m = q.domain.width_m;
  auto fluid = flow::make_prescribed_flow("half_channel", profile);
  const Real r = 0.5e-6;
  TreeScene trees;
  if (o.floc_size == 1) {
    dem::PlacementRequest req;
    req.count = o.primaries;
    req.radius_m = r;
    req.seed = 2024;
    trees.centres = dem::place_primaries_at_random(q.domain, req);
  } else {
    trees = grow_trees(q.domain, o.primaries, o.floc_size, r, 2024);
  }
  for (const Vec2& c : trees.centres) {
    s.dem->add_primary(c.x(), c.y(), r, 1200, fluid->velocity_at(c.x(), c.y()), 0);
  }
  trees.centres = {};
  s.dem->set_fluid(std::move(fluid));
  s.dem->set_drag(drag::make_drag_law(o.drag, {607, 2.4e-4}));
  if (o.floc_size > 1) {
    flocs::CoalescenceParameters cq;
    flocs::FragmentationParameters fq;
    auto modules = flocs::make_floc_modules(&cq, &fq);
    s.state = modules.state;
    s.dem->set_coalescence(std::move(modules.coalescence));
    s.dem->set_fragmentation(std::move(modules.fragmentation));
  }
  s.dem->initialise();
  if (o.floc_size > 1) {
    // the trees name primaries by creation index: the initial re-sort may have moved them
    const std::vector<dem::Index> index = dem::index_by_id(s.dem->primaries());
    for (const auto& [child, parent] : trees.edges) {
      s.state->bond_and_merge(*s.dem, index[static_cast<std::size_t>(child)], index[static_cast<std::size_t>(parent)]);
    }
    if (o.resort > 0) s.dem->reorder_spatially();  // the flocs' primaries together
    auto& B = s.dem->bodies();
    for (dem::Index b = 0; b < B.size(); ++b) {
      B.vx_m_per_s[b] = B.vx_pred_m_per_s[b] = s.dem->fluid()->velocity_at(B.x_m[b], B.y_m[b]);
      B.vy_m_per_s[b] = B.vy_pred_m_per_s[b] = 0;
      B.omega_rad_per_s[b] = B.omega_pred_rad_per_s[b] = 0;
    }
    s.dem->compute_forces(q.time_step_s);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  dem::parallel::set_threads(o.threads);
  const double rss_start = resident_MiB();
  const auto t_setup = std::chrono::steady_clock::now();
  Scene s = make_scene(o);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
  const double rss_setup = resident_MiB();
  const auto n = static_cast<double>(s.dem->primaries().size());
  const double dt = s.dem->parameters().time_step_s;
  const double H = s.dem->parameters().multirate.macro_step_s;
  const bool uniform = o.integrator == "uniform";
  // untimed warm-up: the first touch of the arrays and the caches' fill
  if (uniform) {
    for (int k = 0; k < std::max(1, o.steps / 10); ++k) s.dem->step(dt);
  } else {
    s.dem->macro_step(H);
  }
  const auto rebuilds0 = s.dem->contacts().rebuilds();
  const auto fine0 = s.dem->counters().fine_body_steps;
  s.dem->set_profiling(o.profile);
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_s();
  if (uniform) {
    for (int k = 0; k < o.steps; ++k) s.dem->step(dt);
  } else {
    for (int k = 0; k < o.macro_steps; ++k) s.dem->macro_step(H);
  }
  const double cpu_used_s = cpu_s() - cpu0;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double simulated_s = uniform ? o.steps * dt : o.macro_steps * H;
  const double ns_per_particle_step = 1e9 * cpu_used_s / (n * simulated_s / dt);
  const double rss_end = resident_MiB(), peak = std::max(rss_end, peak_resident_MiB());
  const double MiB = 1024.0 * 1024.0;
  std::printf(
      "primaries=%.0f bodies=%d integrator=%s drag=%s floc_size=%d simulated_s=%.3e setup_s=%.2f "
      "cpu_s=%.3f wall_s=%.3f ns_per_particle_step=%.4g ns_per_primary_macro_step=%.4g rebuilds=%llu "
      "rss_start_MiB=%.1f rss_setup_MiB=%.1f rss_end_MiB=%.1f peak_rss_MiB=%.1f "
      "bytes_per_primary_end=%.0f bytes_per_primary_peak=%.0f resort=%d resorts=%llu\n",
      n, s.dem->bodies().size(), o.integrator.c_str(), o.drag.c_str(), o.floc_size, simulated_s,
      setup_s, cpu_used_s, wall_s, ns_per_particle_step,
      uniform ? 0.0 : 1e9 * cpu_used_s / (n * o.macro_steps),
      static_cast<unsigned long long>(s.dem->contacts().rebuilds() - rebuilds0), rss_start, rss_setup, rss_end,
      peak, (rss_end - rss_start) * MiB / n, (peak - rss_start) * MiB / n, o.resort,
      static_cast<unsigned long long>(s.dem->counters().resorts));
  if (o.resort > 0) {  // the cost of one re-sort (the order is kept: a re-sort of a sorted store)
    const double c0 = cpu_s();
    s.dem->reorder_spatially();
    std::printf("resort_ns_per_primary=%.4g\n", 1e9 * (cpu_s() - c0) / n);
  }
  if (!uniform) {  // fine body-steps (of dt_p) per body and macro step: the fine-step work
    std::printf("fine_body_steps_per_body_macro_step=%.4g\n",
                static_cast<double>(s.dem->counters().fine_body_steps - fine0) /
                    (static_cast<double>(s.dem->bodies().size()) * o.macro_steps));
  }
  if (o.profile) {  // the parts' wall time, ns per particle-step as above
    const dem::DemTimers& t = s.dem->timers();
    const double per = 1e9 / (n * simulated_s / dt);
    std::printf(
        "profile_ns integrate=%.3g contact_search=%.3g contact_forces=%.3g fluid_sample=%.3g "
        "drag=%.3g force_sum=%.3g fragmentation=%.3g coalescence=%.3g free_flight=%.3g "
        "reach_test=%.3g free_end_state=%.3g\n",
        t.integrate * per, t.contact_search * per, t.contact_forces * per, t.fluid_sample * per,
        t.drag * per, t.force_sum * per, t.fragmentation * per, t.coalescence * per,
        t.free_flight * per, t.reach_test * per, t.free_end_state * per);
  }
  return 0;
}
