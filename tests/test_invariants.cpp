// Physical invariants of the contact stack (Hertz with restitution damping,
// Mindlin tangential history with a Coulomb limit, SJKR, EPSD) and the
// particle-impact benchmarks of Chung & Ooi (2011), "Benchmark tests for
// verifying discrete element modelling codes at particle impact level",
// Granular Matter 13:643-656, tests 1 to 4, against closed-form theory.
//
// Impact angles are measured from the contact normal (Chung & Ooi's and
// Kharaz et al.'s convention): 0 is head-on, 90 grazing.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <graindem/graindem.hpp>

#include "support/paper.hpp"

namespace gd = graindem;

namespace {

constexpr double pi = 3.14159265358979323846;

// ---- energy stored at a contact ------------------------------------------------

// Hertz: F = (4/3) Y* sqrt(R*) d^(3/2) integrates to U = (8/15) Y* sqrt(R*) d^(5/2).
double hertz_energy(const gd::mixed_properties& k, double reff, double overlap) {
  return overlap > 0 ? 8.0 / 15.0 * k.youngs_effective * std::sqrt(reff) * std::pow(overlap, 2.5) : 0.0;
}

// The tangential spring: the shear displacement xi (the first three history
// values) at the stiffness k_t = 8 G* sqrt(R* d) of the current overlap.
struct spring_state {
  double kt = 0, xi2 = 0;
  double energy() const { return 0.5 * kt * xi2; }
};

spring_state tangential_spring(const gd::mixed_properties& k, double reff, double overlap, const double* xi) {
  if (overlap <= 0) return {};
  return {8 * k.shear_effective * std::sqrt(reff * overlap), xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]};
}

template <class Sim>
double kinetic_energy(const Sim& sim) {
  return sim.translational_kinetic_energy() + sim.rotational_kinetic_energy();
}

// ---- Hertz impact theory (Johnson, Contact Mechanics, 1985, sec. 11.1) -------------
// Two bodies approaching at v with reduced mass m*, radius R*, modulus Y*:
// energy conservation, (1/2) m* (dd/dt)^2 + (8/15) Y* sqrt(R*) d^(5/2) = (1/2) m* v^2,
// gives
//   d_max = (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5)
//   F_max = (4/3) Y* sqrt(R*) d_max^(3/2)
//   t(d)  = (d_max / v) I(d / d_max),  I(x) = integral_0^x ds / sqrt(1 - s^(5/2))
//   t_c   = 2 (d_max / v) I(1) = (4/5) sqrt(pi) Gamma(2/5) / Gamma(9/10) d_max / v  (= 2.9432 d_max / v)
struct hertz_impact {
  double overlap = 0, force = 0, duration = 0;
};

hertz_impact hertz_theory(double meff, double reff, double yeff, double v) {
  hertz_impact h;
  h.overlap = std::pow(15 * meff * v * v / (16 * yeff * std::sqrt(reff)), 0.4);
  h.force = 4.0 / 3.0 * yeff * std::sqrt(reff) * std::pow(h.overlap, 1.5);
  h.duration = 0.8 * std::sqrt(pi) * std::tgamma(0.4) / std::tgamma(0.9) * h.overlap / v;
  return h;
}

template <class F>
double simpson(F f, double a, double b, int n = 400) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * f(a + k * h);
  return s * h / 3;
}

// I(x) above. Beyond s = 1/2 the substitution w = sqrt(1 - s^(5/2)) removes the
// square-root singularity at s = 1: ds / sqrt(1 - s^(5/2)) = -(4/5) (1 - w^2)^(-3/5) dw.
double hertz_phase(double x) {
  const double split = 0.5;
  auto direct = [](double s) { return 1 / std::sqrt(1 - std::pow(s, 2.5)); };
  if (x <= split) return simpson(direct, 0, x);
  auto w_of = [](double s) { return std::sqrt(1 - std::pow(s, 2.5)); };
  auto mapped = [](double w) { return 0.8 * std::pow(1 - w * w, -0.6); };
  return simpson(direct, 0, split) + simpson(mapped, w_of(x), w_of(split));
}

