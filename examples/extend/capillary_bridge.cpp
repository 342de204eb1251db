// A cohesion law acting beyond contact, in one struct: a liquid bridge
// between two grains (Rabinovich et al. 2005, with Lian et al.'s rupture
// distance). It forms when the grains touch and pulls them together with
//   F(s) = F0 / (1 + 2.1 s^ + 10 s^^2),  s^ = s sqrt(R*/V),  F0 = 2 pi R* gamma cos(theta)
// at a gap s >= 0 (F0 while they overlap), until the gap reaches
//   s_c = (1 + theta/2) V^(1/3),
// where it breaks; it forms again only at the next touch. Composed with
// graindem's hertz, tangential history and epsd, then checked against its
// closed form: a grain leaving a frozen one at v0 keeps
//   v_f^2 = v0^2 - 2 W / m,  W = the integral of F(s) from 0 to s_c,
// and a grain slower than sqrt(2 W / m) is held and comes back.
//
// The contract beyond touching (docs/extending.md): `beyond_contact`, the
// largest gap it reaches (`reach`, so the neighbour list and the search
// find the pair that far), and `acts`, whether it acts on a contact, from
// its history before this step (here: the bridge's "formed" flag). Where
// the grains do not touch, the law lets the cohesion slot act alone.
#include <cmath>
#include <cstdio>

#include <graindem/graindem.hpp>

namespace gd = graindem;

struct capillary_bridge {
  using slot_kind = gd::slot_kind::cohesion;
  static constexpr const char* name = "capillary_bridge";
  static constexpr std::size_t history_size = 1;  // 1 once the bridge has formed
  static constexpr bool beyond_contact = true;

  struct params {
    double surface_tension = 0.072;  // gamma [N/m] (water)
    double contact_angle = 0.0;      // theta [rad]
    double volume = 1e-12;           // V [m^3], the liquid of one bridge
  };
  params p{};

  template <class T>
  struct coefficients {
    T tension;  // gamma cos(theta)
    T volume;
    T rupture;  // s_c
  };
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("tension", c.tension...);
    f("volume", c.volume...);
    f("rupture", c.rupture...);
  }
  coefficients<double> derive(const gd::material_table&, int, int) const {
    if (!(p.surface_tension >= 0) || !(p.volume > 0) || !(p.contact_angle >= 0 && p.contact_angle < M_PI / 2))
      throw gd::configuration_error(gd::message(
          "capillary_bridge: surface tension ", p.surface_tension, " N/m, volume ", p.volume,
          " m^3 and contact angle ", p.contact_angle, " rad must be >= 0, > 0 and in [0, pi/2)"));
    return {p.surface_tension * std::cos(p.contact_angle), p.volume,
            (1 + p.contact_angle / 2) * std::cbrt(p.volume)};
  }

  // The farthest it reaches: the rupture gap, whatever the radius.
  double reach(const coefficients<double>& k, double) const { return k.rupture; }
  // A formed bridge acts until it breaks; an unformed one once the grains touch.
  template <class T, class K>
  GRAINDEM_INLINE auto acts(const gd::contact<T, K>& c, const coefficients<T>& k, const T* h) const {
    const T gap = -c.deltan;
    return (h[0] != T(0.0) && gap < k.rupture) || c.deltan > T(0.0);
  }

  template <class T, class K>
  GRAINDEM_INLINE void apply(gd::contact<T, K>& c, const coefficients<T>& k, T* h) const {
    h[0] = T(1.0);
    const T zero(0.0);
    const T gap = gd::lanes::select(c.deltan > zero, zero, -c.deltan);
    const T s = gap * gd::lanes::sqrt(c.reff / k.volume);
    const T F = 2 * M_PI * c.reff * k.tension / (1 + 2.1 * s + 10 * s * s);
    c.force_i -= c.en * F;  // towards j
  }
};

// W: the integral of F0 / (1 + a s + b s^2) from 0 to s_c (4b > a^2 here).
double bridge_work(double F0, double a, double b, double sc) {
  const double q = std::sqrt(4 * b - a * a);
  return F0 * 2 / q * (std::atan((2 * b * sc + a) / q) - std::atan(a / q));
}

int main() {
  using law = gd::contact_law<gd::hertz, gd::tangential_history<>, capillary_bridge, gd::epsd, gd::reset_on_separation>;
  const double R = 1e-3, rho = 2500, m = gd::sphere_mass(R, rho), reff = R / 2;
  const capillary_bridge::params water{};
  const double F0 = 2 * M_PI * reff * water.surface_tension, c = std::sqrt(reff / water.volume);
  const double sc = std::cbrt(water.volume);
  const double W = bridge_work(F0, 2.1 * c, 10 * c * c, sc);
  const double v_escape = std::sqrt(2 * W / m);
  std::printf("bridge: F0 = %.4g N, rupture gap %.3g m, work to break it %.4g J, escape speed %.4g m/s\n", F0, sc, W,
              v_escape);

  // grain 1 frozen at the origin, grain 2 leaving it from a 1 nm overlap at v0
  const auto leave = [&](double v0) {
    gd::particles p;
    p.add({.radius = R, .mass = m, .position = {0, 0, 0}});
    p.add({.radius = R, .mass = m, .position = {2 * R - 1e-9, 0, 0}, .velocity = {v0, 0, 0}});
    const auto frozen = p.define_group("frozen");
    p.add_to_group(frozen, [&](std::size_t i) { return p.id()[i] == 1; });
    gd::domain box;
    for (auto& a : box.axes) a = {gd::axis_kind::bounded, -0.02, 0.02};
    const gd::material_table materials({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}}, {.restitution = 0.5});
    // a skin far below the rupture gap: the law's reach keeps the pair listed
    auto sim = gd::make_simulation(std::move(p), box, materials, law{}, gd::velocity_verlet{},
                                   {.dt = 1e-7, .skin = 1e-5});
    sim.drive(frozen, gd::frozen{});
    sim.run(std::int64_t(4 * sc / std::max(v0, 1e-3) / 1e-7));
    const std::ptrdiff_t i = sim.state().index_of(2);
    return std::pair{sim.state().velocity(std::size_t(i)).x, sim.state().position(std::size_t(i)).x - 2 * R};
  };
  const double v0 = 2 * v_escape;
  const auto [v_fast, gap_fast] = leave(v0);
  const double expected = std::sqrt(v0 * v0 - 2 * W / m);
  std::printf("left at %.4g m/s: %.6g m/s past the rupture, closed form %.6g (%.2e relative); gap %.3g m\n", v0, v_fast,
              expected, std::fabs(v_fast - expected) / expected, gap_fast);
  const auto [v_slow, gap_slow] = leave(0.5 * v_escape);
  std::printf("left at %.4g m/s: held, now at %.4g m/s with a gap of %.3g m (below the rupture gap %.3g m)\n",
              0.5 * v_escape, v_slow, gap_slow, sc);
  const bool fast_ok = std::fabs(v_fast - expected) < 1e-3 * expected && gap_fast > sc;
  const bool slow_ok = gap_slow < sc;
  return fast_ok && slow_ok ? 0 : 1;
}
