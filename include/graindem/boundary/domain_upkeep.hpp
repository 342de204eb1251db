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

#include <graindem/core/domain.hpp>
#include <graindem/core/error.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/material/time_step.hpp>
#include <graindem/neighbor/moved_beyond.hpp>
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
      throw instability_error(message(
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
        throw instability_error(message("particle ", p.id()[i], " left the domain at step ", step,
                                                " (t = ", time, " s) at (", x.x, ", ", x.y, ", ", x.z,
                                                "); set domain.on_lost to remove_and_report to continue without it"));
      }
  }
  for (particle& q : p.remove_if(outside)) lost.push_back({q, step, time});
}

namespace detail {
// The particles a re-listing rebuild takes (system.hpp, relist_movers): those
// more than `distance` from their hold (3 doubles per particle, the same
// test as the list's rebuild check) and those outside the box on a periodic
// axis, which the rebuild wraps. False, with `movers` partial, if there are
// more than `limit`, or if a particle is outside a bounded axis or has a
// position that is not finite: a full rebuild then stops the run or
// removes it, naming it.
inline bool find_movers(const particles& p, const domain& d, const double* hold, double distance, std::size_t limit,
                        std::vector<std::uint32_t>& movers) {
  movers.clear();
  const std::size_t n = p.size();
  const double* x[3] = {p[field::x], p[field::y], p[field::z]};
  const double trigger = distance * distance;
  double lo[3], hi[3];
  bool periodic[3], bounded[3];
  for (int a = 0; a < 3; ++a) {
    const axis_bounds& b = d.axes[std::size_t(a)];
    lo[a] = b.lo;
    hi[a] = b.hi;
    periodic[a] = b.kind == axis_kind::periodic;
    bounded[a] = b.kind == axis_kind::bounded;
  }
  for (std::size_t i = 0; i < n; ++i) {
    bool out_periodic = false, out_bounded = false;
    for (int a = 0; a < 3; ++a) {
      const bool out = x[a][i] < lo[a] || x[a][i] >= hi[a];
      out_periodic |= out & periodic[a];
      out_bounded |= out & bounded[a];
    }
    const bool moved = beyond_trigger(x[0][i] - hold[3 * i], x[1][i] - hold[3 * i + 1], x[2][i] - hold[3 * i + 2], trigger);
    if (!(moved | out_periodic | out_bounded)) continue;
    if (out_bounded || !std::isfinite(x[0][i]) || !std::isfinite(x[1][i]) || !std::isfinite(x[2][i])) return false;
    if (movers.size() == limit) return false;
    movers.push_back(std::uint32_t(i));
  }
  return true;
}

// Wraps the movers' coordinates into the box along periodic axes, as
// wrap_and_remove_lost does for every particle.
inline void wrap_movers(particles& p, const domain& d, const std::vector<std::uint32_t>& movers) {
  for (int a = 0; a < 3; ++a) {
    const axis_bounds& b = d.axes[std::size_t(a)];
    if (b.kind != axis_kind::periodic) continue;
    double* x = p[static_cast<field>(a)];
    for (const std::uint32_t i : movers) x[i] = wrap_periodic(x[i], b.lo, b.hi);
  }
}
}  // namespace detail

}  // namespace graindem
