#pragma once
// The domain's upkeep at each neighbour rebuild: every per-particle value
// must be finite, periodic coordinates are wrapped into the box, and a
// particle outside a bounded axis stops the run or is removed and reported
// (domain.on_lost), never lost without a record.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

#include <graindem/boundary/domain.hpp>
#include <graindem/core/error.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/material/time_step.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

// A particle removed because it left the domain, as it was then.
struct lost_particle {
  particle last_state;
  std::int64_t step;
  double time;
};

// Throws instability_error naming the particle, the field, the value, the
// step and the time step against the Rayleigh and Hertz times if any
// per-particle value is not finite: radii, masses, the forces and torques
// of the last evaluation, velocities, angular velocities, positions.
inline void check_finite_state(const particles& p, const material_table& m, double dt, std::int64_t step,
                               double time) {
  // in causal order, so the first field named is where the bad value entered
  static constexpr field checked[] = {field::radius, field::mass, field::fx, field::fy, field::fz,
                                      field::tx,     field::ty,   field::tz, field::vx, field::vy,
                                      field::vz,     field::wx,   field::wy, field::wz, field::x,
                                      field::y,      field::z};
  static constexpr const char* names[] = {"radius", "mass", "fx", "fy", "fz", "tqx", "tqy", "tqz", "vx",
                                          "vy", "vz", "omegax", "omegay", "omegaz", "x", "y", "z"};
  const std::size_t n = p.size();
  for (std::size_t f = 0; f < std::size(checked); ++f) {
    const double* v = p[checked[f]];
    bool all = true;
    for (std::size_t i = 0; i < n; ++i) all &= std::isfinite(v[i]);
    if (all) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(v[i])) continue;
      const vec3d x = p.position(i), u = p.velocity(i);
      const time_step_estimate e = estimate_time_step(p, m);
      throw instability_error(detail::message(
          "particle ", p.id()[i], " has ", names[f], " = ", v[i], " at step ", step, " (t = ", time,
          " s): position (", x.x, ", ", x.y, ", ", x.z, "), velocity (", u.x, ", ", u.y, ", ", u.z,
          "); dt = ", dt, " s against the Rayleigh time ", e.rayleigh, " s and the Hertz time ", e.hertz,
          " s: a time step above about a fifth of either, a driven body pushing too fast, or a non-finite "
          "value given to the particle or to a force are the likely causes"));
    }
  }
}

// Wraps coordinates along periodic axes into the box; a particle outside a
// bounded axis stops the run (lost_particle_policy::stop, naming it) or is
// removed and appended to `lost`.
inline void wrap_and_remove_lost(particles& p, const domain& d, std::int64_t step, double time,
                                 std::vector<lost_particle>& lost) {
  for (int a = 0; a < 3; ++a) {
    const axis_bounds& b = d.axes[std::size_t(a)];
    if (b.kind != axis_kind::periodic) continue;
    double* x = p[static_cast<field>(a)];
    for (std::size_t i = 0; i < p.size(); ++i) x[i] = detail::wrap_periodic(x[i], b.lo, b.hi);
  }
  auto outside = [&](std::size_t i) {
    for (int a = 0; a < 3; ++a) {
      const axis_bounds& b = d.axes[std::size_t(a)];
      if (b.kind != axis_kind::bounded) continue;
      const double x = p[static_cast<field>(a)][i];
      if (x < b.lo || x >= b.hi) return true;
    }
    return false;
  };
  bool any = false;
  for (std::size_t i = 0; i < p.size() && !any; ++i) any = outside(i);
  if (!any) return;
  if (d.on_lost == lost_particle_policy::stop) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (outside(i)) {
        const vec3d x = p.position(i);
        throw instability_error(detail::message("particle ", p.id()[i], " left the domain at step ", step,
                                                " (t = ", time, " s) at (", x.x, ", ", x.y, ", ", x.z,
                                                "); set domain.on_lost to remove_and_report to continue without it"));
      }
  }
  for (particle& q : p.remove_if(outside)) lost.push_back({q, step, time});
}

}  // namespace graindem
