#pragma once
// Closed-form results for Hertzian contacts and chains of equal spheres, used
// to check simulations against theory.
#include <cmath>

namespace graindem::theory {

inline constexpr double pi = 3.14159265358979323846;

// Duration of an elastic Hertz collision at relative speed v (the seed
// paper's appendix, after Abd-Elhady et al.):
//   t_c = 2.94 (m*^2 / ((16/15)^2 Y*^2 R* v))^(1/5)
inline double hertz_contact_time(double meff, double reff, double youngs_effective, double v) {
  return 2.94 * std::pow(meff * meff / (std::pow(16.0 / 15.0, 2) * youngs_effective * youngs_effective * reff * v), 0.2);
}

// Sound speed of the solid grain material:
//   c_m = sqrt((1 - nu) E / ((1 + nu)(1 - 2 nu) rho))
inline double material_sound_speed(double E, double nu, double rho) {
  return std::sqrt((1 - nu) * E / ((1 + nu) * (1 - 2 * nu) * rho));
}

// Overlap of two equal spheres pressed together by a static force F0
// (Coste et al. 1997):  delta0 = 2 (3 (1 - nu^2) F0 / (4 E))^(2/3) / R^(1/3)
inline double static_overlap(double E, double nu, double R, double F0) {
  return 2 * std::pow(3 * (1 - nu * nu) * F0 / (4 * E), 2.0 / 3.0) / std::cbrt(R);
}

// The static force that produces overlap delta0 between two equal spheres
// (the inverse of static_overlap).
inline double static_force(double E, double nu, double R, double delta0) {
  return 4 * E / (3 * (1 - nu * nu)) * std::pow(delta0 * std::cbrt(R) / 2, 1.5);
}

// Long-wave sound speed of a chain of equal spheres (mass m) precompressed to
// overlap delta0 per contact (Nesterenko 2013, eq. 1.7):
//   c0^2 = E (2R)^(1/2) delta0^(1/2) 6 R^2 / (3 (1 - nu^2) m)
inline double chain_sound_speed(double E, double nu, double R, double m, double delta0) {
  return std::sqrt(E * std::sqrt(2 * R) * std::sqrt(delta0) * 6 * R * R / (3 * (1 - nu * nu) * m));
}

// Speed of Nesterenko's solitary wave in an uncompressed chain ("sonic
// vacuum") whose largest particle velocity is v_m (Nesterenko 2013, eq. 1.43):
//   V_s = (16/25)^(1/5) (2 E / (pi rho (1 - nu^2)))^(2/5) v_m^(1/5)
inline double soliton_speed(double E, double nu, double rho, double v_m) {
  return std::pow(16.0 / 25.0, 0.2) * std::pow(2 * E / (pi * rho * (1 - nu * nu)), 0.4) * std::pow(v_m, 0.2);
}

// Width of Nesterenko's solitary wave, in particle diameters, measured where
// the particle velocity exceeds `level` times its peak: the profile is
// cos^4(sqrt(10) x / (5 d)), so the width is sqrt(10) arccos(level^(1/4));
// its full support (level -> 0) is sqrt(10) pi/2 = 4.97 diameters.
inline double soliton_width(double level) { return std::sqrt(10.0) * std::acos(std::pow(level, 0.25)); }

}  // namespace graindem::theory
