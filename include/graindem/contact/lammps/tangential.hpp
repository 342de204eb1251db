#pragma once
// Tangential slots of LAMMPS' `pair_style granular` (lammps 20220106;
// docs/lammps_granular.md §2.8-2.10, §2.13). Unlike LIGGGHTS' model, the slip
// velocity takes the full radii as arms,
//   v_tr = v_t - (R_i w_i + R_j w_j) x n   (a wall: R_i w_i),
// and the model has a stiffness of its own, k_t (mindlin: k_t a), with the
// dashpot eta_t = x_gamma_t times the normal dashpot's coefficient:
//   linear_nohistory       F_t = -min(mu F_ncrit, eta_t |v_tr|) v_tr / |v_tr|
//   linear_history         xi += v_tr dt (rotated into the contact plane,
//   mindlin                  its length kept), F_t = -k_t xi - eta_t v_tr,
//   mindlin_rescale          capped at mu F_ncrit with xi reset to match;
//                          the rescale variants shrink xi with a as the
//                          contact unloads
//   mindlin/force,         the history is the elastic force itself:
//   mindlin_rescale/force    f += -k_t v_tr dt, F_t = f - eta_t v_tr
// The torque arms are R - d/2 for a pair and R at a wall, as LAMMPS. The
// cap's reset and the rescale act during a run's first (setup) evaluation
// too, as in LAMMPS. Each model with a stiffness provides k_t (after the
// a-scaling) and eta_t to the rolling slot, for `twisting marshall`.
#include <optional>

#include <graindem/core/lanes.hpp>
#include <graindem/contact/lammps/normal.hpp>
#include <graindem/contact/slot.hpp>

namespace graindem::lammps {

namespace tangential_model {
struct linear_nohistory {};
struct linear_history {};
struct mindlin {};
struct mindlin_rescale {};
struct mindlin_force {};
struct mindlin_rescale_force {};
}  // namespace tangential_model

template <class M>
concept tangential_model_tag =
    std::same_as<M, tangential_model::linear_nohistory> || std::same_as<M, tangential_model::linear_history> ||
    std::same_as<M, tangential_model::mindlin> || std::same_as<M, tangential_model::mindlin_rescale> ||
    std::same_as<M, tangential_model::mindlin_force> || std::same_as<M, tangential_model::mindlin_rescale_force>;

namespace detail {
template <class M>
constexpr const char* tangential_name() {
  using namespace tangential_model;
  if constexpr (std::is_same_v<M, linear_nohistory>) return "lammps.tangential_linear_nohistory";
  else if constexpr (std::is_same_v<M, linear_history>) return "lammps.tangential_linear_history";
  else if constexpr (std::is_same_v<M, mindlin>) return "lammps.tangential_mindlin";
  else if constexpr (std::is_same_v<M, mindlin_rescale>) return "lammps.tangential_mindlin_rescale";
  else if constexpr (std::is_same_v<M, mindlin_force>) return "lammps.tangential_mindlin/force";
  else return "lammps.tangential_mindlin_rescale/force";
}
inline constexpr double epsilon = 1e-10;  // LAMMPS' EPSILON

// LAMMPS' frame update of a stored vector h (3 values): the normal part is
// removed and the length restored, when the normal part is not negligible.
template <class T, class Test>
GRAINDEM_INLINE void rotate_into_plane(T* h, const vec3<T>& n, const Test& significant) {
  const T rsht = h[0] * n.x + h[1] * n.y + h[2] * n.z;
  const auto rotate = significant(rsht);
  if (lanes::any(rotate)) {
    const T shrmag = lanes::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    const T p0 = h[0] - rsht * n.x, p1 = h[1] - rsht * n.y, p2 = h[2] - rsht * n.z;
    const T prjmag = lanes::sqrt(p0 * p0 + p1 * p1 + p2 * p2);
    const T scalefac = lanes::select(prjmag > T(0.0), shrmag / prjmag, T(0.0));
    h[0] = lanes::select(rotate, p0 * scalefac, h[0]);
    h[1] = lanes::select(rotate, p1 * scalefac, h[1]);
    h[2] = lanes::select(rotate, p2 * scalefac, h[2]);
  }
}
}  // namespace detail

// The coefficients of every tangential model (one layout for all).
template <class T>
struct tangential_coefficients {
  T stiffness;      // t0
  T damping_ratio;  // t1
  T friction;       // t2: mu, the material's sliding friction
};

template <class Model>
struct tangential {
  static_assert(tangential_model_tag<Model>,
                "[graindem] lammps::tangential<Model>: Model must be lammps::tangential_model::linear_nohistory, "
                "linear_history, mindlin, mindlin_rescale, mindlin_force or mindlin_rescale_force");
  using slot_kind = graindem::slot_kind::tangential;
  static constexpr bool keeps_history = !std::is_same_v<Model, tangential_model::linear_nohistory>;
  static constexpr bool mindlin_scaled = std::is_same_v<Model, tangential_model::mindlin> ||
                                         std::is_same_v<Model, tangential_model::mindlin_rescale> ||
                                         std::is_same_v<Model, tangential_model::mindlin_force> ||
                                         std::is_same_v<Model, tangential_model::mindlin_rescale_force>;
  static constexpr bool rescaled = std::is_same_v<Model, tangential_model::mindlin_rescale> ||
                                   std::is_same_v<Model, tangential_model::mindlin_rescale_force>;
  static constexpr bool force_history = std::is_same_v<Model, tangential_model::mindlin_force> ||
                                        std::is_same_v<Model, tangential_model::mindlin_rescale_force>;
  static constexpr const char* name = detail::tangential_name<Model>();
  // xi (or the elastic force), then a of the previous step for the rescale variants
  static constexpr std::size_t history_size = keeps_history ? (rescaled ? 4 : 3) : 0;
  static constexpr contact_fields needs = contact_field::Fn | contact_field::damping_prefactor |
                                          (mindlin_scaled ? contact_field::contact_radius : contact_fields(0));
  // no stiffness without history: `twisting marshall` cannot follow linear_nohistory
  static constexpr contact_fields provides = keeps_history ? (contact_field::kt | contact_field::gammat) : 0;