// The overlap fraction d/d_max reached a time tau after first touch, on the loading branch.
double hertz_overlap_at(double tau_scaled) {
  double lo = 0, hi = 1;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (hertz_phase(mid) < tau_scaled ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---- materials ------------------------------------------------------------------

// A plane wall of type 2, 10^6 times stiffer than the spheres: the rigid plane of
// Chung & Ooi's tests 2 to 4 to within a relative 1e-6 in Y* and G*.
gd::material_table sphere_and_rigid_wall(double youngs, double poisson, gd::interaction_properties inter) {
  return gd::material_table({{.youngs_modulus = youngs, .poisson_ratio = poisson},
                             {.youngs_modulus = 1e6 * youngs, .poisson_ratio = poisson}},
                            inter);
}

}  // namespace

// =====================================================================================
// 1. Oblique impacts never create energy
// =====================================================================================
//
// Kinetic energy alone must fall and then partly recover during any impact: the
// Hertz spring stores it on loading and returns it on unloading. What a passive
// contact can never do is return more than it took. Two forms of that are checked
// at every step:
//  - KE(t) <= KE before impact. This needs no model of the stored energy: with
//    every stored energy non-negative, only a contact that creates energy can
//    push KE above what came in.
//  - The energy balance KE + U_n + U_t - S never increases, with the Hertz energy
//    U_n and the tangential spring's energy U_t = (1/2) k_t |xi|^2. S books the one
//    term by which the model itself is not conservative: the force is
//    -k_t(d) xi with the stiffness of the current overlap (LIGGGHTS' total form),
//    not the increment dF = -k_t dxi of Mindlin's theory, so a change of k_t at
//    fixed xi changes U_t by (1/2) dk_t |xi|^2 without any work being done (and
//    the normal force carries no reciprocal term). Near peak compression, where
//    the normal dashpot does nothing, this term alone makes KE + U_n + U_t rise
//    (by up to 2e-7 KE_in in a step of these runs). It is positive only while
//    the overlap grows, when U_n holds far more, so it cannot lift KE above KE_in.
//    The balance is checked without rolling resistance: EPSD stores a torque M,
//    not an angle, at a stiffness k_r ~ sqrt(d) that falls to zero at
//    separation, so M^2/(2 k_r) is not a potential (it grows while k_r falls,
//    with no work done) and cannot be booked.
// After the contact, KE_out < KE_in. Cohesion is off throughout: SJKR's
// attraction does work of its own as the overlap grows (its energy is negative),
// so KE would rightly exceed KE_in with it.
namespace {

struct contact_energy {
  double normal = 0;
  spring_state spring;
};

struct impact_record {
  double ke_in = 0, ke_out = 0;
  double ke_excess = 0;    // largest KE(t)/KE_in - 1
  double balance_rise = 0; // largest one-step increase of KE + U_n + U_t - S, over KE_in
  double raw_rise = 0;     // the same without S
  long contact_steps = 0;
};

template <class Sim, class Touching, class Stored>
impact_record follow_impact(Sim& sim, Touching touching, Stored stored) {
  impact_record r;
  r.ke_in = kinetic_energy(sim);
  contact_energy before = stored();
  double previous = r.ke_in + before.normal + before.spring.energy();
  bool started = false, ended = false;
  for (long s = 0; s < 200000 && !ended; ++s) {
    sim.run(1);
    const contact_energy now = stored();
    // (1/2) k' xi'^2 - (1/2) k xi^2 = (1/2)(k' - k)(xi^2 + xi'^2)/2 + (k + k')/2 (xi'^2 - xi^2)/2:
    // the first part is the stiffness change at fixed xi, the second the work of the mean force.
    const double source = before.spring.kt > 0 && now.spring.kt > 0
                              ? 0.25 * (now.spring.kt - before.spring.kt) * (before.spring.xi2 + now.spring.xi2)
                              : 0.0;
    const double ke = kinetic_energy(sim), e = ke + now.normal + now.spring.energy();
    r.ke_excess = std::max(r.ke_excess, ke / r.ke_in - 1);
    r.raw_rise = std::max(r.raw_rise, (e - previous) / r.ke_in);
    r.balance_rise = std::max(r.balance_rise, (e - previous - source) / r.ke_in);
    previous = e;
    before = now;
    if (touching()) {
      started = true;
      ++r.contact_steps;
    } else {
      ended = started;
    }
  }
  REQUIRE(ended);
  r.ke_out = kinetic_energy(sim);
  return r;
}

// The paper's sphere and material with cohesion off, friction 0.3 so that the sweep
// crosses from sticking to gross sliding (rigid-body theory: tan theta = 7/2 mu (1 + e),
// at 58 degrees for e = 0.5 and 63 degrees for e = 0.9).
gd::interaction_properties oblique_interaction(double e, bool rolling) {
  return {.restitution = e, .friction = 0.3, .rolling_friction = rolling ? 0.8 : 0.0,
          .rolling_damping = rolling ? 2.0 : 0.0, .cohesion_energy_density = 0.0};
}

// dt = 1/2000 of the Hertz contact time of a head-on impact at the full speed.
constexpr double impact_speed = 0.5;
double oblique_dt(const gd::material_table& m, double reff, double meff) {
  return hertz_theory(meff, reff, m.mixed(1, 1).youngs_effective, impact_speed).duration / 2000;
}

template <class Limit, class law = gd::paper_law<Limit>>
impact_record sphere_on_wall(double e, double theta, bool rolling) {
  const double r = gd::test::radius, m = gd::sphere_mass(r, gd::test::density);
  const gd::material_table mat({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}}, oblique_interaction(e, rolling));
  const double dt = oblique_dt(mat, r, m);
  const gd::vec3d v{impact_speed * std::sin(theta), 0, -impact_speed * std::cos(theta)};
  gd::particles p;
  p.add({.radius = r, .mass = m, .position = {0, 0, r - 5 * dt * v.z}, .velocity = v});
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, mat, law{}, gd::velocity_verlet{}, {.dt = dt},
                                 gd::plane_wall<law>({.normal = gd::axis::z, .position = 0.0}));
  const auto& k = mat.mixed(1, 1);
  return follow_impact(
      sim, [&] { return sim.template external<0>().touching() > 0; },
      [&] {
        const auto& q = sim.state();
        const double overlap = r - q.position(0).z;
        const auto rec = sim.template external<0>().record(q.id()[0]);
        if (overlap <= 0 || !rec) return contact_energy{};
        return contact_energy{hertz_energy(k, r, overlap), tangential_spring(k, r, overlap, rec->data())};
      });
}

