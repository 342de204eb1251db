#pragma once
// Conversion of a floating-point cell or bin coordinate to an integer index.
#include <cmath>

namespace graindem::detail {

// floor(v) clamped to [lo, hi], compared before the conversion to an integer
// (converting a value out of range is undefined); NaN gives lo.
inline long clamped_floor(double v, long lo, long hi) {
  const double f = std::floor(v);
  if (!(f > double(lo))) return lo;
  if (f >= double(hi)) return hi;
  return static_cast<long>(f);
}

}  // namespace graindem::detail
