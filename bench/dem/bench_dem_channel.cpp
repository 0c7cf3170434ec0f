// The paper's scene for the DEM core: 5000 Table 2 primaries placed at random in the
// 7.2e-4 x 1.2e-4 m half channel, the laminar profile at 0.75 m/s bulk velocity, Gidaspow
// drag, Table 2 contacts (k = 800 N/m, e = 0.5, mu = 0.64), dt = 1e-10 s.
// Reports particle-steps per second (items_per_second) on one core.
//   build/bin/bench_dem_channel --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include "dem/dem_system.hpp"
#include "dem/placement.hpp"
#include "drag/drag_law.hpp"
#include "flow/fluid_profiles.hpp"

namespace {

using namespace afloc;

dem::DemSystem make_channel(std::int64_t count, const std::string& drag_name) {
  dem::DemParameters q;
  q.contact.normal_stiffness_N_per_m = 800;
  q.contact.normal_damping_ratio = dem::damping_ratio_from_restitution(0.5);
  q.contact.tangential = true;
  q.contact.tangential_stiffness_N_per_m = 800.0 * 2 / 7;
  q.contact.tangential_damping_ratio = q.contact.normal_damping_ratio;
  q.contact.friction_coefficient = 0.64;
  q.time_step_s = 1e-10;
  dem::DemSystem sys(q);
  flow::ProfileParameters profile;
  profile.bulk_velocity_m_per_s = 0.75;
  profile.width_m = q.domain.width_m;
  auto fluid = flow::make_prescribed_flow("half_channel", profile);
  dem::PlacementRequest r;
  r.count = count;
  r.radius_m = 0.5e-6;
  r.seed = 2024;
  for (const Vec2& c : dem::place_primaries_at_random(q.domain, r)) {
    sys.add_primary(c.x(), c.y(), 0.5e-6, 1200, fluid->velocity_at(c.x(), c.y()), 0);
  }
  sys.set_fluid(std::move(fluid));
  sys.set_drag(drag::make_drag_law(drag_name, {607, 2.4e-4}));
  sys.initialise();
  return sys;
}

void BM_ChannelStep(benchmark::State& state, const std::string& drag_name) {
  const auto count = state.range(0);
  dem::DemSystem sys = make_channel(count, drag_name);
  for (auto _ : state) sys.step(1e-10);
  state.SetItemsProcessed(state.iterations() * count);
  state.counters["rebuilds"] = static_cast<double>(sys.contacts().rebuilds());
  state.counters["collisions"] = static_cast<double>(sys.counters().collisions);
}

BENCHMARK_CAPTURE(BM_ChannelStep, gidaspow, std::string("gidaspow"))->Arg(5000);
BENCHMARK_CAPTURE(BM_ChannelStep, stokes, std::string("stokes"))->Arg(5000);
BENCHMARK_CAPTURE(BM_ChannelStep, no_drag, std::string("none"))->Arg(5000);

}  // namespace

BENCHMARK_MAIN();
