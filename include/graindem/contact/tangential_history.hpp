#pragma once
// Tangential slot: Mindlin-type spring with shear history and a Coulomb limit
// (LIGGGHTS `tangential history`, tangential_model_history.h). The stored
// shear displacement xi advances by the slip velocity each step and is
// projected onto the contact plane:
//   xi += u dt;  xi -= (xi . n) n;  F_s = -k_t xi
// The Coulomb limit is a policy:
//   coulomb::spring_only  LIGGGHTS 3.8.0: only the spring part is compared with
//                         mu |F_n|; the dashpot is added, uncapped, while sticking.
//   coulomb::total_force  the seed paper's corrected model: spring plus dashpot,
//                         F_t = -k_t xi - gamma_t u, is capped at mu |F_n|, and xi
//                         is rescaled by the same ratio (so it only shrinks).
#include <graindem/core/lanes.hpp>
#include <graindem/contact/slot.hpp>

namespace graindem {

namespace coulomb {
struct spring_only {};
struct total_force {};
}  // namespace coulomb

template <class Limit>
concept coulomb_limit = std::same_as<Limit, coulomb::spring_only> ||
                        std::same_as<Limit, coulomb::total_force>;

// The sliding friction coefficient mu of a pair of types (one struct for
// both limits, so their coefficients are interchangeable).
template <class T>
struct friction_coefficients {
  T friction;
};

template <class Limit = coulomb::spring_only>
struct tangential_history {
  static_assert(coulomb_limit<Limit>,
                "[graindem] tangential_history<Limit>: Limit must be coulomb::spring_only "
                "(LIGGGHTS 3.8.0) or coulomb::total_force (the corrected model)");
  using slot_kind = graindem::slot_kind::tangential;
  using limit = Limit;
  static constexpr const char* name = "tangential_history";
  static constexpr std::size_t history_size = 3;
  // the spring and dashpot are the normal slot's (as in LIGGGHTS)
  static constexpr contact_fields needs = contact_field::Fn | contact_field::kt | contact_field::gammat;
  struct params {};
  params p{};

  template <class T>
  using coefficients = friction_coefficients<T>;
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("friction", c.friction...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const { return {m.mixed(ti, tj).friction}; }

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T* shear) const {
    const vec3<T> en = c.en;
    if (c.update_history) {
      shear[0] += c.vtr.x * c.dt;
      shear[1] += c.vtr.y * c.dt;
      shear[2] += c.vtr.z * c.dt;
      const T rsht = shear[0] * en.x + shear[1] * en.y + shear[2] * en.z;
      shear[0] -= rsht * en.x;
      shear[1] -= rsht * en.y;
      shear[2] -= rsht * en.z;
    }
    const T kt = c.kt;
    const T friction_limit = k.friction * lanes::abs(c.Fn);
    vec3<T> Ft{-(kt * shear[0]), -(kt * shear[1]), -(kt * shear[2])};

    if constexpr (std::is_same_v<Limit, coulomb::spring_only>) {
      const T shrmag = lanes::sqrt(shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2]);
      const T Ft_shear = kt * shrmag;
      const auto sliding = Ft_shear > friction_limit;
      const auto moving = shrmag != T(0.0);
      const T ratio = friction_limit / Ft_shear;
      const vec3<T> slide{Ft.x * ratio, Ft.y * ratio, Ft.z * ratio};
      const vec3<T> stick{Ft.x - c.gammat * c.vtr.x, Ft.y - c.gammat * c.vtr.y,
                          Ft.z - c.gammat * c.vtr.z};
      const T zero(0.0);
      if (c.update_history) {
        const auto rescale = sliding && moving;
        shear[0] = lanes::select(rescale, -slide.x / kt, shear[0]);
        shear[1] = lanes::select(rescale, -slide.y / kt, shear[1]);
        shear[2] = lanes::select(rescale, -slide.z / kt, shear[2]);
      }
      Ft = {lanes::select(sliding, lanes::select(moving, slide.x, zero), stick.x),
            lanes::select(sliding, lanes::select(moving, slide.y, zero), stick.y),
            lanes::select(sliding, lanes::select(moving, slide.z, zero), stick.z)};
    } else {
      const vec3<T> damp{c.gammat * c.vtr.x, c.gammat * c.vtr.y, c.gammat * c.vtr.z};
      const vec3<T> total{Ft.x - damp.x, Ft.y - damp.y, Ft.z - damp.z};
      const T magnitude = norm(total);
      const auto sliding = magnitude > friction_limit;
      const T ratio = lanes::select(magnitude > T(0.0), friction_limit / magnitude, T(0.0));
      const vec3<T> capped{total.x * ratio, total.y * ratio, total.z * ratio};
      if (c.update_history) {
        // xi is rescaled by the ratio that capped the force (LIGGGHTS' rule
        // for its spring-only limit, applied to the total force), so a reset
        // can only take energy out of the spring. Setting xi so that spring
        // plus dashpot give the capped force next step (the rule of LAMMPS'
        // granular pair style) would load the spring with up to
        // (gamma_t u)^2 / (2 k_t) of energy no force supplied whenever
        // gamma_t |u| exceeds mu |F_n|, as early in an oblique impact.
        shear[0] = lanes::select(sliding, shear[0] * ratio, shear[0]);
        shear[1] = lanes::select(sliding, shear[1] * ratio, shear[1]);
        shear[2] = lanes::select(sliding, shear[2] * ratio, shear[2]);
      }
      Ft = {lanes::select(sliding, capped.x, total.x), lanes::select(sliding, capped.y, total.y),
            lanes::select(sliding, capped.z, total.z)};
    }

    c.force_i += Ft;
    const vec3<T> tor = cross(en, Ft);
    c.torque_i += vec3<T>{-c.cri * tor.x, -c.cri * tor.y, -c.cri * tor.z};
    if constexpr (!contact<T, K>::is_wall)
      c.torque_j += vec3<T>{-c.crj * tor.x, -c.crj * tor.y, -c.crj * tor.z};
  }
};

}  // namespace graindem
