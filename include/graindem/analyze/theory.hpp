#pragma once
// Closed-form results for Hertzian contacts and chains of equal spheres, used
// to check simulations against theory.
#include <algorithm>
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

// Inputs of the seed paper's lofting-depth estimate (its eqs. for F_grav,
// F_WF and z_loft), for equal spheres of the bed's material.
struct lofting_inputs {
  double youngs_modulus = 0, poisson_ratio = 0, radius = 0, density = 0;  // E [Pa], nu, R [m], rho [kg/m^3]
  double restitution = 0.5;          // e (the normal dashpot)
  double cohesion_energy_density = 0; // k_c [J/m^3]
  double packing_fraction = 0;       // phi of the bed, as a fraction
  double delta_m = 0, delta0 = 0;    // [m] peak overlap in the wave front, initial overlap
  double normal_speed = 0.1;         // [m/s] v_n in the dashpot (the paper's static limit)
  double gravity = 1.625;            // [m/s^2]
  double angle = pi / 180;           // theta, the wave front's tilt at the lofting cutoff (1 degree)
};

// The wave-front force F_WF = | -k_n (delta_m - delta0)^(3/2) - gamma_n v_n + k_c A_c |
// with LIGGGHTS' Hertz stiffness and dashpot and SJKR's overlap area, both at delta_m.
inline double wave_front_force(const lofting_inputs& in) {
  const double R = in.radius, E = in.youngs_modulus, nu = in.poisson_ratio;
  const double Ystar = E / (2 * (1 - nu * nu)), Rstar = R / 2;
  const double mstar = 4.0 / 3.0 * pi * R * R * R * in.density / 2;
  const double excess = std::max(0.0, in.delta_m - in.delta0);
  const double spring = 4.0 / 3.0 * Ystar * std::sqrt(Rstar) * std::pow(excess, 1.5);
  const double log_e = std::log(in.restitution);
  const double beta = in.restitution > 0 ? log_e / std::sqrt(log_e * log_e + pi * pi) : -1.0;
  const double Sn = 2 * Ystar * std::sqrt(Rstar * in.delta_m);
  const double damping = 2 * std::sqrt(5.0 / 6.0) * std::fabs(beta) * std::sqrt(Sn * mstar) * in.normal_speed;
  const double area = pi * (R * in.delta_m - in.delta_m * in.delta_m / 4);
  return std::fabs(-spring - damping + in.cohesion_energy_density * area);
}

// Depth [m] down to which the wave front's vertical share sin(theta) F_WF
// exceeds the weight of the overburden column and the particle:
//   z_loft = (sin(theta) F_WF - 4/3 pi R^3 rho g) / (phi pi rho g R^2)
// (negative: no lofting at all).
inline double lofting_depth(const lofting_inputs& in) {
  const double R = in.radius, w = in.density * in.gravity;
  return (std::sin(in.angle) * wave_front_force(in) - 4.0 / 3.0 * pi * R * R * R * w) /
         (in.packing_fraction * pi * w * R * R);
}

}  // namespace graindem::theory
