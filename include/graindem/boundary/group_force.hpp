#pragma once
// A constant force on every particle of a group (the static precompression
// at the ends of a chain, an overburden). LIGGGHTS/LAMMPS `fix addforce`.
#include <cstdint>

#include <graindem/boundary/external_hooks.hpp>
#include <graindem/boundary/force_context.hpp>

namespace graindem {

struct group_force {
  static constexpr external_hooks hooks{.ranges = true};
  std::uint32_t group = 0;  // group mask (particles::define_group)
  vec3d force{};            // [N] on each member

  void add_forces(force_context& ctx) const { add_forces_range(ctx, 0, ctx.p.size(), 0); }
  void add_forces_range(force_context& ctx, std::size_t begin, std::size_t end, int) const {
    particles& p = ctx.p;
    for (std::size_t i = begin; i < end; ++i)
      if (p.groups()[i] & group) {
        p[field::fx][i] += force.x;
        p[field::fy][i] += force.y;
        p[field::fz][i] += force.z;
      }
  }
};

}  // namespace graindem
