#pragma once
// Prescribed motion of particle groups. A driven particle is not advanced by
// the integrator; its position and velocity follow the prescription, and in
// contacts it acts as infinitely massive (it is still felt by, and still
// feels, its neighbours: its force is computed and reported, not applied).
//   frozen                 fixed in place, v = w = 0 (LIGGGHTS `fix freeze`)
//   prescribed_velocity    x += v dt each step, v and w held
//   oscillation            x = x0 + A sin(2 pi f (t - t0)), v its derivative,
//                          w = 0, for the tapping floor and the virtual bender;
//                          after `duration` the particles stay where the
//                          motion ended, at rest
//   prescribed_trajectory  x = x0 + d(t - t0), v = d'(t - t0), w = 0, any
//                          user function (not storable in a checkpoint)
#include <functional>
#include <limits>
#include <variant>

#include <graindem/core/vec3.hpp>

namespace graindem {

struct frozen {};

struct prescribed_velocity {
  vec3d velocity{};
  vec3d angular_velocity{};
};

struct oscillation {
  vec3d amplitude{};   // [m]
  double frequency = 0;  // [Hz]
  double duration = std::numeric_limits<double>::infinity();  // [s]
};

struct prescribed_trajectory {
  // Displacement from the start position and its time derivative, as
  // functions of the time since the motion was prescribed.
  std::function<vec3d(double)> displacement;
  std::function<vec3d(double)> velocity;
};

using group_motion = std::variant<frozen, prescribed_velocity, oscillation, prescribed_trajectory>;

}  // namespace graindem
