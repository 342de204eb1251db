// expect: for T = double and the SIMD batch
// A cohesion slot written for double alone cannot run in the vectorised
// force loop: the law refuses it where it is composed.
#include <graindem/graindem.hpp>
struct scalar_glue {
  using slot_kind = graindem::slot_kind::cohesion;
  static constexpr const char* name = "scalar_glue";
  static constexpr std::size_t history_size = 0;
  template <class T>
  struct coefficients {};
  template <class F, class... C>
  static void each_coefficient(F&&, C&...) {}
  coefficients<double> derive(const graindem::material_table&, int, int) const { return {}; }
  template <class K>
  void apply(graindem::contact<double, K>& c, const coefficients<double>&, double*) const { c.force_i.x += 1e-9; }
};
graindem::contact_law<graindem::hertz, graindem::none, scalar_glue> law;
int main() {}
