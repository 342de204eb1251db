#pragma once
// The rebuild test: whether a particle is farther than a distance from where
// it was held (a list's build, the near pairs' measurement, the re-listing's
// listed position), or has a position that is not finite. One test with
// explicit fma, so the list's trigger, the near pairs' and the search for
// movers give the same answer for the same particle, whichever thread's
// range it falls in.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <graindem/storage/particles.hpp>

namespace graindem::detail {

// (dx, dy, dz) longer than sqrt(trigger), or not finite
inline bool beyond_trigger(double dx, double dy, double dz, double trigger) {
  return !(std::fma(dz, dz, std::fma(dy, dy, dx * dx)) <= trigger);
}

// The loop of moved_beyond, with or without particles to pass over: an
// unsigned flag, so it vectorizes.
template <bool Skipping>
inline bool moved_beyond_in(const particles& p, const double* __restrict at, double trigger, std::size_t begin,
                            std::size_t end, const std::uint8_t* __restrict skip) {
  const double* __restrict x = p[field::x];
  const double* __restrict y = p[field::y];
  const double* __restrict z = p[field::z];
  unsigned flag = 0;
  for (std::size_t i = begin; i < end; ++i) {
    const unsigned far = unsigned(beyond_trigger(x[i] - at[3 * i], y[i] - at[3 * i + 1], z[i] - at[3 * i + 2], trigger));
    if constexpr (Skipping)
      flag |= far & unsigned(skip[i] == 0);
    else
      flag |= far;
  }
  return flag != 0;
}

// Whether a particle of [begin, end) (but those flagged in `skip`, where
// given) is more than `distance` from where `at` (3 doubles per particle)
// has it, or has a non-finite position.
inline bool moved_beyond(const particles& p, const double* at, double distance, std::size_t begin, std::size_t end,
                         const std::uint8_t* skip = nullptr) {
  const double trigger = distance * distance;
  return skip ? moved_beyond_in<true>(p, at, trigger, begin, end, skip)
              : moved_beyond_in<false>(p, at, trigger, begin, end, nullptr);
}

}  // namespace graindem::detail
