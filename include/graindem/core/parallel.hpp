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

inline constexpr bool has_openmp() {
#if defined(_OPENMP)
  return true;
#else
  return false;
#endif
}

}  // namespace graindem
