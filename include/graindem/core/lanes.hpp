#pragma once
// One kernel source for scalar and SIMD arithmetic. Contact slots are written
// against these few functions; with T = double they are the plain scalar
// operations, with T = xsimd::batch<double, Arch> they act lane by lane.
// Branches become select(), so a lane that takes the other branch is computed
// and then discarded, never spread into the result.
#include <cmath>
#include <type_traits>

#include <xsimd/xsimd.hpp>

// Contact slots are small and called once per contact (or batch) from the
// force loops; inlining them keeps a batch's state in registers.
#if defined(__GNUC__)
#define GRAINDEM_INLINE inline __attribute__((always_inline))
#else
#define GRAINDEM_INLINE inline
#endif

namespace graindem::lanes {

template <class T>
struct traits {
  using mask = bool;
  static constexpr std::size_t width = 1;
};

template <class A>
struct traits<xsimd::batch<double, A>> {
  using mask = xsimd::batch_bool<double, A>;
  static constexpr std::size_t width = xsimd::batch<double, A>::size;
};

template <class T> using mask_t = typename traits<T>::mask;
template <class T> inline constexpr std::size_t width_v = traits<T>::width;

inline double select(bool m, double a, double b) { return m ? a : b; }
inline double sqrt(double a) { return std::sqrt(a); }
inline double abs(double a) { return std::fabs(a); }
inline double pow(double a, double b) { return std::pow(a, b); }
inline double cbrt(double a) { return std::cbrt(a); }
inline bool any(bool m) { return m; }
inline bool all(bool m) { return m; }

template <class A>
xsimd::batch<double, A> select(const xsimd::batch_bool<double, A>& m,
                               const xsimd::batch<double, A>& a,
                               const xsimd::batch<double, A>& b) {
  return xsimd::select(m, a, b);
}
template <class A> xsimd::batch<double, A> sqrt(const xsimd::batch<double, A>& a) {
  return xsimd::sqrt(a);
}
template <class A> xsimd::batch<double, A> abs(const xsimd::batch<double, A>& a) {
  return xsimd::abs(a);
}
// Lane by lane with the C library's pow: xsimd's own differs in the last
// bits, and a slot reproducing LIGGGHTS or LAMMPS (hooke) needs the library's.
template <class A>
xsimd::batch<double, A> pow(const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b) {
  constexpr std::size_t W = xsimd::batch<double, A>::size;
  alignas(A::alignment()) double x[W], y[W];
  a.store_aligned(x);
  b.store_aligned(y);
  for (std::size_t l = 0; l < W; ++l) x[l] = std::pow(x[l], y[l]);
  return xsimd::batch<double, A>::load_aligned(x);
}
// Lane by lane with the C library's cbrt, as LAMMPS' JKR computes it.
template <class A>
xsimd::batch<double, A> cbrt(const xsimd::batch<double, A>& a) {
  constexpr std::size_t W = xsimd::batch<double, A>::size;
  alignas(A::alignment()) double x[W];
  a.store_aligned(x);
  for (std::size_t l = 0; l < W; ++l) x[l] = std::cbrt(x[l]);
  return xsimd::batch<double, A>::load_aligned(x);
}
template <class A> bool any(const xsimd::batch_bool<double, A>& m) { return xsimd::any(m); }
template <class A> bool all(const xsimd::batch_bool<double, A>& m) { return xsimd::all(m); }

}  // namespace graindem::lanes
