#pragma once
// Cohesion slot: simplified JKR, as LIGGGHTS `cohesion sjkr` 3.8.0
// (cohesion_model_sjkr.h). An attractive normal force k_c A acts only while
// the bodies overlap; A is the area of the overlap circle:
//   pair: A = -pi/4 (r-Ri-Rj)(r+Ri-Rj)(r-Ri+Rj)(r+Ri+Rj) / r^2
//   wall: A = pi (R^2 - r^2),  r the centre's distance from the wall
// k_c is the cohesion energy density [J/m^3] of the pair's types.
#include <graindem/contact/slot.hpp>

namespace graindem {

struct sjkr {
  using slot_kind = graindem::slot_kind::cohesion;
  static constexpr const char* name = "sjkr";
  static constexpr std::size_t history_size = 0;

  template <class T>
  struct coefficients {
    T cohesion_energy_density;
  };
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("cohesion_energy_density", c.cohesion_energy_density...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    return {m.mixed(ti, tj).cohesion_energy_density};
  }

  struct params {
    // Let cohesion lower the normal force that bounds friction and rolling
    // resistance (LIGGGHTS `tangential_reduce on`). Off by default.
    bool tangential_reduce = false;
  };
  params p{};

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T*) const {
    constexpr double pi = 3.14159265358979323846;
    const T r = c.r, ri = c.radi;
    T area;
    if constexpr (contact<T, K>::is_wall) {
      area = (ri * ri - r * r) * pi;
    } else {
      const T rj = c.radj;
      area = -pi / 4 * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)) / (r * r);
    }
    const T Fn_coh = -k.cohesion_energy_density * area;
    if (p.tangential_reduce) c.Fn += Fn_coh;
    c.force_i += c.en * Fn_coh;
  }
};

}  // namespace graindem