// A sphere hits an equal sphere at rest; the normal at contact is z.
template <class Limit, class law = gd::paper_law<Limit>>
impact_record sphere_on_sphere(double e, double theta, bool rolling) {
  const double r = gd::test::radius, m = gd::sphere_mass(r, gd::test::density);
  const gd::material_table mat({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}}, oblique_interaction(e, rolling));
  const double dt = oblique_dt(mat, r / 2, m / 2);
  const gd::vec3d v{impact_speed * std::sin(theta), 0, -impact_speed * std::cos(theta)};
  gd::particles p;
  p.add({.radius = r, .mass = m, .position = gd::vec3d{0, 0, 2 * r} - v * (5 * dt), .velocity = v});
  p.add({.radius = r, .mass = m, .position = {0, 0, 0}});
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, mat, law{}, gd::velocity_verlet{}, {.dt = dt});
  const auto& k = mat.mixed(1, 1);
  return follow_impact(
      sim, [&] { return sim.contact_count() > 0; },
      [&] {
        const auto& q = sim.state();
        const double overlap = 2 * r - gd::norm(q.position(0) - q.position(1));
        const auto rec = sim.pair_record(q.id()[0], q.id()[1]);
        if (overlap <= 0 || !rec) return contact_energy{};
        return contact_energy{hertz_energy(k, r / 2, overlap), tangential_spring(k, r / 2, overlap, rec->data())};
      });
}

// Rises up to these fractions of KE_in are accepted as round-off of the sums.
constexpr double rise_tolerance = 1e-9, excess_tolerance = 1e-12;

template <class Limit>
void check_oblique_impacts(const std::string& limit_name) {
  double worst_excess = 0, worst_rise = 0, worst_raw = 0, worst_ratio = 0;
  std::string excess_case = "none", rise_case = "none";
  int impacts = 0;
  for (const bool wall : {true, false})
    for (const double e : {0.5, 0.9})
      for (int angle = 5; angle <= 85; angle += 10)
        for (const bool rolling : {false, true}) {
          const std::string name = std::string(wall ? "sphere on wall" : "sphere on sphere") + ", e = " +
                                   std::to_string(e).substr(0, 3) + ", " + std::to_string(angle) + " degrees" +
                                   (rolling ? ", EPSD on" : "");
          CAPTURE(name);
          const double theta = angle * pi / 180;
          const impact_record r = wall ? sphere_on_wall<Limit>(e, theta, rolling)
                                       : sphere_on_sphere<Limit>(e, theta, rolling);
          ++impacts;
          CHECK(r.contact_steps > 1000);
          CHECK(r.ke_out < r.ke_in);
          if (r.ke_excess > worst_excess) {
            worst_excess = r.ke_excess;
            excess_case = name;
          }
          if (!rolling && r.balance_rise > worst_rise) {
            worst_rise = r.balance_rise;
            rise_case = name;
          }
          if (!rolling) worst_raw = std::max(worst_raw, r.raw_rise);
          worst_ratio = std::max(worst_ratio, r.ke_out / r.ke_in);
        }
  MESSAGE(limit_name << ", " << impacts << " impacts: largest KE(t)/KE_in - 1 = " << worst_excess << " ("
                     << excess_case << "); largest one-step rise of KE + U_n + U_t - S = " << worst_rise
                     << " KE_in (" << rise_case << "; without S: " << worst_raw
                     << " KE_in); largest KE_out/KE_in = " << worst_ratio);
  CHECK(worst_excess <= excess_tolerance);
  CHECK(worst_rise <= rise_tolerance);
}

}  // namespace

TEST_CASE("oblique impacts never create energy, sphere on wall and on sphere, LIGGGHTS Coulomb limit") {
  check_oblique_impacts<gd::coulomb::spring_only>("spring_only");
}

TEST_CASE("oblique impacts never create energy, sphere on wall and on sphere, corrected Coulomb limit") {
  check_oblique_impacts<gd::coulomb::total_force>("total_force");
}

namespace {
// The paper's corrected limit with the reset rule of LAMMPS' granular pair
// style: on sliding, xi is set so that spring plus dashpot give the capped
// force. graindem does not offer it (it creates energy); it is here to show
// what the check above guards against, and that the check can fail.
struct lammps_reset_tangential : gd::tangential_history<gd::coulomb::total_force> {
  template <class T, class K>
  GRAINDEM_INLINE void apply(gd::contact<T, K>& c, const coefficients<T>& k, T* shear) const {
    const gd::vec3<T> en = c.en;
    if (c.update_history) {
      for (int q = 0; q < 3; ++q) shear[q] += (q == 0 ? c.vtr.x : q == 1 ? c.vtr.y : c.vtr.z) * c.dt;
      const T along = shear[0] * en.x + shear[1] * en.y + shear[2] * en.z;
      shear[0] -= along * en.x;
      shear[1] -= along * en.y;
      shear[2] -= along * en.z;
    }
    const T kt = c.kt;
    const gd::vec3<T> damp{c.gammat * c.vtr.x, c.gammat * c.vtr.y, c.gammat * c.vtr.z};
    const gd::vec3<T> total{-(kt * shear[0]) - damp.x, -(kt * shear[1]) - damp.y, -(kt * shear[2]) - damp.z};
    const T magnitude = gd::norm(total), limit = k.friction * gd::lanes::abs(c.Fn);
    const auto sliding = magnitude > limit;
    const T ratio = gd::lanes::select(magnitude > T(0.0), limit / magnitude, T(0.0));
    const gd::vec3<T> capped{total.x * ratio, total.y * ratio, total.z * ratio};
    if (c.update_history) {
      shear[0] = gd::lanes::select(sliding, -(capped.x + damp.x) / kt, shear[0]);
      shear[1] = gd::lanes::select(sliding, -(capped.y + damp.y) / kt, shear[1]);
      shear[2] = gd::lanes::select(sliding, -(capped.z + damp.z) / kt, shear[2]);
    }
    const gd::vec3<T> Ft{gd::lanes::select(sliding, capped.x, total.x), gd::lanes::select(sliding, capped.y, total.y),
                         gd::lanes::select(sliding, capped.z, total.z)};
    c.force_i += Ft;
    const gd::vec3<T> tor = gd::cross(en, Ft);
    c.torque_i += gd::vec3<T>{-c.cri * tor.x, -c.cri * tor.y, -c.cri * tor.z};
    if constexpr (!gd::contact<T, K>::is_wall)
      c.torque_j += gd::vec3<T>{-c.crj * tor.x, -c.crj * tor.y, -c.crj * tor.z};
  }
};
using lammps_reset_law = gd::contact_law<gd::hertz, lammps_reset_tangential, gd::sjkr, gd::epsd>;
}  // namespace

