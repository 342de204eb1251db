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

#include <graindem/core/domain.hpp>
#include <graindem/boundary/gravity.hpp>
#include <graindem/boundary/plane_wall.hpp>
#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/lammps/model_string.hpp>
#include <graindem/integrate/velocity_verlet.hpp>
#include <graindem/material/paper_material.hpp>
#include <graindem/system.hpp>

namespace graindem::channel {

// LIGGGHTS' Coulomb limit (the paper ran LIGGGHTS 3.8.0); paper_law<
// coulomb::total_force> is the corrected limit the paper proposes.
using law = paper_law<coulomb::spring_only>;

// The laws of the grain pairs and of the walls, with their slots'
// parameters, and the walls' material type. The seed paper's authors resist
// twisting between grains (`torsionTorque on` in LIGGGHTS' pair style) and
// not at the walls, which channel::twisting() gives; any other law composes
// too (channel::lammps_laws: LAMMPS' granular models read at run time).
template <class Law = law>
struct laws_of {
  Law pairs{};
  Law walls{};
  int wall_type = 1;
};
using laws = laws_of<>;
template <class Limit = coulomb::spring_only>
laws_of<paper_law<Limit>> twisting() {
  return {.pairs = paper_law<Limit>{.rolling = epsd{{.torsion = true}}}, .walls = paper_law<Limit>{}};
}
// The laws with twisting resisted between grains or not (a program's --torsion-torque).
template <class Limit = coulomb::spring_only>
laws_of<paper_law<Limit>> laws_for(bool torsion_torque) {
  return torsion_torque ? twisting<Limit>() : laws_of<paper_law<Limit>>{};
}
// LAMMPS' granular models of a `pair_coeff * *` line and a `fix wall/gran
// granular` line (lammps::parse_granular); the walls are material type 2, as
// lammps::granular_materials(pair, 1, &wall) lays the table out.
inline laws_of<lammps::granular_law> lammps_laws(const lammps::granular_model& pair,
                                                 const lammps::granular_model& wall) {
  return {.pairs = pair.law, .walls = wall.law, .wall_type = 2};
}

struct geometry {
  double length = 2.0;                   // [m] along y, between the end walls
  double width = paper::channel_width;   // [m] periodic x
  double gravity = paper::lunar_gravity; // [m/s^2]
  vec3d gravity_direction{0.0, 0.0, -1.0};  // the floor is at z = 0, so -z loads the bed
};

// The channel over a decomposition (e.g. mpi_slabs: every process passes
// the same arguments).
template <class Decomposition, class Law = law>
auto make(Decomposition dec, particles p, const geometry& g, material_table m, simulation_options o = {},
          const laws_of<Law>& l = {}) {
  using wall = plane_wall<Law>;
  if (!(g.length > 0) || !(g.width > 0))
    throw configuration_error(message("channel: length ", g.length, " m and width ", g.width, " m must be positive"));
  std::vector<wall> walls{wall({.normal = axis::z, .position = 0, .type = l.wall_type, .law = l.walls}),
                          wall({.normal = axis::y, .position = 0, .type = l.wall_type, .law = l.walls}),
                          wall({.normal = axis::y, .position = g.length, .type = l.wall_type, .law = l.walls})};
  return make_distributed_simulation(std::move(dec), std::move(p), domain::channel(g.width, g.length), std::move(m),
                                     l.pairs, velocity_verlet{}, o, plane_walls<Law>(std::move(walls)),
                                     gravity::from_direction(g.gravity, g.gravity_direction));
}
template <class Law = law>
auto make(particles p, const geometry& g, material_table m, simulation_options o = {}, const laws_of<Law>& l = {}) {
  return make(serial_decomposition{}, std::move(p), g, std::move(m), o, l);
}

using simulation_type = decltype(make(particles{}, geometry{}, material_table{}));

}  // namespace graindem::channel
