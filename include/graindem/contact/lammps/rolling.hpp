#pragma once
// The rolling and twisting resistance of LAMMPS' `pair_style granular`
// (lammps 20220106; docs/lammps_granular.md §2.11-2.13), one slot in
// graindem's rolling position since LAMMPS applies both after friction:
//   rolling sds      a spring-dashpot-slider on the rolling displacement,
//                    v_rl = R* (w_i - w_j) x n, pseudo-force f_r capped at
//                    mu_r F_ncrit, torque R* n x f_r (equal and opposite)
//   twisting sds     the same on the twist angle (w_i - w_j) . n, with k_tw,
//                    gamma_tw, mu_tw given
//   twisting marshall  k_tw = k_t a^2 / 2, gamma_tw = eta_t a^2 / 2,
//                    mu_tw = 2/3 a mu, from the tangential slot's k_t and eta_t
// mu_r and mu are the material's rolling and sliding friction. A wall uses
// its particle's spin alone. The caps reset the history during a run's first
// (setup) evaluation too, as in LAMMPS.
#include <graindem/core/lanes.hpp>
#include <graindem/contact/lammps/normal.hpp>
#include <graindem/contact/lammps/tangential.hpp>
#include <graindem/contact/slot.hpp>

namespace graindem::lammps {

namespace rolling_model {
struct none {};
struct sds {};
}  // namespace rolling_model
namespace twisting_model {
struct none {};
struct marshall {};
struct sds {};
}  // namespace twisting_model

namespace detail {
template <class R, class W>
constexpr const char* roll_twist_name() {
  constexpr bool rs = std::is_same_v<R, rolling_model::sds>;
  if constexpr (std::is_same_v<W, twisting_model::none>) return rs ? "lammps.rolling_sds" : "lammps.rolling_none";
  else if constexpr (std::is_same_v<W, twisting_model::marshall>)
    return rs ? "lammps.rolling_sds+twisting_marshall" : "lammps.twisting_marshall";
  else return rs ? "lammps.rolling_sds+twisting_sds" : "lammps.twisting_sds";
}
}  // namespace detail

// The coefficients of every rolling and twisting model (one layout for all).
template <class T>
struct roll_twist_coefficients {
  T rolling_stiffness, rolling_damping, rolling_friction;
  T twisting_stiffness, twisting_damping, twisting_friction;  // marshall: mu_tw's mu
};

template <class Rolling, class Twisting = twisting_model::none>
struct roll_twist {
  static_assert(std::is_same_v<Rolling, rolling_model::none> || std::is_same_v<Rolling, rolling_model::sds>,
                "[graindem] lammps::roll_twist<Rolling, Twisting>: Rolling must be lammps::rolling_model::none or sds");
  static_assert(std::is_same_v<Twisting, twisting_model::none> || std::is_same_v<Twisting, twisting_model::marshall> ||
                    std::is_same_v<Twisting, twisting_model::sds>,
                "[graindem] lammps::roll_twist<Rolling, Twisting>: Twisting must be lammps::twisting_model::none, "
                "marshall or sds");
  using slot_kind = graindem::slot_kind::rolling;
  static constexpr bool rolls = std::is_same_v<Rolling, rolling_model::sds>;
  static constexpr bool twists = !std::is_same_v<Twisting, twisting_model::none>;
  static constexpr bool marshall = std::is_same_v<Twisting, twisting_model::marshall>;
  static constexpr const char* name = detail::roll_twist_name<Rolling, Twisting>();
  // the rolling displacement (3), then the twist angle (1)
  static constexpr std::size_t history_size = (rolls ? 3 : 0) + (twists ? 1 : 0);
  static constexpr contact_fields needs =
      contact_field::Fn |
      (marshall ? (contact_field::kt | contact_field::gammat | contact_field::contact_radius) : contact_fields(0));

  struct params {
    double rolling_stiffness = 0.0;   // k_roll (rolling sds)
    double rolling_damping = 0.0;     // gamma_roll
    double twisting_stiffness = 0.0;  // k_tw (twisting sds)
    double twisting_damping = 0.0;    // gamma_tw
    double twisting_friction = 0.0;   // mu_tw
  };
  params p{};