TEST_CASE("the same check catches a Coulomb reset that loads the spring (the rule of LAMMPS' granular style)") {
  double worst = 0;
  std::string worst_case = "none";
  for (const bool wall : {true, false})
    for (const double e : {0.5, 0.9})
      for (const bool rolling : {false, true})
        for (int angle = 5; angle <= 85; angle += 10) {
          const double theta = angle * pi / 180;
          const impact_record r = wall ? sphere_on_wall<gd::coulomb::total_force, lammps_reset_law>(e, theta, rolling)
                                       : sphere_on_sphere<gd::coulomb::total_force, lammps_reset_law>(e, theta, rolling);
          if (r.ke_excess > worst) {
            worst = r.ke_excess;
            worst_case = std::string(wall ? "sphere on wall" : "sphere on sphere") + ", e = " +
                         std::to_string(e).substr(0, 3) + ", " + std::to_string(angle) + " degrees" +
                         (rolling ? ", EPSD on" : "");
          }
        }
  MESSAGE("LAMMPS-style reset: largest KE(t)/KE_in - 1 = " << worst << " (" << worst_case << ")");
  CHECK(worst > 1e-3);
  CHECK(worst > 1e6 * excess_tolerance);
}

// =====================================================================================
// 2. Energy of an elastic, frictionless packing
// =====================================================================================
namespace {

// 32 spheres on a jittered fcc lattice of 2 x 2 cells, periodic in x and y, four
// (001) layers between plane walls at both ends of z. Radii spread by +-2% and a
// nearest-neighbour spacing 0.5% short of touching put most neighbour pairs and
// most spheres of the outer layers against the walls into contact at once, and
// keep them there: the packing vibrates about its compressed state.
struct packing {
  gd::particles spheres;
  gd::domain box;
  double wall_lo = 0, wall_hi = 0;
};

packing jittered_fcc(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double r0 = gd::test::radius;
  const double a = 2 * std::sqrt(2.0) * r0 * (1 - 0.005);  // cube edge; nearest neighbours at a/sqrt(2)
  packing k;
  for (int layer = 0; layer < 4; ++layer)
    for (int cx = 0; cx < 2; ++cx)
      for (int cy = 0; cy < 2; ++cy)
        for (int site = 0; site < 2; ++site) {
          // (001) layers of fcc alternate the sites (0,0),(1/2,1/2) and (1/2,0),(0,1/2)
          const double sx = layer % 2 == 0 ? 0.5 * site : 0.5 * (1 - site), sy = 0.5 * site;
          const double r = r0 * (1 + 0.02 * u(rng));
          k.spheres.add({.radius = r, .mass = gd::sphere_mass(r, gd::test::density),
                         .position = {(cx + sx + 0.25) * a + 0.002 * r0 * u(rng),
                                      (cy + sy + 0.25) * a + 0.002 * r0 * u(rng),
                                      0.5 * a * layer + 0.002 * r0 * u(rng)},
                         .velocity = {0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)},
                         .angular_velocity = {20 * u(rng), 20 * u(rng), 20 * u(rng)}});
        }
  k.wall_lo = -0.99 * r0;
  k.wall_hi = 1.5 * a + 0.99 * r0;
  k.box.axes = {gd::axis_bounds{gd::axis_kind::periodic, 0, 2 * a}, {gd::axis_kind::periodic, 0, 2 * a},
                {gd::axis_kind::bounded, k.wall_lo - 2 * r0, k.wall_hi + 2 * r0}};
  return k;
}

// KE + sum of U_n over all overlapping pairs (through the periodic images) and
// over all sphere-wall contacts.
template <class Sim>
double packing_energy(const Sim& sim, double wall_lo, double wall_hi) {
  const auto& p = sim.state();
  const auto& list = sim.neighbors();
  const gd::image_shifts shifts(sim.box());
  const auto& k = sim.materials().mixed(1, 1);
  double u = 0;
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (std::uint32_t c = list.begin(i); c < list.end(i); ++c) {
      const std::size_t j = list.partner(c);
      const double overlap =
          p.radius(i) + p.radius(j) - gd::norm(p.position(i) - (p.position(j) + shifts.shift[list.image(c)]));
      u += hertz_energy(k, p.radius(i) * p.radius(j) / (p.radius(i) + p.radius(j)), overlap);
    }
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const double wall : {wall_lo, wall_hi})
      u += hertz_energy(k, p.radius(i), p.radius(i) - std::fabs(p.position(i).z - wall));
  return kinetic_energy(sim) + u;
}

}  // namespace

