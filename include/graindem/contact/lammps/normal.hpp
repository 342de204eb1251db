#pragma once
// Normal slots of LAMMPS' `pair_style granular` (Debian's lammps 20220106,
// pair_granular.cpp; docs/lammps_granular.md §2.5-2.7, §2.9): the elastic
// force F_ne of a model, a damping model's dashpot and the critical force
// that bounds friction, rolling and twisting:
//   a = sqrt(R* d)                 (the contact radius)
//   hooke           F_ne = k_n d                  knfac = k_n
//   hertz           F_ne = k_n d a                knfac = k_n a
//   hertz/material  as hertz, k_n = 4/3 E*        (E* mixed from the types' E and nu)
//   dmt             as hertz/material, F_ne -= 4 pi gamma R*
//   jkr             a from JKR's quartic (E = 3/4 k_n), knfac = k_n a,
//                   F_ne = knfac a^2 / R* - 2 pi a^2 sqrt(4 gamma E / (pi a));
//                   once touching it holds on past contact, to the pull-off
//                   gap |delta_po| = 2 sqrt(pi gamma a_0 / E) - a_0^2 / R*,
//                   a_0 = (9 pi gamma R*^2 / (4 E))^(1/3) (a pair not yet
//                   touching feels nothing before it overlaps)
//   damping: F_damp = -eta_n D v_n with D = 1 (velocity), m* (mass_velocity),
//            a m* (viscoelastic, LAMMPS' default), sqrt(m* knfac) (tsuji, eta_n
//            then the alpha of the restitution e given as the damping)
//   F_n = F_ne + F_damp, clipped at 0 with limit_damping
//   F_ncrit = |F_n|, or |F_ne + 2 F_po| for dmt (F_po = 4 pi gamma R*) and
//   jkr (F_po = 3 pi gamma R*)
// The slot provides F_ncrit as Fn, knfac as kn, a and the dashpot's
// coefficient eta_n D, which LAMMPS' tangential models scale.
// Expressions are evaluated in LAMMPS' order (tests/test_lammps.cpp compares
// trajectories with Debian's lmp). Two LAMMPS quirks are not reproduced: a
// pair of different types without its own pair_coeff gets LAMMPS' intended
// mixing here (E* from both types' E and nu), not the Hooke fallback its
// uninitialised model flags give (§1.4, Q2); and DMT's friction bound uses
// its pull-off force, where LAMMPS 20220106 reads an unassigned variable (Q1;
// `critical_force_without_pulloff` gives the reading of it as 0).
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include <graindem/core/error.hpp>
#include <graindem/core/lanes.hpp>
#include <graindem/contact/slot.hpp>

