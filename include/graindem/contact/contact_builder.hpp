#pragma once
// The one place a contact is filled in before its slots run: the scalar
// pair loop, the vectorised pair loop and the walls all build theirs here,
// so the slots see the same geometry and motion, computed in the same order
// (LIGGGHTS', for bit-for-bit agreement), whichever loop evaluates them.
#include <array>

#include <graindem/core/lanes.hpp>
#include <graindem/contact/contact.hpp>
#include <graindem/contact/kinematics.hpp>

namespace graindem {

// A body's motion as a contact reads it: velocity, then angular velocity.
template <class T>
using body_motion = std::array<T, 6>;

// Fills c. For a pair, delta = x_i - x_j (periodic image applied), r = |delta|
// and deltan = R_i + R_j - r; for a wall (K = particle_wall), delta runs from
// the wall to the centre of i, r = R_i - deltan, and j is the wall, at rest
// (radj, mj and uj are not read). meff is m*, the other mass when one body
// is driven (infinitely massive), m_i at a wall. The motions are read where
// they are used: vectors built from them up front would stay live across the
// whole fill and cost the vectorised pair loop 2 % (measured).
template <class T, class K>
GRAINDEM_INLINE void build_contact(contact<T, K>& c, const vec3<T>& delta, const T& r, const T& deltan,
                                   const T& radi, const T& radj, const T& mi, const T& mj, const T& meff,
                                   const body_motion<T>& ui, const body_motion<T>& uj, double dt,
                                   bool update_history) {
  c.dt = dt;
  c.update_history = update_history;
  c.delta = delta;
  c.r = r;
  c.rinv = T(1.0) / r;
  c.en = {delta.x * c.rinv, delta.y * c.rinv, delta.z * c.rinv};
  c.deltan = deltan;
  c.radi = radi;
  if constexpr (contact<T, K>::is_wall) {
    c.reff = radi;
  } else {
    c.radj = radj;
    c.reff = radi * radj / (radi + radj);
  }
  c.mi = mi;
  if constexpr (!contact<T, K>::is_wall) c.mj = mj;
  c.meff = meff;
  c.omega_i = {ui[3], ui[4], ui[5]};
  if constexpr (!contact<T, K>::is_wall) c.omega_j = {uj[3], uj[4], uj[5]};
  contact_kinematics(c, vec3<T>{ui[0], ui[1], ui[2]}, vec3<T>{uj[0], uj[1], uj[2]});
}

}  // namespace graindem
