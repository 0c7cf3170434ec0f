#pragma once
// Threads for the per-element passes of the DEM and its modules (OpenMP from the compiler;
// without OpenMP everything runs on one thread). docs/performance.md, "Threads".
//
// Determinism: results are bit-identical for any thread count. Only passes whose every
// element's result is independent of the partition are threaded (each element writes its own
// entries and reads nothing another element of the same pass writes); a reduction is a max or
// a min (exact in any order) or integer counts. Scatter passes (sparse contact entries, the
// deposition on the fluid grid) and sums of reals stay serial.
//
// The thread count is process-wide (like OMP_NUM_THREADS), set once by the run from
// `&run threads`; a pass of fewer than min_items() elements stays on the calling thread, so a
// small scene pays no fork/join.
#include <algorithm>
#include <cstdint>

#include "core/real.hpp"
#include "dem/particle_store.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace afloc::dem::parallel {

/// True when the code was built with OpenMP.
[[nodiscard]] bool available();
/// Logical cores of the machine (omp_get_num_procs; 1 without OpenMP).
[[nodiscard]] int cores();
/// Threads of the threaded passes (1 by default; always 1 without OpenMP).
[[nodiscard]] int threads();
/// Sets the thread count: n >= 1, or 0 for all cores. Returns the count now in use.
int set_threads(int n);
/// Passes over fewer elements than this stay serial (the fork/join of a pass costs about
/// as much as 1000 elements of the cheapest pass; docs/performance.md).
[[nodiscard]] Index min_items();
void set_min_items(Index n);

/// True if a pass over n elements runs on several threads (never inside a threaded pass: a
/// module called per element, such as a floc's fluid samples, stays on its thread).
[[nodiscard]] inline bool on(Index n) {
#if defined(_OPENMP)
  return threads() > 1 && n >= min_items() && !omp_in_parallel();
#else
  (void)n;
  return false;
#endif
}
/// Threads a pass over n elements runs on (1 when !on(n)): the scratch slots it needs.
[[nodiscard]] inline int threads_for(Index n) { return on(n) ? threads() : 1; }

/// The contiguous share [begin, end) of n elements of the calling thread of a parallel region
/// (static partition: thread t of T takes the t-th of T nearly equal blocks); the whole range
/// outside a region.
struct Block {
  Index begin, end;
};
[[nodiscard]] inline Block block_of(Index n) {
#if defined(_OPENMP)
  const Index t = omp_get_thread_num(), T = omp_get_num_threads();
  const Index base = n / T, extra = n % T;
  const Index begin = t * base + (t < extra ? t : extra);
  return {begin, begin + base + (t < extra ? 1 : 0)};
#else
  return {0, n};
#endif
}

/// The calling thread's number in its parallel region (0 outside one).
[[nodiscard]] inline int thread_number() {
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}

/// f(begin, end, slot) over [0, n): in blocks on threads() threads when on(n), else
/// f(0, n, 0); slot < threads_for(n) is the calling thread's number (for its own scratch).
/// f must treat every element independently (see the file comment).
template <class F>
void blocks_with_slot(Index n, F&& f) {
#if defined(_OPENMP)
  if (on(n)) {
#pragma omp parallel num_threads(threads())
    {
      const Block k = block_of(n);
      f(k.begin, k.end, omp_get_thread_num());
    }
    return;
  }
#endif
  f(Index(0), n, 0);
}

/// f(begin, end) over [0, n) as blocks_with_slot(), for passes without scratch.
template <class F>
void blocks(Index n, F&& f) {
  blocks_with_slot(n, [&f](Index begin, Index end, int /*slot*/) { f(begin, end); });
}

/// The largest of f(begin, end) over the blocks of [0, n) (exact: max does not depend on the
/// order), `floor` if n = 0.
template <class F>
Real max_over_blocks(Index n, Real floor, F&& f) {
  Real m = floor;
#if defined(_OPENMP)
  if (on(n)) {
#pragma omp parallel num_threads(threads()) reduction(max : m)
    {
      const Block k = block_of(n);
      m = std::max(m, f(k.begin, k.end));
    }
    return m;
  }
#endif
  return std::max(m, f(Index(0), n));
}

}  // namespace afloc::dem::parallel