  template <class T>
  using coefficients = roll_twist_coefficients<T>;
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("rolling_stiffness", c.rolling_stiffness...);
    f("rolling_damping", c.rolling_damping...);
    f("rolling_friction", c.rolling_friction...);
    f("twisting_stiffness", c.twisting_stiffness...);
    f("twisting_damping", c.twisting_damping...);
    f("twisting_friction", c.twisting_friction...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    coefficients<double> k{};
    const mixed_properties& x = m.mixed(ti, tj);
    if constexpr (rolls) {
      detail::require_positive(name, "rolling stiffness k_roll", p.rolling_stiffness);
      detail::require_non_negative(name, "rolling damping gamma_roll", p.rolling_damping);
      k = {p.rolling_stiffness, p.rolling_damping, x.rolling_friction, 0, 0, 0};
    }
    if constexpr (std::is_same_v<Twisting, twisting_model::sds>) {
      detail::require_positive(name, "twisting stiffness k_tw", p.twisting_stiffness);
      detail::require_non_negative(name, "twisting damping gamma_tw", p.twisting_damping);
      detail::require_non_negative(name, "twisting friction mu_tw", p.twisting_friction);
      k.twisting_stiffness = p.twisting_stiffness;
      k.twisting_damping = p.twisting_damping;
      k.twisting_friction = p.twisting_friction;
    } else if constexpr (marshall) {
      k.twisting_friction = x.friction;
    }
    return k;
  }

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T* h) const {
    if constexpr (rolls || twists) {
      const vec3<T> n = c.en;
      const vec3<T> rr = contact<T, K>::is_wall ? c.omega_i
                                                : vec3<T>{c.omega_i.x - c.omega_j.x, c.omega_i.y - c.omega_j.y,
                                                          c.omega_i.z - c.omega_j.z};
      const T Fncrit = c.Fn;
      const T zero(0.0);
      vec3<T> torroll{};
      if constexpr (rolls) {
        const vec3<T> vrl{c.reff * (rr.y * n.z - rr.z * n.y), c.reff * (rr.z * n.x - rr.x * n.z),
                          c.reff * (rr.x * n.y - rr.y * n.x)};
        const T k_roll = k.rolling_stiffness, damp_roll = k.rolling_damping;
        const T Frcrit = k.rolling_friction * Fncrit;
        if (c.update_history) {
          detail::rotate_into_plane(
              h, n, [&](const T& d) { return lanes::abs(d) * k_roll > detail::epsilon * Frcrit; });
          h[0] = h[0] + vrl.x * c.dt;
          h[1] = h[1] + vrl.y * c.dt;
          h[2] = h[2] + vrl.z * c.dt;
        }
        vec3<T> fr{-k_roll * h[0] - damp_roll * vrl.x, -k_roll * h[1] - damp_roll * vrl.y,
                   -k_roll * h[2] - damp_roll * vrl.z};
        const T frmag = lanes::sqrt(fr.x * fr.x + fr.y * fr.y + fr.z * fr.z);
        const auto capped = frmag > Frcrit;
        if (lanes::any(capped)) {
          const T rollmag = lanes::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
          const auto reset = capped && (rollmag != zero);
          const auto cleared = capped && (rollmag == zero);
          const T frv[3] = {fr.x, fr.y, fr.z};
          const T dv[3] = {vrl.x, vrl.y, vrl.z};
          for (int q = 0; q < 3; ++q)
            h[q] = lanes::select(reset, -1.0 / k_roll * (Frcrit * frv[q] / frmag + damp_roll * dv[q]), h[q]);
          const T ratio = Frcrit / frmag;
          fr = {lanes::select(reset, fr.x * ratio, lanes::select(cleared, zero, fr.x)),
                lanes::select(reset, fr.y * ratio, lanes::select(cleared, zero, fr.y)),
                lanes::select(reset, fr.z * ratio, lanes::select(cleared, zero, fr.z))};
        }
        torroll = {c.reff * (n.y * fr.z - n.z * fr.y), c.reff * (n.z * fr.x - n.x * fr.z),
                   c.reff * (n.x * fr.y - n.y * fr.x)};
      }
      if constexpr (twists) {
        T* hw = h + (rolls ? 3 : 0);
        const T magtwist = rr.x * n.x + rr.y * n.y + rr.z * n.z;
        T k_tw, d_tw, mu_tw;
        if constexpr (marshall) {
          const T a = c.contact_radius;
          k_tw = 0.5 * c.kt * a * a;
          d_tw = 0.5 * c.gammat * a * a;
          mu_tw = 2.0 / 3.0 * a * k.twisting_friction;
        } else {
          k_tw = k.twisting_stiffness;
          d_tw = k.twisting_damping;
          mu_tw = k.twisting_friction;
        }
        if (c.update_history) hw[0] = hw[0] + magtwist * c.dt;
        T M = -k_tw * hw[0] - d_tw * magtwist;
        const T sgn = lanes::select(magtwist > zero, T(1.0), lanes::select(magtwist < zero, T(-1.0), zero));
        const T Mtcrit = mu_tw * Fncrit;
        const auto capped = lanes::abs(M) > Mtcrit;
        hw[0] = lanes::select(capped, 1.0 / k_tw * (Mtcrit * sgn - d_tw * magtwist), hw[0]);
        M = lanes::select(capped, -Mtcrit * sgn, M);
        const vec3<T> tortwist{M * n.x, M * n.y, M * n.z};
        c.torque_i += tortwist;
        if constexpr (!contact<T, K>::is_wall) c.torque_j += vec3<T>{-tortwist.x, -tortwist.y, -tortwist.z};
      }
      if constexpr (rolls) {
        c.torque_i += torroll;
        if constexpr (!contact<T, K>::is_wall) c.torque_j += vec3<T>{-torroll.x, -torroll.y, -torroll.z};
      }
    }
  }
};

}  // namespace graindem::lammps
