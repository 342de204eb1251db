#pragma once
// The seed paper's channel as one composition: periodic in x over the width,
// plane end walls at y = 0 and y = length, a plane floor at z = 0, an open
// top, gravity (lunar along -z unless the geometry gives another), the
// paper's contact stack for particle pairs and walls.
// Preparation and shock programs share this type, so a checkpoint written by
// one is restored by the other.
//
//   auto sim = graindem::channel::make(graindem::particles{}, {.length = 0.2}, graindem::paper::materials());
#include <vector>

#include <graindem/boundary/domain.hpp>
#include <graindem/boundary/gravity.hpp>
#include <graindem/boundary/plane_wall.hpp>
#include <graindem/contact/contact_law.hpp>
#include <graindem/integrate/velocity_verlet.hpp>
#include <graindem/material/paper_material.hpp>
#include <graindem/system.hpp>

namespace graindem::channel {

// LIGGGHTS' Coulomb limit (the paper ran LIGGGHTS 3.8.0).
using law = paper_law<coulomb::spring_only>;

// The laws of the grain pairs and of the walls, with their slots' parameters:
// the seed paper's authors resist twisting between grains (`torsionTorque
// on` in LIGGGHTS' pair style) and not at the walls, which channel::twisting()
// gives.
struct laws {
  law pairs{};
  law walls{};
};
inline laws twisting() { return {.pairs = law{.rolling = epsd{{.torsion = true}}}, .walls = law{}}; }
// The laws with twisting resisted between grains or not (a program's --torsion-torque).
inline laws laws_for(bool torsion_torque) { return torsion_torque ? twisting() : laws{}; }

struct geometry {
  double length = 2.0;                   // [m] along y, between the end walls
  double width = paper::channel_width;   // [m] periodic x
  double gravity = paper::lunar_gravity; // [m/s^2]
  vec3d gravity_direction{0.0, 0.0, -1.0};  // the floor is at z = 0, so -z loads the bed
};

// The channel over a decomposition (e.g. mpi_slabs: every process passes
// the same arguments).
template <class Decomposition>
auto make(Decomposition dec, particles p, const geometry& g, material_table m, simulation_options o = {},
          const laws& l = {}) {
  if (!(g.length > 0) || !(g.width > 0))
    throw configuration_error(detail::message("channel: length ", g.length, " m and width ", g.width, " m must be positive"));
  std::vector<plane_wall<law>> walls{plane_wall<law>({.normal = axis::z, .position = 0, .law = l.walls}),
                                     plane_wall<law>({.normal = axis::y, .position = 0, .law = l.walls}),
                                     plane_wall<law>({.normal = axis::y, .position = g.length, .law = l.walls})};
  return make_distributed_simulation(std::move(dec), std::move(p), domain::channel(g.width, g.length), std::move(m),
                                     l.pairs, velocity_verlet{}, o, plane_walls<law>(std::move(walls)),
                                     gravity::from_direction(g.gravity, g.gravity_direction));
}
inline auto make(particles p, const geometry& g, material_table m, simulation_options o = {}, const laws& l = {}) {
  return make(serial_decomposition{}, std::move(p), g, std::move(m), o, l);
}

using simulation_type = decltype(make(particles{}, geometry{}, material_table{}));

}  // namespace graindem::channel
