#pragma once
// Normal slot: Hertz elasticity with a restitution-calibrated dashpot, as
// LIGGGHTS `model hertz` (normal_model_hertz.h):
//   S_n = 2 Y* sqrt(R* d),  S_t = 8 G* sqrt(R* d)
//   k_n = 4/3 Y* sqrt(R* d), k_t = S_t
//   gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*),  gamma_t likewise with S_t
//   F_n = k_n d - gamma_n v_n  (along the normal, on i)
// Expressions are evaluated in LIGGGHTS' order so results agree bit for bit.
#include <graindem/core/lanes.hpp>
#include <graindem/contact/slot.hpp>

namespace graindem {

struct hertz {
  using slot_kind = graindem::slot_kind::normal;
  static constexpr const char* name = "hertz";
  static constexpr std::size_t history_size = 0;
  static constexpr contact_fields provides = contact_field::all;

  // Y*, G* and beta of the pair's types, mixed as LIGGGHTS mixes them.
  template <class T>
  struct coefficients {
    T youngs_effective;
    T shear_effective;
    T beta;
  };
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("youngs_effective", c.youngs_effective...);
    f("shear_effective", c.shear_effective...);
    f("beta", c.beta...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    const mixed_properties& k = m.mixed(ti, tj);
    return {k.youngs_effective, k.shear_effective, k.beta};
  }

  struct params {
    // Clip F_n at zero, removing the small attractive dashpot tail at
    // separation (LIGGGHTS `limitForce on`). Changes the effective restitution.
    bool limit_force = false;
    // Tangential dashpot gamma_t (LIGGGHTS `tangential_damping`, default on).
    bool tangential_damping = true;
  };
  params p{};

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T*) const {
    constexpr double sqrt_five_over_six = 0.91287092917527685576161630466800355658790782499663875;
    const T sqrtval = lanes::sqrt(c.reff * c.deltan);
    const T Sn = 2. * k.youngs_effective * sqrtval;
    const T St = 8. * k.shear_effective * sqrtval;
    c.kn = 4. / 3. * k.youngs_effective * sqrtval;
    c.kt = St;
    c.gamman = -2. * sqrt_five_over_six * k.beta * lanes::sqrt(Sn * c.meff);
    c.gammat = p.tangential_damping ? T(-2. * sqrt_five_over_six * k.beta * lanes::sqrt(St * c.meff))
                                    : T(0.0);
    const T Fn_damping = -c.gamman * c.vn;
    const T Fn_contact = c.kn * c.deltan;
    T Fn = Fn_damping + Fn_contact;
    if (p.limit_force) Fn = lanes::select(Fn < T(0.0), T(0.0), Fn);
    c.Fn = Fn;
    c.force_i += c.en * Fn;
  }
};

}  // namespace graindem
