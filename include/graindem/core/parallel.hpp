#pragma once
// OpenMP, when the consumer compiles with it (-fopenmp, or by linking
// graindem::graindem where CMake found OpenMP); otherwise the loops run
// serially and no unknown-pragma warnings appear. Thread counts are passed to
// each parallel region (simulation_options::threads), never set globally.
#if defined(_OPENMP)
#include <omp.h>
#define GRAINDEM_PRAGMA(x) _Pragma(#x)
#define GRAINDEM_OMP(...) GRAINDEM_PRAGMA(omp __VA_ARGS__)
#else
#define GRAINDEM_OMP(...)
#endif

#include <cstddef>

namespace graindem {

// The number of threads a parallel region gets for a request of `threads`
// (0: OpenMP's default; 1 without OpenMP).
inline int thread_count(int threads) {
#if defined(_OPENMP)
  return threads > 0 ? threads : omp_get_max_threads();
#else
  (void)threads;
  return 1;
#endif
}

// The thread count for a loop of `items` cheap iterations: one thread when
// there are too few to repay waking a team (a few microseconds per region
// on two cores, more than a wall's whole contact loop), else thread_count.
// Only for loops whose result does not depend on the split.
inline int thread_count_for(int threads, std::size_t items, std::size_t min_items_per_thread = 8192) {
  const int nt = thread_count(threads);
  if (nt <= 1) return 1;
  const std::size_t useful = items / min_items_per_thread;
  return useful < 2 ? 1 : (useful < std::size_t(nt) ? int(useful) : nt);
}

// The calling thread's place in its team: (thread number, team size); (0,
// 1) outside a parallel region or without OpenMP.
struct team_place {
  int thread = 0, threads = 1;
};
inline team_place this_thread() {
#if defined(_OPENMP)
  return {omp_get_thread_num(), omp_get_num_threads()};
#else
  return {};
#endif
}

// Runs f(begin, end, thread) on `threads` threads (thread_count), each for
// its contiguous share of [0, n), in thread order.
template <class F>
void split_among_threads(int threads, std::size_t n, F&& f) {
  const int nt = thread_count(threads);
  GRAINDEM_OMP(parallel num_threads(nt))
  {
    const auto [t, k] = this_thread();
    f(n * std::size_t(t) / std::size_t(k), n * std::size_t(t + 1) / std::size_t(k), t);
  }
}

inline constexpr bool has_openmp() {
#if defined(_OPENMP)
  return true;
#else
  return false;
#endif
}

}  // namespace graindem