TEST_CASE("an elastic frictionless packing between walls keeps its total energy to 1e-6 over 100,000 steps") {
  using law = gd::paper_law<gd::coulomb::spring_only>;
  const gd::material_table m({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}},
                             {.restitution = 1.0, .friction = 0.0, .cohesion_energy_density = 0.0});
  packing k = jittered_fcc(11);
  const std::size_t n = k.spheres.size();
  // dt against the period of a pair vibrating at the nominal overlap d0:
  // T = 2 pi sqrt(m* / S_n), S_n = 2 Y* sqrt(R* d0).
  const double r0 = gd::test::radius, d0 = 0.01 * r0;
  const double period = 2 * pi * std::sqrt(0.5 * gd::sphere_mass(r0, gd::test::density) /
                                            (2 * m.mixed(1, 1).youngs_effective * std::sqrt(0.5 * r0 * d0)));
  const double dt = period / 4000;
  auto sim = gd::make_simulation(std::move(k.spheres), k.box, m, law{}, gd::velocity_verlet{}, {.dt = dt},
                                 gd::plane_wall<law>({.normal = gd::axis::z, .position = k.wall_lo}),
                                 gd::plane_wall<law>({.normal = gd::axis::z, .position = k.wall_hi}));
  sim.run(0);
  const double e0 = packing_energy(sim, k.wall_lo, k.wall_hi);
  double worst = 0, ke_min = e0, ke_max = 0;
  std::size_t pairs_min = n * n, pairs_max = 0, walls_min = n, walls_max = 0;
  for (int s = 0; s < 100000; ++s) {
    sim.run(1);
    pairs_min = std::min(pairs_min, sim.contact_count());
    pairs_max = std::max(pairs_max, sim.contact_count());
    const std::size_t w = sim.external<0>().touching() + sim.external<1>().touching();
    walls_min = std::min(walls_min, w);
    walls_max = std::max(walls_max, w);
    if (s % 10 == 9) {
      worst = std::max(worst, std::fabs(packing_energy(sim, k.wall_lo, k.wall_hi) / e0 - 1));
      const double ke = sim.translational_kinetic_energy();
      ke_min = std::min(ke_min, ke);
      ke_max = std::max(ke_max, ke);
    }
  }
  const double drift = packing_energy(sim, k.wall_lo, k.wall_hi) / e0 - 1;
  MESSAGE(n << " spheres, dt = T/" << period / dt << " (T = " << period << " s), 100000 steps: "
            << pairs_min << "-" << pairs_max << " pair contacts and " << walls_min << "-" << walls_max
            << " wall contacts at every step, translational KE between " << ke_min / e0 << " and "
            << ke_max / e0 << " of E; relative energy change at the end " << drift
            << ", largest on the way " << worst);
  CHECK(pairs_min >= 3 * n / 2);
  CHECK(walls_min >= n / 8);
  CHECK(ke_max - ke_min > 0.1 * e0);
  CHECK(worst < 1e-6);
  CHECK(std::fabs(drift) < 1e-6);
}

// =====================================================================================
// 3. Chung & Ooi (2011), tests 1 to 4
// =====================================================================================
namespace {

struct co_material {
  const char* name;
  double youngs, poisson, density;
};

// Chung & Ooi's material data sets.
constexpr co_material glass{"glass", 4.8e10, 0.20, 2800};
constexpr co_material limestone{"limestone", 2.0e10, 0.25, 2500};
constexpr co_material aluminium_alloy{"aluminium alloy", 7.0e10, 0.33, 2700};
constexpr co_material magnesium_alloy{"magnesium alloy", 4.0e10, 0.35, 1800};
constexpr co_material alumina{"alumina", 3.8e11, 0.23, 4000};
constexpr co_material cast_iron{"cast iron", 1.0e11, 0.25, 7000};

using co_law = gd::paper_law<gd::coulomb::spring_only>;

gd::interaction_properties co_interaction(double e, double mu) {
  return {.restitution = e, .friction = mu, .rolling_friction = 0.0, .rolling_damping = 0.0,
          .cohesion_energy_density = 0.0};
}

// Y* of a sphere of this material against an identical one, or against a
// rigid plane (the other body's compliance dropped).
double youngs_effective(const co_material& s, bool rigid_partner) {
  return s.youngs / ((1 - s.poisson * s.poisson) * (rigid_partner ? 1 : 2));
}

// One normal impact, followed step by step: overlap and normal force.
struct normal_impact {
  std::vector<double> time, overlap, force;
  double dt = 0;
  double rebound = 0;  // normal speed after / before
  double max_overlap() const { return *std::max_element(overlap.begin(), overlap.end()); }
  double max_force() const { return *std::max_element(force.begin(), force.end()); }
  double duration() const { return double(overlap.size()) * dt; }
};

template <class Sim, class Sample>
normal_impact follow_normal_impact(Sim& sim, Sample sample, double v_in) {
  normal_impact r;
  r.dt = sim.dt();
  bool started = false;
  double normal_speed = 0;
  for (long s = 0; s < 200000; ++s) {
    sim.run(1);
    double overlap = 0, force = 0;
    sample(overlap, force, normal_speed);
    if (overlap > 0) {
      started = true;
      r.time.push_back(double(s + 1) * r.dt);
      r.overlap.push_back(overlap);
      r.force.push_back(force);
    } else if (started) {
      break;
    }
  }
  REQUIRE(started);
  r.rebound = normal_speed / v_in;
  return r;
}

// The largest deviation of the force history from Hertz theory, over F_max. The
// moment of first touch t0 is placed by the first overlap on the theory's t(d);
// the history is compared on the loading branch t - t0 < t_c/2 and its mirror.
double force_history_error(const normal_impact& r, const hertz_impact& h, double v) {
  const double scale = h.overlap / v;  // t(d) = scale * I(d / d_max)
  const double t0 = r.time.front() - scale * hertz_phase(r.overlap.front() / h.overlap);
  double worst = 0;
  const std::size_t stride = std::max<std::size_t>(1, r.time.size() / 100);
  for (std::size_t k = 0; k < r.time.size(); k += stride) {
    const double tau = std::min(r.time[k] - t0, h.duration - (r.time[k] - t0));
    const double x = tau <= 0 ? 0.0 : hertz_overlap_at(tau / scale);
    worst = std::max(worst, std::fabs(r.force[k] - h.force * std::pow(x, 1.5)) / h.force);
  }
  return worst;
}

void report(const std::string& what, const normal_impact& r, const hertz_impact& h, double history) {
  MESSAGE(what << ": d_max " << r.max_overlap() << " m (Hertz " << h.overlap << ", "
               << 100 * (r.max_overlap() / h.overlap - 1) << "%), F_max " << r.max_force() << " N (Hertz "
               << h.force << ", " << 100 * (r.max_force() / h.force - 1) << "%), t_c " << r.duration()
               << " s (Hertz " << h.duration << ", " << 100 * (r.duration() / h.duration - 1)
               << "%), F(t) within " << history << " F_max, rebound ratio " << r.rebound);
}

}  // namespace

