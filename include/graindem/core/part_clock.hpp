#pragma once
// Wall time between the parts of a step, added to the part just finished.
// part_clock<false> does nothing and compiles away, so a step written once
// serves both the profiled and the plain run.
#include <chrono>

namespace graindem::detail {

template <bool On>
class part_clock {
 public:
  void lap(double&) {}
};

template <>
class part_clock<true> {
 public:
  // Adds the time since the last lap (or the construction) to `into`.
  void lap(double& into) {
    const clock::time_point now = clock::now();
    into += std::chrono::duration<double>(now - mark_).count();
    mark_ = now;
  }

 private:
  using clock = std::chrono::steady_clock;
  clock::time_point mark_ = clock::now();
};

}  // namespace graindem::detail
