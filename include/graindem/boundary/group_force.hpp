#pragma once
// A constant force on every particle of a group (the static precompression
// at the ends of a chain, an overburden). LIGGGHTS/LAMMPS `fix addforce`.
#include <cstdint>

#include <graindem/core/force_context.hpp>

namespace graindem {

struct group_force {
  std::uint32_t group = 0;  // group mask (particles::define_group)
  vec3d force{};            // [N] on each member

  void add_forces(force_context& ctx) const {
    particles& p = ctx.p;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.groups()[i] & group) {
        p[field::fx][i] += force.x;
        p[field::fy][i] += force.y;
        p[field::fz][i] += force.z;
      }
  }
};

}  // namespace graindem
