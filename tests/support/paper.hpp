#pragma once
// The seed paper's material (Table "SSDEM parameters for the 3D channel"),
// shared by the tests.
#include <graindem/material/material_table.hpp>

namespace graindem::test {

inline constexpr double radius = 1.25e-3;   // m
inline constexpr double density = 2500;     // kg/m^3

inline interaction_properties paper_interaction(double restitution = 0.5) {
  return {.restitution = restitution, .friction = 1.0, .rolling_friction = 0.8,
          .rolling_damping = 2.0, .cohesion_energy_density = 1000.0};
}

inline material_table paper_materials(double restitution = 0.5) {
  return material_table({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}}, paper_interaction(restitution));
}

}  // namespace graindem::test
