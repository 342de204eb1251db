#pragma once
// A three-component vector over any arithmetic type: double for the reference
// path, an xsimd batch for the vectorised one. Every operation is written out
// component by component in a fixed order so that results are reproducible
// bit for bit (and match LIGGGHTS, which evaluates in the same order).
#include <cmath>

namespace graindem {

template <class T>
struct vec3 {
  T x{}, y{}, z{};

  constexpr vec3& operator+=(const vec3& o) {
    x += o.x; y += o.y; z += o.z;
    return *this;
  }
  constexpr vec3& operator-=(const vec3& o) {
    x -= o.x; y -= o.y; z -= o.z;
    return *this;
  }
  constexpr vec3& operator*=(const T& s) {
    x *= s; y *= s; z *= s;
    return *this;
  }
};

using vec3d = vec3<double>;

template <class T> constexpr vec3<T> operator+(const vec3<T>& a, const vec3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T> constexpr vec3<T> operator-(const vec3<T>& a, const vec3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T> constexpr vec3<T> operator-(const vec3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T> constexpr vec3<T> operator*(const vec3<T>& a, const T& s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class T> constexpr vec3<T> operator*(const T& s, const vec3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T> constexpr T dot(const vec3<T>& a, const vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T> constexpr vec3<T> cross(const vec3<T>& a, const vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> constexpr T norm_squared(const vec3<T>& a) { return dot(a, a); }
template <class T> T norm(const vec3<T>& a) {
  using std::sqrt;
  return sqrt(norm_squared(a));
}
template <class T> constexpr T component(const vec3<T>& a, int axis) {
  return axis == 0 ? a.x : (axis == 1 ? a.y : a.z);
}
template <class T> constexpr T& component(vec3<T>& a, int axis) {
  return axis == 0 ? a.x : (axis == 1 ? a.y : a.z);
}

}  // namespace graindem