namespace graindem::lammps {

namespace normal_model {
struct hooke {};
struct hertz {};
struct hertz_material {};
struct dmt {};
struct jkr {};
}  // namespace normal_model

namespace damping_model {
struct velocity {};
struct mass_velocity {};
struct viscoelastic {};
struct tsuji {};
}  // namespace damping_model

namespace detail {
inline constexpr double pi = 3.14159265358979323846;  // LAMMPS' MY_PI

// E* and G* as LAMMPS' mix_stiffnessE / mix_stiffnessG (pair_granular.cpp).
inline double mix_stiffness_e(double Ei, double Ej, double nui, double nuj) {
  return 1 / ((1 - nui * nui) / Ei + (1 - nuj * nuj) / Ej);
}
inline double mix_stiffness_g(double Ei, double Ej, double nui, double nuj) {
  return 1 / ((2 * (2 - nui) * (1 + nui) / Ei) + (2 * (2 - nuj) * (1 + nuj) / Ej));
}
// MathSpecial::powint, repeated squaring.
inline double powint(double x, int n) {
  if (x == 0.0) return 0.0;
  int nn = n > 0 ? n : -n;
  double ww = x, yy = 1.0;
  for (; nn != 0; nn >>= 1, ww *= ww)
    if (nn & 1) yy *= ww;
  return n > 0 ? yy : 1.0 / yy;
}
// The Tsuji damping's alpha of a restitution e (pair_granular.cpp's fit).
inline double tsuji_alpha(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * (e * e) - 22.348 * (e * e * e) + 27.467 * powint(e, 4) -
         18.022 * powint(e, 5) + 4.8218 * powint(e, 6);
}
// The same fit as fix wall/gran evaluates it, with the C library's pow.
inline double tsuji_alpha_wall(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * std::pow(e, 2) - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}
inline void require_positive(const char* slot, const char* what, double v) {
  if (!(v > 0) || !std::isfinite(v))
    throw configuration_error(graindem::message(slot, ": ", what, " ", v, " must be positive and finite"));
}
inline void require_non_negative(const char* slot, const char* what, double v) {
  if (!(v >= 0) || !std::isfinite(v))
    throw configuration_error(graindem::message(slot, ": ", what, " ", v, " must be non-negative and finite"));
}

template <class Model>
constexpr const char* normal_name() {
  if constexpr (std::is_same_v<Model, normal_model::hooke>) return "hooke";
  else if constexpr (std::is_same_v<Model, normal_model::hertz>) return "hertz";
  else if constexpr (std::is_same_v<Model, normal_model::hertz_material>) return "hertz/material";
  else if constexpr (std::is_same_v<Model, normal_model::dmt>) return "dmt";
  else return "jkr";
}
template <class Damping>
constexpr const char* damping_name() {
  if constexpr (std::is_same_v<Damping, damping_model::velocity>) return "velocity";
  else if constexpr (std::is_same_v<Damping, damping_model::mass_velocity>) return "mass_velocity";
  else if constexpr (std::is_same_v<Damping, damping_model::viscoelastic>) return "viscoelastic";
  else return "tsuji";
}
template <class Model, class Damping>
struct normal_slot_name {
  static constexpr auto make() {
    constexpr std::string_view a = "lammps.", b = normal_name<Model>(), c = "+damping_", d = damping_name<Damping>();
    std::array<char, a.size() + b.size() + c.size() + d.size() + 1> s{};
    std::size_t k = 0;
    for (std::string_view v : {a, b, c, d})
      for (char ch : v) s[k++] = ch;
    return s;
  }
  static constexpr auto value = make();
};
}  // namespace detail

// The coefficients of every normal model (one struct, so a model chosen at
// run time among them has one layout).
template <class T>
struct normal_coefficients {
  T stiffness;       // LAMMPS' n0: k_n, or 4/3 E*
  T damping;         // n1: eta_n, or alpha(e) for tsuji
  T surface_energy;  // n3: gamma (dmt, jkr)
};

template <class M>
concept normal_model_tag = std::same_as<M, normal_model::hooke> || std::same_as<M, normal_model::hertz> ||
                           std::same_as<M, normal_model::hertz_material> || std::same_as<M, normal_model::dmt> ||
                           std::same_as<M, normal_model::jkr>;
template <class D>
concept damping_model_tag = std::same_as<D, damping_model::velocity> || std::same_as<D, damping_model::mass_velocity> ||
                            std::same_as<D, damping_model::viscoelastic> || std::same_as<D, damping_model::tsuji>;

template <class Model, class Damping = damping_model::viscoelastic>
struct normal {
  static_assert(normal_model_tag<Model>,
                "[graindem] lammps::normal<Model, Damping>: Model must be lammps::normal_model::hooke, hertz, "
                "hertz_material, dmt or jkr");
  static_assert(damping_model_tag<Damping>,
                "[graindem] lammps::normal<Model, Damping>: Damping must be lammps::damping_model::velocity, "
                "mass_velocity, viscoelastic or tsuji");
  using slot_kind = graindem::slot_kind::normal;
  static constexpr bool jkr = std::is_same_v<Model, normal_model::jkr>;
  static constexpr bool adhesive = jkr || std::is_same_v<Model, normal_model::dmt>;
  static constexpr bool material = adhesive || std::is_same_v<Model, normal_model::hertz_material>;
  // JKR holds on past contact, to its pull-off gap (see contact/slot.hpp)
  static constexpr bool beyond_contact = jkr;
  static constexpr const char* name = detail::normal_slot_name<Model, Damping>::value.data();
  // jkr: whether the pair touched (LAMMPS' touch flag)
  static constexpr std::size_t history_size = jkr ? 1 : 0;
  static constexpr contact_fields provides =
      contact_field::Fn | contact_field::kn | contact_field::contact_radius | contact_field::damping_prefactor;

