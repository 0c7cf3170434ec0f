#include "dem/parallel.hpp"

#include <atomic>

namespace afloc::dem::parallel {
namespace {
// Read by every threaded pass, written once by the run (before any pass): relaxed atomics
// keep a test that changes them between runs free of data races.
std::atomic<int> g_threads{1};
// A pass of fewer elements stays serial (docs/performance.md, "Threads": the fork and join of
// two threads cost about as much as 1000 elements of the cheapest pass, a half kick; the
// fine-step lists of the multi-rate integrator, a few thousand scattered bodies, cost far more
// per element and must stay above it).
std::atomic<Index> g_min_items{1024};
}  // namespace

bool available() {
#if defined(_OPENMP)
  return true;
#else
  return false;
#endif
}

int cores() {
#if defined(_OPENMP)
  return omp_get_num_procs();
#else
  return 1;
#endif
}

int threads() { return g_threads.load(std::memory_order_relaxed); }

int set_threads(int n) {
  int use = n == 0 ? cores() : n;
  if (use < 1) use = 1;
  if (!available()) use = 1;
  g_threads.store(use, std::memory_order_relaxed);
  return use;
}

Index min_items() { return g_min_items.load(std::memory_order_relaxed); }

void set_min_items(Index n) { g_min_items.store(n < 1 ? 1 : n, std::memory_order_relaxed); }

}  // namespace afloc::dem::parallel
