#pragma once
// Uniform gravity as a body force m g on every particle (LIGGGHTS
// `fix gravity <magnitude> vector <dx> <dy> <dz>`).
#include <cmath>

#include <graindem/boundary/external_hooks.hpp>
#include <graindem/boundary/force_context.hpp>
#include <graindem/core/error.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

struct gravity {
  static constexpr external_hooks hooks{.ranges = true};
  vec3d acceleration{0.0, 0.0, -9.81};  // [m/s^2]

  // The acceleration LIGGGHTS derives from a magnitude and a direction:
  // magnitude * (d / |d|), evaluated in its order.
  static gravity from_direction(double magnitude, vec3d direction) {
    const double length = std::sqrt(direction.x * direction.x + direction.y * direction.y +
                                    direction.z * direction.z);
    if (!(length > 0) || !std::isfinite(length) || !std::isfinite(magnitude))
      throw configuration_error(message("gravity direction (", direction.x, ", ", direction.y,
                                                ", ", direction.z, ") or magnitude ", magnitude,
                                                " is not usable"));
    return {{magnitude * (direction.x / length), magnitude * (direction.y / length),
             magnitude * (direction.z / length)}};
  }
  // Lunar surface gravity, the seed paper's value.
  static gravity lunar() { return from_direction(1.625, {0.0, 0.0, -1.0}); }

  void add_forces(force_context& ctx) const {
    split_among_threads(ctx.threads, ctx.p.size(),
                        [&](std::size_t begin, std::size_t end, int t) { add_forces_range(ctx, begin, end, t); });
  }
  void add_forces_range(force_context& ctx, std::size_t begin, std::size_t end, int) const {
    particles& p = ctx.p;
    const double* m = p[field::mass];
    double* __restrict fx = p[field::fx];
    double* __restrict fy = p[field::fy];
    double* __restrict fz = p[field::fz];
    const vec3d g = acceleration;
    for (std::size_t i = begin; i < end; ++i) {
      fx[i] += m[i] * g.x;
      fy[i] += m[i] * g.y;
      fz[i] += m[i] * g.z;
    }
  }
};

}  // namespace graindem