  struct params {
    // k_t (LAMMPS' kt); unset for the mindlin models means LAMMPS' NULL, 8 G*
    // from the types' E and nu. linear_nohistory has none.
    std::optional<double> stiffness{};
    // x_gamma_t, the tangential dashpot as a multiple of the normal one.
    double damping_ratio = 0.0;
    // As LAMMPS' fix wall/gran: k_t for NULL is E/4 (2 - nu)(1 + nu) of the wall type.
    bool wall = false;
  };
  params p{};

  template <class T>
  using coefficients = tangential_coefficients<T>;
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("stiffness", c.stiffness...);
    f("damping_ratio", c.damping_ratio...);
    f("friction", c.friction...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    coefficients<double> k{};
    if constexpr (keeps_history) {
      if (p.stiffness) {
        detail::require_positive(name, "stiffness k_t", *p.stiffness);
        k.stiffness = *p.stiffness;
      } else if constexpr (mindlin_scaled) {
        if (p.wall) {
          const type_properties& w = m.type(tj);
          k.stiffness = w.youngs_modulus / 4 * (2 - w.poisson_ratio) * (1 + w.poisson_ratio);
        } else {
          const type_properties &a = m.type(ti), &b = m.type(tj);
          k.stiffness = 8 * detail::mix_stiffness_g(a.youngs_modulus, b.youngs_modulus, a.poisson_ratio,
                                                    b.poisson_ratio);
        }
      } else {
        throw configuration_error(graindem::message(
            name, ": needs its stiffness k_t (only the mindlin models derive it from the material, LAMMPS' NULL)"));
      }
    } else if (p.stiffness) {
      throw configuration_error(graindem::message(name, ": has no stiffness, but k_t = ", *p.stiffness,
                                                          " was given"));
    }
    detail::require_non_negative(name, "damping ratio x_gamma_t", p.damping_ratio);
    k.damping_ratio = p.damping_ratio;
    k.friction = m.mixed(ti, tj).friction;
    return k;
  }

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T* h) const {
    const vec3<T> n = c.en;
    vec3<T> wr;
    if constexpr (contact<T, K>::is_wall)
      wr = {c.radi * c.omega_i.x, c.radi * c.omega_i.y, c.radi * c.omega_i.z};
    else
      wr = {c.radi * c.omega_i.x + c.radj * c.omega_j.x, c.radi * c.omega_i.y + c.radj * c.omega_j.y,
            c.radi * c.omega_i.z + c.radj * c.omega_j.z};
    const vec3<T> vtr{c.vt.x - (n.z * wr.y - n.y * wr.z), c.vt.y - (n.x * wr.z - n.z * wr.x),
                      c.vt.z - (n.y * wr.x - n.x * wr.y)};
    const T Fscrit = k.friction * c.Fn;
    const T damp_t = k.damping_ratio * c.damping_prefactor;
    const T zero(0.0);
    vec3<T> fs;
    if constexpr (!keeps_history) {
      const T vrel = lanes::sqrt(vtr.x * vtr.x + vtr.y * vtr.y + vtr.z * vtr.z);
      const T f = damp_t * vrel;
      const T Ft = lanes::select(vrel != zero, lanes::select(Fscrit < f, Fscrit, f) / vrel, zero);
      fs = {-Ft * vtr.x, -Ft * vtr.y, -Ft * vtr.z};
    } else {
      T k_t = k.stiffness;
      if constexpr (mindlin_scaled) k_t = k_t * c.contact_radius;
      if constexpr (rescaled) {
        const T a = c.contact_radius;
        const auto shrink = a < h[3];
        if (lanes::any(shrink)) {
          const T factor = a / h[3];
          for (int q = 0; q < 3; ++q) h[q] = lanes::select(shrink, h[q] * factor, h[q]);
        }
      }
      if (c.update_history) {
        if constexpr (force_history)
          detail::rotate_into_plane(h, n, [&](const T& rsht) { return lanes::abs(rsht) > detail::epsilon * Fscrit; });
        else
          detail::rotate_into_plane(
              h, n, [&](const T& rsht) { return lanes::abs(rsht) * k_t > detail::epsilon * Fscrit; });
        if constexpr (force_history) {
          h[0] = h[0] - k_t * vtr.x * c.dt;
          h[1] = h[1] - k_t * vtr.y * c.dt;
          h[2] = h[2] - k_t * vtr.z * c.dt;
        } else {
          h[0] = h[0] + vtr.x * c.dt;
          h[1] = h[1] + vtr.y * c.dt;
          h[2] = h[2] + vtr.z * c.dt;
        }
        if constexpr (rescaled) h[3] = c.contact_radius;
      }
      if constexpr (force_history)
        fs = {h[0] - damp_t * vtr.x, h[1] - damp_t * vtr.y, h[2] - damp_t * vtr.z};
      else
        fs = {-k_t * h[0] - damp_t * vtr.x, -k_t * h[1] - damp_t * vtr.y, -k_t * h[2] - damp_t * vtr.z};
      const T fsmag = lanes::sqrt(fs.x * fs.x + fs.y * fs.y + fs.z * fs.z);
      const auto capped = fsmag > Fscrit;
      if (lanes::any(capped)) {
        const T shrmag = lanes::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        const auto reset = capped && (shrmag != zero);
        const auto cleared = capped && (shrmag == zero);
        const T fsv[3] = {fs.x, fs.y, fs.z};
        const T dv[3] = {vtr.x, vtr.y, vtr.z};
        for (int q = 0; q < 3; ++q) {
          T hq;
          if constexpr (force_history) hq = Fscrit * fsv[q] / fsmag + damp_t * dv[q];
          else hq = -1.0 / k_t * (Fscrit * fsv[q] / fsmag + damp_t * dv[q]);
          h[q] = lanes::select(reset, hq, h[q]);
        }
        const T ratio = Fscrit / fsmag;
        fs = {lanes::select(reset, fs.x * ratio, lanes::select(cleared, zero, fs.x)),
              lanes::select(reset, fs.y * ratio, lanes::select(cleared, zero, fs.y)),
              lanes::select(reset, fs.z * ratio, lanes::select(cleared, zero, fs.z))};
      }
      c.kt = k_t;
      c.gammat = damp_t;
    }
    c.force_i += fs;
    const vec3<T> tor{n.y * fs.z - n.z * fs.y, n.z * fs.x - n.x * fs.z, n.x * fs.y - n.y * fs.x};
    if constexpr (contact<T, K>::is_wall) {
      c.torque_i += vec3<T>{-c.radi * tor.x, -c.radi * tor.y, -c.radi * tor.z};
    } else {
      const T arm_i = c.radi - 0.5 * c.deltan, arm_j = c.radj - 0.5 * c.deltan;
      c.torque_i += vec3<T>{-arm_i * tor.x, -arm_i * tor.y, -arm_i * tor.z};
      c.torque_j += vec3<T>{-arm_j * tor.x, -arm_j * tor.y, -arm_j * tor.z};
    }
  }
};

}  // namespace graindem::lammps
