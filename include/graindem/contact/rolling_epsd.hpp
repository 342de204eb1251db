#pragma once
// Rolling-resistance slots: elastic-plastic spring-dashpot (EPSD) models of
// Ai et al. (2011), as LIGGGHTS `rolling_friction epsd|epsd2|epsd3`.
// A spring torque M, stored in the global frame, accumulates the relative
// rolling rotation and is capped at full mobilisation:
//   W = w_i - w_j (pair) or (c/r) w_i (wall, LIGGGHTS' rule), twist removed
//       unless `torsion` is on;
//   M = M_old + k_r dt W;  if |M| > mu_r R* |F_n|: M scaled to that limit
//   else a dashpot C_r W is added (epsd, epsd3), C_r = eta_r 2 sqrt(I_r k_r),
//   I_r = 1.4 (m_i R_i^2)(m_j R_j^2)/(m_i R_i^2 + m_j R_j^2), or 1.4 m R^2 at a wall.
// Stiffness:  epsd  k_r = 2.25 k_n mu_r^2 R*^2   (the seed paper prints 2.55;
//                                                 LIGGGHTS computes 2.25)
//             epsd2 k_r = k_t R*^2, no dashpot
//             epsd3 k_r = k_rs k_n mu_r^2 R*^2, k_rs a parameter
// The torque acts as -M on i and +M on j.
#include <graindem/core/lanes.hpp>
#include <graindem/contact/slot.hpp>

namespace graindem {

namespace rolling_stiffness {
struct epsd {};
struct epsd2 {};
struct epsd3 {};
}  // namespace rolling_stiffness

// mu_r and eta_r of a pair of types, shared by the three stiffness rules.
template <class T>
struct rolling_coefficients {
  T rolling_friction;
  T rolling_damping;
};

template <class Stiffness>
struct rolling_spring_dashpot {
  using slot_kind = graindem::slot_kind::rolling;
  static constexpr const char* name = std::is_same_v<Stiffness, rolling_stiffness::epsd>    ? "epsd"
                                      : std::is_same_v<Stiffness, rolling_stiffness::epsd2> ? "epsd2"
                                                                                            : "epsd3";
  static constexpr std::size_t history_size = 3;
  static constexpr bool has_dashpot = !std::is_same_v<Stiffness, rolling_stiffness::epsd2>;
  // epsd and epsd3 scale k_n, epsd2 k_t; all are bounded by F_n
  static constexpr contact_fields needs =
      contact_field::Fn | (std::is_same_v<Stiffness, rolling_stiffness::epsd2> ? contact_field::kt : contact_field::kn);

  struct params {
    // Resist relative twisting about the normal as well (LIGGGHTS `torsionTorque on`).
    bool torsion = false;
    // k_rs, the rolling stiffness factor of epsd3 (LIGGGHTS coefficientRollingStiffness).
    double stiffness_factor = 0.0;
  };
  params p{};

  template <class T>
  using coefficients = rolling_coefficients<T>;
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("rolling_friction", c.rolling_friction...);
    f("rolling_damping", c.rolling_damping...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    const mixed_properties& k = m.mixed(ti, tj);
    return {k.rolling_friction, k.rolling_damping};
  }

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T* hist) const {
    T r_inertia;
    vec3<T> w;
    if constexpr (contact<T, K>::is_wall) {
      w = c.wr;
      r_inertia = 1.4 * c.mi * c.reff * c.reff;
    } else {
      w = c.omega_i - c.omega_j;
      const T red_i = c.mi * c.radi * c.radi;
      const T red_j = c.mj * c.radj * c.radj;
      r_inertia = 1.4 * red_i * red_j / (red_i + red_j);
    }
    vec3<T> w_roll = w;
    if (!p.torsion) {
      const T w_dot_n = w.x * c.en.x + w.y * c.en.y + w.z * c.en.z;
      w_roll = {w.x - c.en.x * w_dot_n, w.y - c.en.y * w_dot_n, w.z - c.en.z * w_dot_n};
    }
    const T rmu = k.rolling_friction;
    const T reff = c.reff;
    T kr;
    if constexpr (std::is_same_v<Stiffness, rolling_stiffness::epsd>)
      kr = 2.25 * c.kn * rmu * rmu * reff * reff;
    else if constexpr (std::is_same_v<Stiffness, rolling_stiffness::epsd2>)
      kr = c.kt * reff * reff;
    else
      kr = p.stiffness_factor * c.kn * rmu * rmu * reff * reff;

    const T dtkr = c.dt * kr;
    vec3<T> M{hist[0] + w_roll.x * dtkr, hist[1] + w_roll.y * dtkr, hist[2] + w_roll.z * dtkr};
    const T magnitude = norm(M);
    const T limit = lanes::abs(c.Fn) * reff * rmu;
    const auto mobilised = magnitude > limit;
    const T factor = limit / magnitude;
    M = {lanes::select(mobilised, M.x * factor, M.x), lanes::select(mobilised, M.y * factor, M.y),
         lanes::select(mobilised, M.z * factor, M.z)};
    if (c.update_history) {
      hist[0] = M.x;
      hist[1] = M.y;
      hist[2] = M.z;
    }
    if constexpr (has_dashpot) {
      const T r_coef = k.rolling_damping * 2.0 * lanes::sqrt(r_inertia * kr);
      const T zero(0.0);
      M = {M.x + lanes::select(mobilised, zero, r_coef * w_roll.x),
           M.y + lanes::select(mobilised, zero, r_coef * w_roll.y),
           M.z + lanes::select(mobilised, zero, r_coef * w_roll.z)};
    }
    c.torque_i -= M;
    if constexpr (!contact<T, K>::is_wall) c.torque_j += M;
  }
};

using epsd = rolling_spring_dashpot<rolling_stiffness::epsd>;
using epsd2 = rolling_spring_dashpot<rolling_stiffness::epsd2>;
using epsd3 = rolling_spring_dashpot<rolling_stiffness::epsd3>;

}  // namespace graindem