namespace {
// An elastic impact against Hertz theory: peak overlap and force, contact
// time, the whole force-time curve, and a full rebound.
void check_elastic_hertz_impact(const std::string& label, const normal_impact& out, const hertz_impact& h,
                                double approach_speed) {
  const double history = force_history_error(out, h, approach_speed);
  report(label, out, h, history);
  CHECK(out.max_overlap() == doctest::Approx(h.overlap).epsilon(1e-5));
  CHECK(out.max_force() == doctest::Approx(h.force).epsilon(1e-5));
  CHECK(out.duration() == doctest::Approx(h.duration).epsilon(5e-4));
  CHECK(history < 1e-5);
  CHECK(out.rebound == doctest::Approx(1.0).epsilon(1e-6));
}
}  // namespace

// Test 1: two identical spheres, R = 10 mm, each at 10 m/s towards the other;
// elastic (e = 1). With R* = R/2, m* = m/2, Y* = Y/(2(1 - nu^2)) and the approach
// speed v = 20 m/s the Hertz results above apply unchanged.
TEST_CASE("Chung & Ooi test 1: elastic normal impact of two identical spheres follows Hertz theory") {
  for (const co_material& mat : {glass, limestone}) {
    CAPTURE(mat.name);
    const double r = 0.010, v = 10.0, mass = gd::sphere_mass(r, mat.density);
    const gd::material_table table({{.youngs_modulus = mat.youngs, .poisson_ratio = mat.poisson}},
                                   co_interaction(1.0, 0.35));
    const hertz_impact h = hertz_theory(mass / 2, r / 2, youngs_effective(mat, false), 2 * v);
    const double dt = h.duration / 4000;
    gd::particles p;
    p.add({.radius = r, .mass = mass, .position = {-r - 5 * v * dt, 0, 0}, .velocity = {v, 0, 0}});
    p.add({.radius = r, .mass = mass, .position = {r + 5 * v * dt, 0, 0}, .velocity = {-v, 0, 0}});
    auto sim = gd::make_simulation(std::move(p), gd::domain{}, table, co_law{}, gd::velocity_verlet{},
                                   {.dt = dt, .skin = 0.1 * r});
    const normal_impact out = follow_normal_impact(
        sim,
        [&](double& overlap, double& force, double& speed) {
          const auto& q = sim.state();
          overlap = 2 * r - (q.position(1).x - q.position(0).x);
          force = q.force(1).x;
          speed = q.velocity(1).x - q.velocity(0).x;
        },
        2 * v);
    check_elastic_hertz_impact(std::string("test 1, ") + mat.name, out, h, 2 * v);
  }
}

// Test 2: a sphere, R = 0.1 m, onto a rigid plane; elastic. R* = R, m* = m,
// Y* = Y/(1 - nu^2). The benchmark's speed is 0.2 m/s; 1 and 3 m/s add the
// v^(4/5) growth of d_max and the v^(-1/5) fall of t_c.
TEST_CASE("Chung & Ooi test 2: elastic normal impact of a sphere with a rigid plane follows Hertz theory") {
  for (const co_material& mat : {aluminium_alloy, magnesium_alloy})
    for (const double v : {0.2, 1.0, 3.0}) {
      CAPTURE(mat.name);
      CAPTURE(v);
      const double r = 0.10, mass = gd::sphere_mass(r, mat.density);
      const gd::material_table table = sphere_and_rigid_wall(mat.youngs, mat.poisson, co_interaction(1.0, 0.0));
      const hertz_impact h = hertz_theory(mass, r, youngs_effective(mat, true), v);
      const double dt = h.duration / 4000;
      gd::particles p;
      p.add({.radius = r, .mass = mass, .position = {0, 0, r + 5 * v * dt}, .velocity = {0, 0, -v}});
      auto sim = gd::make_simulation(std::move(p), gd::domain{}, table, co_law{}, gd::velocity_verlet{},
                                     {.dt = dt, .skin = 0.01 * r},
                                     gd::plane_wall<co_law>({.normal = gd::axis::z, .position = 0.0, .type = 2}));
      const normal_impact out = follow_normal_impact(
          sim,
          [&](double& overlap, double& force, double& speed) {
            const auto& q = sim.state();
            overlap = r - q.position(0).z;
            force = q.force(0).z;
            speed = q.velocity(0).z;
          },
          v);
      check_elastic_hertz_impact(std::string("test 2, ") + mat.name + ", v = " + std::to_string(v).substr(0, 3) +
                                     " m/s",
                                 out, h, v);
    }
}

