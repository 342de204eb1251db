#pragma once
// Relative motion at a contact (LIGGGHTS surface_model_default.h):
//   v_n = (v_i - v_j) . n,  v_t = v_rel - v_n n,
//   c_i = R_i - d/2,  wr = (c_i w_i + c_j w_j) / r,
//   u = v_t - wr x delta   (= v_t - (c_i w_i + c_j w_j) x n)
// At a wall LIGGGHTS uses c = R - d/2 with d the overlap it measured, and then
// recomputes the overlap as R - r; both are kept exactly.
#include <graindem/core/lanes.hpp>
#include <graindem/contact/contact.hpp>

namespace graindem {

template <class T, class K>
GRAINDEM_INLINE void contact_kinematics(contact<T, K>& c, const vec3<T>& vi, const vec3<T>& vj) {
  const vec3<T> vr = vi - vj;
  const T vn = vr.x * c.en.x + vr.y * c.en.y + vr.z * c.en.z;
  const vec3<T> vt{vr.x - vn * c.en.x, vr.y - vn * c.en.y, vr.z - vn * c.en.z};
  if constexpr (contact<T, K>::is_wall) {
    c.cri = c.radi - 0.5 * c.deltan;
    c.wr = {c.cri * c.omega_i.x * c.rinv, c.cri * c.omega_i.y * c.rinv, c.cri * c.omega_i.z * c.rinv};
    c.deltan = c.radi - c.r;
  } else {
    c.cri = c.radi - 0.5 * c.deltan;
    c.crj = c.radj - 0.5 * c.deltan;
    c.wr = {(c.cri * c.omega_i.x + c.crj * c.omega_j.x) * c.rinv,
            (c.cri * c.omega_i.y + c.crj * c.omega_j.y) * c.rinv,
            (c.cri * c.omega_i.z + c.crj * c.omega_j.z) * c.rinv};
  }
  const vec3<T>& d = c.delta;
  c.vtr = {vt.x - (d.z * c.wr.y - d.y * c.wr.z), vt.y - (d.x * c.wr.z - d.z * c.wr.x),
           vt.z - (d.y * c.wr.x - d.x * c.wr.y)};
  c.vn = vn;
  c.vt = vt;
}

}  // namespace graindem