  struct params {
    // k_n of hooke and hertz (LAMMPS' `hooke kn damp`, `hertz kn damp`);
    // hertz/material and dmt take 4/3 E* from the types' E and nu instead.
    double stiffness = 0.0;
    // eta_n, the damping argument; for tsuji the restitution e, converted to
    // LAMMPS' alpha(e).
    double damping = 0.0;
    // gamma, the surface energy of dmt and jkr [J/m^2].
    double surface_energy = 0.0;
    // F_n clipped at zero (LAMMPS `limit_damping`).
    bool limit_damping = false;
    // dmt: bound friction, rolling and twisting by |F_ne| instead of
    // |F_ne + 2 F_po|: LAMMPS 20220106's DMT branch reads a pull-off variable
    // it never assigns, and in some runs that reads as 0 (in others not: its
    // output varies between runs; docs/lammps_models.md, Q1).
    bool critical_force_without_pulloff = false;
    // The coefficients as LAMMPS' fix wall/gran computes them, for a law that
    // serves a wall: k_n = 4/3 E / (2 (1 - nu)) from the wall type's E and nu
    // (the pair has E / (2 (1 - nu^2))), its own 4/3 and pow in tsuji's alpha.
    bool wall = false;
  };
  params p{};

  template <class T>
  using coefficients = normal_coefficients<T>;
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("stiffness", c.stiffness...);
    f("damping", c.damping...);
    f("surface_energy", c.surface_energy...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    coefficients<double> k{};
    if constexpr (material) {
      if (p.wall) {
        const type_properties& w = m.type(tj);
        k.stiffness = w.youngs_modulus / (2 * (1 - w.poisson_ratio)) * 1.333333333333333;
      } else {
        const type_properties &a = m.type(ti), &b = m.type(tj);
        k.stiffness = 4.0 / 3.0 * detail::mix_stiffness_e(a.youngs_modulus, b.youngs_modulus, a.poisson_ratio,
                                                          b.poisson_ratio);
      }
    } else {
      detail::require_positive(name, "stiffness k_n", p.stiffness);
      k.stiffness = p.stiffness;
    }
    detail::require_non_negative(name, std::is_same_v<Damping, damping_model::tsuji> ? "restitution" : "damping",
                                 p.damping);
    if constexpr (std::is_same_v<Damping, damping_model::tsuji>) {
      if (p.damping > 1)
        throw configuration_error(graindem::message(name, ": restitution ", p.damping, " must be in [0, 1]"));
      k.damping = p.wall ? detail::tsuji_alpha_wall(p.damping) : detail::tsuji_alpha(p.damping);
    } else {
      k.damping = p.damping;
    }
    if constexpr (adhesive) {
      if constexpr (jkr) detail::require_positive(name, "surface energy", p.surface_energy);
      else detail::require_non_negative(name, "surface energy", p.surface_energy);
      k.surface_energy = p.surface_energy;
    }
    return k;
  }

  // jkr: the gap beyond touching at which a touching pair lets go, for R*
  // (the pair search and the walls reach that far). With `wall`, LAMMPS'
  // fix wall/gran's own pull-off, which takes R in place of R^2 (Q7).
  double reach(const coefficients<double>& k, double reff) const {
    if constexpr (jkr) {
      const double E = k.stiffness * 0.75, coh = k.surface_energy;
      if (p.wall) return std::max(0.0, wall_pulloff(E, coh, reff));
      const double a0 = std::cbrt(9.0 * detail::pi * coh * (reff * reff) / (4 * E));
      return std::max(0.0, -(a0 * a0 / reff - 2 * std::sqrt(detail::pi * coh * a0 / E)));
    } else {
      return 0.0;
    }
  }

