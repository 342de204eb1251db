#pragma once
// The one place a contact is filled in before its slots run: the scalar
// pair loop, the vectorised pair loop and the walls all build theirs here,
// so the slots see the same geometry and motion, computed in the same order
// (LIGGGHTS', for bit-for-bit agreement), whichever loop evaluates them.
#include <graindem/core/lanes.hpp>
#include <graindem/contact/contact.hpp>
#include <graindem/contact/kinematics.hpp>

namespace graindem {

// What a contact reads of each body.
template <class T>
struct contact_body {
  vec3<T> velocity;
  vec3<T> angular_velocity;
  T radius;
  T mass;
};

// Fills c. For a pair, delta = x_i - x_j (periodic image applied), r = |delta|
// and deltan = R_i + R_j - r; for a wall (K = particle_wall), delta runs from
// the wall to the centre of i, r = R_i - deltan, and j is the wall, at rest,
// whose radius and mass are not read. meff is m*, the other mass when one
// body is driven (infinitely massive), m_i at a wall.
template <class T, class K>
GRAINDEM_INLINE void build_contact(contact<T, K>& c, const vec3<T>& delta, const T& r, const T& deltan,
                                   const contact_body<T>& i, const contact_body<T>& j, const T& meff, double dt,
                                   bool update_history) {
  c.dt = dt;
  c.update_history = update_history;
  c.delta = delta;
  c.r = r;
  c.rinv = T(1.0) / r;
  c.en = {delta.x * c.rinv, delta.y * c.rinv, delta.z * c.rinv};
  c.deltan = deltan;
  c.radi = i.radius;
  c.mi = i.mass;
  c.meff = meff;
  c.omega_i = i.angular_velocity;
  if constexpr (contact<T, K>::is_wall) {
    c.reff = i.radius;
  } else {
    c.radj = j.radius;
    c.reff = i.radius * j.radius / (i.radius + j.radius);
    c.mj = j.mass;
    c.omega_j = j.angular_velocity;
  }
  contact_kinematics(c, i.velocity, j.velocity);
}

}  // namespace graindem
