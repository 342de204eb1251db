#pragma once
// Time-step limits as LIGGGHTS' `fix check/timestep/gran` estimates them:
//   Rayleigh time T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766), G = Y / (2 (1 + nu))
//   Hertz time    T_H = 2.87 [m^2 / (R_eff Y*^2 v)]^(1/5), m the particle mass,
//                 R_eff = R/2, Y* of the type with itself, v = 2 v_max
// minimised over particles, and a guard that refuses a run whose dt is more
// than a safe fraction of either.
#include <algorithm>
#include <cmath>
#include <limits>

#include <graindem/core/error.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

inline double rayleigh_time(double radius, double density, double youngs_modulus, double poisson_ratio) {
  const double shear_modulus = youngs_modulus / (2. * (poisson_ratio + 1.));
  return 3.14159265358979323846 * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.8766);
}

// LIGGGHTS' estimate of the duration of a collision of two equal particles
// at relative speed v (infinite when v = 0).
inline double hertz_time(double mass, double radius, double youngs_effective, double relative_speed) {
  if (!(relative_speed > 0)) return std::numeric_limits<double>::infinity();
  const double reff = radius / 2.;
  return 2.87 * std::pow(mass * mass / (reff * youngs_effective * youngs_effective * relative_speed), 0.2);
}

struct time_step_estimate {
  double rayleigh = std::numeric_limits<double>::infinity();
  double hertz = std::numeric_limits<double>::infinity();
  double relative_speed = 0;  // the v used for the Hertz time
  double smallest_radius = std::numeric_limits<double>::infinity();
};

// Estimates over all particles. expected_speed is a speed the run will reach
// (a piston velocity, an insertion speed) that the current velocities may
// not show yet, like LIGGGHTS' vmax option.
inline time_step_estimate estimate_time_step(const particles& p, const material_table& m,
                                             double expected_speed = 0.0) {
  time_step_estimate e;
  double vmax_sq = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius(i);
    const double density = p.mass(i) / (4. * 3.14159265358979323846 / 3. * r * r * r);
    const type_properties& t = m.type(p.type()[i]);
    e.rayleigh = std::min(e.rayleigh, rayleigh_time(r, density, t.youngs_modulus, t.poisson_ratio));
    e.smallest_radius = std::min(e.smallest_radius, r);
    const vec3d v = p.velocity(i);
    vmax_sq = std::max(vmax_sq, v.x * v.x + v.y * v.y + v.z * v.z);
  }
  vmax_sq = std::max(vmax_sq, expected_speed * expected_speed);
  e.relative_speed = 2. * std::sqrt(vmax_sq);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int t = p.type()[i];
    e.hertz = std::min(e.hertz, hertz_time(p.mass(i), p.radius(i),
                                           m.mixed(t, t).youngs_effective, e.relative_speed));
  }
  return e;
}

struct time_step_guard {
  double max_fraction = 0.2;   // dt may be at most this fraction of T_R and of T_H
  double expected_speed = 0.0; // see estimate_time_step
  bool allow_unsafe = false;   // run anyway (the estimate is still reported)

  void check(const particles& p, const material_table& m, double dt) const {
    if (!(dt > 0) || !std::isfinite(dt))
      throw configuration_error(message("time step ", dt, " s must be positive and finite"));
    if (allow_unsafe || p.empty()) return;
    const time_step_estimate e = estimate_time_step(p, m, expected_speed);
    const double limit = max_fraction * std::min(e.rayleigh, e.hertz);
    if (dt > limit)
      throw configuration_error(message(
          "time step ", dt, " s exceeds ", max_fraction, " of the Rayleigh time ", e.rayleigh,
          " s or of the Hertz time ", e.hertz, " s (at relative speed ", e.relative_speed,
          " m/s); use dt <= ", limit, " s, or set time_step_guard.allow_unsafe to run anyway"));
  }
};

}  // namespace graindem