// Test 3: a sphere, R = 2.5 mm, onto a rigid plane at 3.9 m/s with damping. The
// dashpot gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*), beta = ln e / sqrt(ln^2 e + pi^2),
// scales with the Hertz stiffness, so the rebound ratio is the same at every
// speed (checked at a tenth of the benchmark's speed too). The beta(e) relation
// is exact for a linear spring; with the Hertz spring the rebound ratio should
// still be e to 1e-4.
namespace {
double restitution_at(const co_material& mat, double e, double v) {
  const double r = 0.0025, mass = gd::sphere_mass(r, mat.density);
  const gd::material_table table = sphere_and_rigid_wall(mat.youngs, mat.poisson, co_interaction(e, 0.0));
  const double dt = hertz_theory(mass, r, youngs_effective(mat, true), v).duration / 4000;
  gd::particles p;
  p.add({.radius = r, .mass = mass, .position = {0, 0, r + 5 * v * dt}, .velocity = {0, 0, -v}});
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, table, co_law{}, gd::velocity_verlet{},
                                 {.dt = dt, .skin = 0.1 * r},
                                 gd::plane_wall<co_law>({.normal = gd::axis::z, .position = 0.0, .type = 2}));
  return follow_normal_impact(
             sim,
             [&](double& overlap, double& force, double& speed) {
               const auto& q = sim.state();
               overlap = r - q.position(0).z;
               force = q.force(0).z;
               speed = q.velocity(0).z;
             },
             v)
      .rebound;
}
}  // namespace

TEST_CASE("Chung & Ooi test 3: the measured coefficient of restitution equals the input e") {
  double worst = 0, worst_speed = 0;
  for (const co_material& mat : {alumina, cast_iron})
    for (int k = 1; k <= 10; ++k) {
      const double e = 0.1 * k;
      CAPTURE(mat.name);
      CAPTURE(e);
      const double measured = restitution_at(mat, e, 3.9), slow = restitution_at(mat, e, 0.39);
      worst = std::max(worst, std::fabs(measured - e));
      worst_speed = std::max(worst_speed, std::fabs(slow - measured));
      CHECK(std::fabs(measured - e) < 1e-4);
      CHECK(std::fabs(slow - measured) < 1e-5);
    }
  MESSAGE("test 3, alumina and cast iron, e = 0.1 ... 1.0: measured e within " << worst
          << " of the input; at 0.39 m/s within " << worst_speed << " of the value at 3.9 m/s");
}

// Test 4: an alumina sphere, R = 2.5 mm, onto a rigid plane at 3.9 m/s, angle
// theta from the normal, mu = 0.092, e = 0.98.
namespace {
struct oblique_rebound {
  double theta = 0, en = 0, et = 0, spin = 0, slip = 0;  // slip: contact-point speed after, v_t' - R w'
};

oblique_rebound oblique_on_plane(double theta, double mu, double e) {
  const co_material& mat = alumina;
  const double r = 0.0025, v = 3.9, mass = gd::sphere_mass(r, mat.density);
  const gd::material_table table = sphere_and_rigid_wall(mat.youngs, mat.poisson, co_interaction(e, mu));
  const double dt = hertz_theory(mass, r, youngs_effective(mat, true), v).duration / 2000;
  const gd::vec3d vin{v * std::sin(theta), 0, -v * std::cos(theta)};
  gd::particles p;
  p.add({.radius = r, .mass = mass, .position = {0, 0, r - 5 * dt * vin.z}, .velocity = vin});
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, table, co_law{}, gd::velocity_verlet{},
                                 {.dt = dt, .skin = 0.1 * r},
                                 gd::plane_wall<co_law>({.normal = gd::axis::z, .position = 0.0, .type = 2}));
  bool started = false;
  for (long s = 0; s < 200000; ++s) {
    sim.run(1);
    const bool touching = sim.external<0>().touching() > 0;
    if (touching) started = true;
    else if (started) break;
  }
  REQUIRE(started);
  const auto& q = sim.state();
  oblique_rebound o;
  o.theta = theta;
  o.en = q.velocity(0).z / (v * std::cos(theta));
  o.et = q.velocity(0).x / vin.x;
  o.spin = q.angular_velocity(0).y;
  o.slip = q.velocity(0).x - r * o.spin;
  return o;
}
}  // namespace