  // jkr: whether the contact acts: a pair that touched last step holds on to
  // its pull-off distance, one that did not only once it overlaps (LAMMPS'
  // test, on r^2 as LAMMPS writes it; at a wall `<=`, as fix wall/gran).
  template <class T, class K>
  GRAINDEM_INLINE auto acts(const contact<T, K>& c, const coefficients<T>& k, const T* h) const {
    const vec3<T>& d = c.delta;
    const T rsq = d.x * d.x + d.y * d.y + d.z * d.z;
    const T E = k.stiffness * 0.75, coh = k.surface_energy;
    const auto touched = h[0] != T(0.0);
    if constexpr (contact<T, K>::is_wall) {
      const T R = c.radi;
      T reach_r;
      if (p.wall) {
        reach_r = R + wall_pulloff(E, coh, R);
      } else {
        const T R2 = R * R;
        const T a0 = lanes::cbrt(9.0 * detail::pi * coh * R2 / (4 * E));
        reach_r = R - (a0 * a0 / R - 2 * lanes::sqrt(detail::pi * coh * a0 / E));
      }
      return (touched && rsq <= reach_r * reach_r) || (!touched && rsq <= R * R);
    } else {
      const T radsum = c.radi + c.radj;
      const T R2 = c.reff * c.reff;
      const T a0 = lanes::cbrt(9.0 * detail::pi * coh * R2 / (4 * E));
      const T dist_pulloff = radsum - (a0 * a0 / c.reff - 2 * lanes::sqrt(detail::pi * coh * a0 / E));
      return (touched && rsq < dist_pulloff * dist_pulloff) || (!touched && rsq < radsum * radsum);
    }
  }

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T* h) const {
    const T delta = c.deltan;
    const T dR = delta * c.reff;
    T knfac = k.stiffness;
    T Fne;
    T a;
    [[maybe_unused]] T pulloff{};
    if constexpr (jkr) {
      h[0] = T(1.0);
      constexpr double PI27SQ = 266.47931882941264802866, THREEROOT3 = 5.19615242270663202362,
                       SIXROOT6 = 14.69693845669906728801, INVROOT6 = 0.40824829046386307274;
      const T zero(0.0);
      const auto max0 = [&](const T& x) { return lanes::select(zero > x, zero, x); };
      const T E = k.stiffness * 0.75, coh = k.surface_energy;
      const T R2 = c.reff * c.reff;
      const T dR2 = dR * dR;
      const T t0 = coh * coh * R2 * R2 * E;
      const T t1 = PI27SQ * t0;
      const T t2 = 8 * dR * dR2 * E * E * E;
      const T t3 = 4 * dR2 * E;
      const T s1 = max0(t0 * (t1 + 2 * t2));
      const T t4 = lanes::cbrt(t1 + t2 + THREEROOT3 * detail::pi * lanes::sqrt(s1));
      const T t5 = t3 / t4 + t4 / E;
      const T t6 = lanes::sqrt(max0(2 * dR + t5));
      const T s3 = max0(4 * dR - t5 + SIXROOT6 * coh * detail::pi * R2 / (E * t6));
      a = INVROOT6 * (t6 + lanes::sqrt(s3));
      const T a2 = a * a;
      knfac = k.stiffness * a;
      // fix wall/gran spells 2 pi as 6.28318530717959 (4 ulp above)
      const double two_pi = contact<T, K>::is_wall && p.wall ? 6.28318530717959 : 6.28318530717958647692;
      Fne = knfac * a2 / c.reff - two_pi * a2 * lanes::sqrt(4 * coh * E / (detail::pi * a));
      pulloff = 3 * detail::pi * coh * c.reff;
    } else {
      Fne = knfac * delta;
      a = lanes::sqrt(dR);
      if constexpr (!std::is_same_v<Model, normal_model::hooke>) {
        Fne = Fne * a;
        knfac = knfac * a;
      }
      if constexpr (std::is_same_v<Model, normal_model::dmt>) {
        pulloff = 4 * detail::pi * k.surface_energy * c.reff;
        Fne = Fne - pulloff;
      }
    }
    T damp_normal;
    if constexpr (std::is_same_v<Damping, damping_model::velocity>) damp_normal = T(1.0);
    else if constexpr (std::is_same_v<Damping, damping_model::mass_velocity>) damp_normal = c.meff;
    else if constexpr (std::is_same_v<Damping, damping_model::viscoelastic>) damp_normal = a * c.meff;
    else damp_normal = lanes::sqrt(c.meff * knfac);
    const T pref = k.damping * damp_normal;
    const T Fdamp = -pref * c.vn;
    T Fntot = Fne + Fdamp;
    if (p.limit_damping) Fntot = lanes::select(Fntot < T(0.0), T(0.0), Fntot);
    if constexpr (jkr)
      c.Fn = lanes::abs(Fne + 2 * pulloff);
    else if constexpr (std::is_same_v<Model, normal_model::dmt>)
      c.Fn = p.critical_force_without_pulloff ? lanes::abs(Fne) : lanes::abs(Fne + 2 * pulloff);
    else
      c.Fn = lanes::abs(Fntot);
    c.kn = knfac;
    c.contact_radius = a;
    c.damping_prefactor = pref;
    c.force_i += c.en * Fntot;
  }

 private:
  // fix wall/gran's pull-off distance (LAMMPS 20220106, R where the pair has R^2)
  template <class T>
  static T wall_pulloff(const T& E, const T& coh, const T& R) {
    const T a = lanes::cbrt(9.0 * detail::pi * coh * R / (4 * E));
    return a * a / R - 2 * lanes::sqrt(detail::pi * coh * a / E);
  }
};

}  // namespace graindem::lammps
