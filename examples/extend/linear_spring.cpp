// A new normal law in one struct: a linear spring with a viscous dashpot of
// given stiffness k_n and damping gamma_n (LAMMPS' `hooke` with `damping
// velocity`), composed with graindem's tangential, cohesion and rolling
// slots, then checked against its closed form: two spheres colliding head-on
// rebound with e = exp(-pi eta / sqrt(1 - eta^2)), eta = gamma_n / (2 sqrt(k_n m*)).
//
// The contract (docs/extending.md): a kind, a name, the history it keeps,
// its coefficients per pair of material types (here from its own
// parameters), the fields it sets for the slots after it, and apply() for
// double and SIMD batches alike.
#include <cmath>
#include <cstdio>

#include <graindem/graindem.hpp>

namespace gd = graindem;

struct linear_spring {
  using slot_kind = gd::slot_kind::normal;
  static constexpr const char* name = "linear_spring";
  static constexpr std::size_t history_size = 0;
  // tangential_history reads Fn, kt and gammat; epsd reads kn: set them all
  static constexpr gd::contact_fields provides = gd::contact_field::all;

  struct params {
    double stiffness = 0;  // k_n [N/m]
    double damping = 0;    // gamma_n [kg/s]
  };
  params p{};

  // The same for every pair here; a law mixing per-type values would read
  // them from the material table in derive().
  template <class T>
  struct coefficients {
    T kn;
    T gamman;
  };
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("kn", c.kn...);
    f("gamman", c.gamman...);
  }
  coefficients<double> derive(const gd::material_table&, int, int) const {
    if (!(p.stiffness > 0) || !(p.damping >= 0))
      throw gd::configuration_error(gd::message("linear_spring: stiffness ", p.stiffness, " N/m and damping ",
                                                        p.damping, " kg/s must be positive and non-negative"));
    return {p.stiffness, p.damping};
  }

  // T is double or an xsimd batch: arithmetic, gd::lanes::sqrt/select/... only.
  template <class T, class K>
  GRAINDEM_INLINE void apply(gd::contact<T, K>& c, const coefficients<T>& k, T*) const {
    c.kn = k.kn;
    c.kt = k.kn;                   // the tangential spring of tangential_history
    c.gamman = k.gamman;
    c.gammat = k.gamman;
    c.Fn = k.kn * c.deltan - k.gamman * c.vn;  // vn < 0 while approaching
    c.force_i += c.en * c.Fn;
  }
};

int main() {
  using law = gd::contact_law<linear_spring, gd::tangential_history<>, gd::sjkr, gd::epsd>;
  const double R = 1e-3, rho = 2500, m = gd::sphere_mass(R, rho), meff = m / 2;
  const double kn = 2000, gamman = 0.02, v = 0.1;
  const law l{{.p = {.stiffness = kn, .damping = gamman}}};

  gd::particles p;
  p.add({.radius = R, .mass = m, .position = {-1.5 * R, 0, 0}, .velocity = {v / 2, 0, 0}});
  p.add({.radius = R, .mass = m, .position = {1.5 * R, 0, 0}, .velocity = {-v / 2, 0, 0}});
  gd::domain box;
  for (auto& a : box.axes) a = {gd::axis_kind::bounded, -0.01, 0.01};
  const gd::material_table materials({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}}, {.restitution = 0.5});
  auto sim = gd::make_simulation(std::move(p), box, materials, l, gd::velocity_verlet{}, {.dt = 1e-7});

  const double omega = std::sqrt(kn / meff), eta = gamman / (2 * std::sqrt(kn * meff));
  const double contact_time = M_PI / (omega * std::sqrt(1 - eta * eta));
  sim.run(std::int64_t(3 * contact_time / 1e-7 + 2 * R / v / 1e-7));
  const double after = sim.state().velocity(1).x - sim.state().velocity(0).x;
  const double e = after / v, expected = std::exp(-M_PI * eta / std::sqrt(1 - eta * eta));
  std::printf("linear spring k_n = %g N/m, gamma_n = %g kg/s: restitution %.6f, closed form %.6f (%.2e relative)\n",
              kn, gamman, e, expected, std::fabs(e - expected) / expected);
  // the velocity-Verlet step and the contact's start and end inside a step
  // bound the agreement; 1e-3 is hundreds of times what dt = 1e-7 s gives
  return std::fabs(e - expected) < 1e-3 * expected ? 0 : 1;
}