// Rigid-body impulse theory (Maw, Barber & Fawcett 1976, their limit of gross
// sliding; the same as Walton's for a sphere without initial spin). The normal
// impulse is P_n = m (1 + e) v_n. If the contact slides throughout, the tangential
// impulse is mu P_n, so
//   v_t' = v_t - mu (1 + e) v_n           e_t = v_t'/v_t = 1 - mu (1 + e) / tan(theta)
//   w' R = (5/2) mu (1 + e) v_n           (I = (2/5) m R^2)
// and the contact point still slips after impact, v_t' - w' R >= 0, while
//   tan(theta) >= (7/2) mu (1 + e),
// here theta >= 32.5 degrees. Below it, rigid-body theory has the contact point
// stop (e_t = 5/7); with tangential compliance (Maw et al.) the tangential
// spring oscillates during the contact instead, the contact point rebounds
// backwards over part of that range and e_t dips below 5/7 before the rise of
// gross sliding, a minimum that lies below the transition. Whatever
// the regime, Coulomb's law bounds the tangential impulse, |P_t| <= mu P_n, and
// the tangential and rotational energy cannot grow, which with
// P_t = (2/7)(1 + b) m v_t, b the contact point's rebound ratio <= 1, bounds
// e_t = (5 - 2 b)/7 >= 3/7.
//
// The library's tangential model is not the Mindlin-Deresiewicz one that Maw et
// al. integrate: the force is -k_t(d) xi with the no-slip stiffness
// k_t = 8 G* a of the current contact radius applied to the whole stored
// displacement (not incrementally), with no micro-slip annulus softening it as
// |F_t| approaches mu F_n, a tangential dashpot, a Coulomb limit on the spring
// part only and against |F_n| including the normal dashpot (LIGGGHTS 3.8.0), and
// the torque arm R - d/2. So only gross sliding is compared in numbers: e_t to
// 2e-4, and w' to 3e-3, short of the rigid-body value by about the arm's d/(2R)
// and by the short stick phase in which k_t |xi| first builds up to mu F_n. The
// sticking regime is compared in its trends. The Coulomb bound on the impulse
// holds to 5e-4: the limit is taken against |F_n|, whose attractive dashpot
// tail at separation makes the integral of |F_n| exceed P_n (by 8e-5 here), and
// LIGGGHTS adds the dashpot, uncapped, on steps where the spring is under the
// limit.
TEST_CASE("Chung & Ooi test 4: oblique impact on a plane against rigid-body and compliant-sphere theory") {
  const double mu = 0.092, e = 0.98, r = 0.0025, v = 3.9;
  const double critical = std::atan(3.5 * mu * (1 + e));
  std::vector<oblique_rebound> sweep;
  double worst_et = 0, worst_spin = 0, worst_impulse = 0, worst_en = 0, reversal = 0;
  for (int angle = 5; angle <= 85; angle += 5) {
    CAPTURE(angle);
    const oblique_rebound o = oblique_on_plane(angle * pi / 180, mu, e);
    sweep.push_back(o);
    const double vn = v * std::cos(o.theta), vt = v * std::sin(o.theta);
    const double et_sliding = 1 - mu * (1 + o.en) / std::tan(o.theta);
    const double spin_sliding = 2.5 * mu * (1 + o.en) * vn / r;
    const double impulse = (1 - o.et) * vt / (mu * (1 + o.en) * vn);  // P_t / (mu P_n)
    worst_en = std::max(worst_en, std::fabs(o.en - e));
    worst_impulse = std::max(worst_impulse, impulse - 1);
    CHECK(std::fabs(o.en - e) < 1e-4);
    CHECK(impulse <= 1 + 5e-4);
    CHECK(o.et < 1.0);
    CHECK(o.et >= 3.0 / 7.0);
    if (o.theta > critical) {
      worst_et = std::max(worst_et, std::fabs(o.et - et_sliding));
      worst_spin = std::max(worst_spin, std::fabs(o.spin / spin_sliding - 1));
      CHECK(std::fabs(o.et - et_sliding) < 2e-4);
      CHECK(o.spin == doctest::Approx(spin_sliding).epsilon(3e-3));
      CHECK(o.slip > 0);
    } else {
      reversal = std::min(reversal, o.slip / vt);
    }
    MESSAGE("test 4, " << angle << " degrees: e_n " << o.en << ", e_t " << o.et << " (gross sliding "
                       << et_sliding << "), w' " << o.spin << " rad/s (gross sliding " << spin_sliding
                       << "), contact point after/before " << o.slip / vt);
  }
  // w' grows with v_t while the contact sticks and falls with v_n once it slides
  // throughout, peaking at the transition; e_t grows towards 1 in gross sliding.
  std::size_t peak = 0, dip = 0;
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    if (sweep[k].spin > sweep[peak].spin) peak = k;
    if (sweep[k].et < sweep[dip].et) dip = k;
    if (k == 0) continue;
    if (sweep[k].theta <= critical) CHECK(sweep[k].spin > sweep[k - 1].spin);
    if (sweep[k - 1].theta > critical) {
      CHECK(sweep[k].spin < sweep[k - 1].spin);
      CHECK(sweep[k].et > sweep[k - 1].et);
    }
  }
  CHECK(std::fabs(sweep[peak].theta - critical) < 5 * pi / 180);
  CHECK(sweep[dip].theta < critical);
  CHECK(sweep[dip].et < 5.0 / 7.0);
  CHECK(reversal < -0.1);
  MESSAGE("test 4: gross sliding (theta > " << critical * 180 / pi << " degrees): e_t within " << worst_et
          << ", w' within " << worst_spin << " relative of rigid-body theory; e_n within " << worst_en
          << " of 0.98; P_t/(mu P_n) - 1 at most " << worst_impulse << "; w' peaks at "
          << sweep[peak].theta * 180 / pi << " degrees; e_t lowest (" << sweep[dip].et << ") at "
          << sweep[dip].theta * 180 / pi << " degrees; contact point reversed by up to " << -reversal
          << " of v_t while sticking");
}
