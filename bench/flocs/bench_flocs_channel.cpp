// The paper's 5000 primaries in the prescribed half-channel profile with coalescence and
// fragmentation on (floc_channel_scene.hpp). Reports particle-steps per second
// (items_per_second) on one core and the share of the step time spent in the coalescence and
// fragmentation modules. Two starts: primaries at random (the paper's start, almost all
// singlets) and every primary in a 20-primary floc (the fragmentation check's full work).
//   build-flocs/bin/bench_flocs_channel --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <chrono>

#include "floc_channel_scene.hpp"

namespace {

using namespace afloc;

void BM_FlocChannelStep(benchmark::State& state) {
  const auto count = state.range(0);
  const int floc_size = static_cast<int>(state.range(1));
  bench::FlocChannel s = bench::make_floc_channel(count, floc_size);
  double total_s = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    s.dem->step(1e-10);
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.SetItemsProcessed(state.iterations() * count);
  state.counters["coalescence_share"] = s.times->coalescence_s / total_s;
  state.counters["fragmentation_share"] = s.times->fragmentation_s / total_s;
  state.counters["flocs"] = static_cast<double>(s.dem->bodies().size());
  state.counters["merges"] = static_cast<double>(s.state->statistics().collision_successes);
  state.counters["breakages"] = static_cast<double>(s.state->statistics().breakages);
}

BENCHMARK(BM_FlocChannelStep)->Args({5000, 1})->Args({5000, 20})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
