#pragma once
// Normal slot: a linear spring with a restitution-calibrated dashpot, as
// LIGGGHTS `model hooke` (normal_model_hooke.h, 3.8.0). The stiffness is that
// of a Hertz contact at the impact speed v_c (LIGGGHTS' `characteristicVelocity`),
// so a Hooke bed has about the collision time of a Hertz one at that speed:
//   k_n = 16/15 sqrt(R*) Y* (15 m* v_c^2 / (16 sqrt(R*) Y*))^(1/5),  k_t = k_n
//   gamma_n = sqrt(4 m* k_n (ln e)^2 / ((ln e)^2 + pi^2)),  gamma_t = gamma_n (or 0)
//   F_n = k_n d - gamma_n v_n  (along the normal, on i)
// gamma_n is written as LIGGGHTS 3.8.0 evaluates it (its older form
// sqrt(4 m* k_n / (1 + (pi / ln e)^2)), left commented out there, rounds
// differently by an ulp); e = 0 gives gamma_n = sqrt(4 m* k_n), critical
// damping, the formula's limit, where LIGGGHTS' expression would be inf/inf.
// Expressions are evaluated in LIGGGHTS' order, and trajectories match
// Debian's liggghts 3.8.0 bit for bit (tests/liggghts/in.hooke).
#include <cmath>

#include <graindem/core/error.hpp>
#include <graindem/core/lanes.hpp>
#include <graindem/contact/slot.hpp>

namespace graindem {

struct hooke {
  using slot_kind = graindem::slot_kind::normal;
  static constexpr const char* name = "hooke";
  static constexpr std::size_t history_size = 0;
  static constexpr contact_fields provides = contact_field::all;

  struct params {
    // v_c [m/s], the impact speed whose Hertz stiffness k_n takes (LIGGGHTS
    // `fix property/global characteristicVelocity scalar`); must be set.
    double characteristic_velocity = 0.0;
    // Clip F_n at zero (LIGGGHTS `limitForce on`).
    bool limit_force = false;
    // Tangential dashpot gamma_t = gamma_n (LIGGGHTS `tangential_damping`, default on).
    bool tangential_damping = true;
    // k_t = 2/7 k_n instead of k_n (LIGGGHTS `ktToKnUser on`, its factor 0.285714286).
    bool kt_two_sevenths = false;
  };
  params p{};

  template <class T>
  struct coefficients {
    T youngs_effective;
    T log_restitution;  // ln e (-inf for e = 0)
    T characteristic_velocity;
  };
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("youngs_effective", c.youngs_effective...);
    f("log_restitution", c.log_restitution...);
    f("characteristic_velocity", c.characteristic_velocity...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    const double v = p.characteristic_velocity;
    if (!(v > 0) || !std::isfinite(v))
      throw configuration_error(message("hooke: characteristic velocity ", v,
                                                " m/s must be positive and finite (LIGGGHTS characteristicVelocity)"));
    return {m.mixed(ti, tj).youngs_effective, std::log(m.interaction(ti, tj).restitution), v};
  }

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T*) const {
    constexpr double pi = 3.14159265358979323846;
    const T sqrtval = lanes::sqrt(c.reff);
    const T vc = k.characteristic_velocity;
    const T kn = 16. / 15. * sqrtval * k.youngs_effective *
                 lanes::pow(15. * c.meff * vc * vc / (16. * sqrtval * k.youngs_effective), T(0.2));
    c.kn = kn;
    c.kt = p.kt_two_sevenths ? T(kn * 0.285714286) : kn;
    const T log_e_squared = k.log_restitution * k.log_restitution;
    const T critical = 4. * c.meff * kn;
    c.gamman = lanes::sqrt(lanes::select(log_e_squared == T(HUGE_VAL), critical,
                                         critical * log_e_squared / (log_e_squared + pi * pi)));
    c.gammat = p.tangential_damping ? c.gamman : T(0.0);
    const T Fn_damping = -c.gamman * c.vn;
    const T Fn_contact = kn * c.deltan;
    T Fn = Fn_damping + Fn_contact;
    if (p.limit_force) Fn = lanes::select(Fn < T(0.0), T(0.0), Fn);
    c.Fn = Fn;
    c.force_i += c.en * Fn;
  }
};

}  // namespace graindem
