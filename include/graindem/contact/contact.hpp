#pragma once
// The state of one contact while its forces are evaluated: geometry and
// kinematics filled in by the force loop, stiffnesses and the normal force
// filled in by the normal slot, and the force and torques every slot adds to.
// T is double, or an xsimd batch holding several contacts at once.
#include <type_traits>

#include <graindem/core/vec3.hpp>

namespace graindem {

// Which two bodies touch: two particles, or a particle and a wall.
struct particle_pair {};
struct particle_wall {};

template <class T, class Kind = particle_pair>
struct contact {
  static constexpr bool is_wall = std::is_same_v<Kind, particle_wall>;

  // Geometry and kinematics are set by the force loop before the slots run;
  // they are left uninitialised here because a vectorised loop builds one
  // contact per batch and clearing it would cost more than the slots.
  // ---- geometry ----
  vec3<T> delta;    // x_i - x_j, or (wall) from the wall to the centre of i
  vec3<T> en;       // unit normal pointing towards i
  T r;              // centre distance, or (wall) distance of the centre from the wall
  T rinv;           // 1 / r
  T deltan;         // overlap, positive in contact
  T radi, radj;
  T reff;           // R* = R_i R_j / (R_i + R_j), or R_i at a wall
  T meff;           // m* = m_i m_j / (m_i + m_j); the other mass if one is driven
  T mi, mj;
  vec3<T> omega_i, omega_j;

  // ---- kinematics ----
  T vn;             // normal relative velocity (negative while approaching)
  vec3<T> vt;       // tangential relative velocity of the centres, v_rel - v_n n
  vec3<T> vtr;      // tangential slip velocity at the contact point (LIGGGHTS' arms, below)
  vec3<T> wr;       // (c_i w_i + c_j w_j) / r, the rotational part of the slip
  T cri, crj;       // contact arms R - deltan/2

  // ---- set by the normal slot (zero if there is none); a tangential slot
  // may set kt and gammat for the rolling slot after it ----
  T Fn{};           // normal force magnitude used by friction and rolling limits
  T kn{}, kt{};     // normal and tangential stiffness
  T gamman{}, gammat{};
  T contact_radius{};     // a, the radius of the contact patch (LAMMPS' normal models)
  T damping_prefactor{};  // the normal dashpot's coefficient of v_n (LAMMPS' damping models)

  // ---- accumulated by the slots ----
  vec3<T> force_i{};   // force on i (j receives the opposite)
  vec3<T> torque_i{};
  vec3<T> torque_j{};

  // ---- step context ----
  double dt = 0;
  bool update_history = true;  // false during the setup evaluation of a run
};

}  // namespace graindem
