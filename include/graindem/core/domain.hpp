#pragma once
// The simulation box. Each axis is periodic, bounded (particles that leave
// are lost: the run stops, or they are removed and reported, never dropped
// silently), or open (no limit; the neighbour grid follows the particles, as
// for the open top of a channel).
#include <array>
#include <cmath>
#include <string>

#include <graindem/core/error.hpp>
#include <graindem/core/vec3.hpp>

namespace graindem {

enum class axis_kind { open, periodic, bounded };

struct axis_bounds {
  axis_kind kind = axis_kind::open;
  double lo = 0;
  double hi = 0;
  double length() const { return hi - lo; }
};

// What happens to a particle found outside a bounded axis.
enum class lost_particle_policy {
  stop,              // throw instability_error naming the particle, step and position
  remove_and_report  // remove it, count it, and keep its last state for the report
};

struct domain {
  std::array<axis_bounds, 3> axes{};
  lost_particle_policy on_lost = lost_particle_policy::stop;

  bool periodic(int a) const { return axes[std::size_t(a)].kind == axis_kind::periodic; }
  double length(int a) const { return axes[std::size_t(a)].length(); }

  void validate() const {
    static const char* names[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const axis_bounds& b = axes[std::size_t(a)];
      if (b.kind == axis_kind::open) continue;
      if (!std::isfinite(b.lo) || !std::isfinite(b.hi) || !(b.hi > b.lo))
        throw configuration_error(message("domain axis ", names[a], ": bounds [", b.lo, ", ",
                                                  b.hi, "] must be finite with hi > lo"));
    }
  }

  // A channel as in the seed paper: periodic in x over [0, width), walls
  // expected at y = 0 and y = length, floor at z = 0 and an open top.
  static domain channel(double width, double length) {
    domain d;
    d.axes[0] = {axis_kind::periodic, 0.0, width};
    d.axes[1] = {axis_kind::open, 0.0, length};
    d.axes[2] = {axis_kind::open, 0.0, 0.0};
    return d;
  }
};

namespace detail {
// Brings x back into [lo, hi) exactly as LAMMPS' Domain::pbc() does, so that
// wrapped coordinates agree bit for bit with LAMMPS/LIGGGHTS.
inline double wrap_periodic(double x, double lo, double hi) {
  const double period = hi - lo;
  if (x < lo) x += period;
  if (x >= hi) {
    x -= period;
    x = x > lo ? x : lo;
  }
  return x;
}
}  // namespace detail

}  // namespace graindem
