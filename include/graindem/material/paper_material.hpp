#pragma once
// The material of the seed paper (table "SSDEM parameters for the 3D
// channel"): 2.5 mm monodisperse regolith-analogue spheres. During pouring
// the paper sets e = 0 and the rolling viscous damping to 0.
#include <graindem/material/material_table.hpp>

namespace graindem::paper {

inline constexpr double radius = 1.25e-3;         // [m]
inline constexpr double density = 2500;           // [kg/m^3]
inline constexpr double youngs_modulus = 5e6;     // [Pa]
inline constexpr double poisson_ratio = 0.2;
inline constexpr double lunar_gravity = 1.625;    // [m/s^2]
inline constexpr double time_step = 1e-6;         // [s]
inline constexpr double channel_width = 0.02;     // [m], periodic x

inline interaction_properties interaction(double restitution = 0.5, double rolling_damping = 2.0) {
  return {.restitution = restitution, .friction = 1.0, .rolling_friction = 0.8,
          .rolling_damping = rolling_damping, .cohesion_energy_density = 1000.0};
}

// The table values (shocking, settling).
inline material_table materials() {
  return material_table({{.youngs_modulus = youngs_modulus, .poisson_ratio = poisson_ratio}}, interaction());
}

// The pouring values: e = 0 (the paper's text; its authors' pour script
// has 0.06), rolling viscous damping 0.
inline material_table pouring_materials(double restitution = 0.0) {
  return material_table({{.youngs_modulus = youngs_modulus, .poisson_ratio = poisson_ratio}},
                        interaction(restitution, 0.0));
}

}  // namespace graindem::paper
