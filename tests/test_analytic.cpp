// Physics against closed-form results: Hertz collision time, restitution,
// conservation laws, and the sliding-to-rolling transition of a sphere on a
// plane.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <graindem/graindem.hpp>

#include "support/paper.hpp"

namespace gd = graindem;
using gd::test::density;
using gd::test::radius;

namespace {

const double mass = gd::sphere_mass(radius, density);

gd::material_table materials(double e, double mu = 0.0) {
  return gd::material_table({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}},
                            {.restitution = e, .friction = mu});
}

gd::particles pair_head_on(double relative_speed, double gap = 1e-5) {
  gd::particles p;
  const double x = radius + gap / 2;
  p.add({.radius = radius, .mass = mass, .position = {-x, 0, 0}, .velocity = {relative_speed / 2, 0, 0}});
  p.add({.radius = radius, .mass = mass, .position = {x, 0, 0}, .velocity = {-relative_speed / 2, 0, 0}});
  return p;
}

gd::particles above_floor(double speed, double gap = 1e-5) {
  gd::particles p;
  p.add({.radius = radius, .mass = mass, .position = {0, 0, radius + gap}, .velocity = {0, 0, -speed}});
  return p;
}

using normal_only = gd::contact_law<gd::hertz>;

// 2.94 (m*^2 / ((16/15)^2 Y*^2 R* v))^(1/5), the paper's contact time.
double hertz_contact_time(double meff, double reff, double yeff, double v) {
  return 2.94 * std::pow(meff * meff / (std::pow(16.0 / 15.0, 2) * yeff * yeff * reff * v), 0.2);
}

// Steps with overlap times dt, and the normal speed ratio after separation.
struct collision {
  double duration = 0;
  double rebound = 0;
};

template <class Sim, class Overlap, class Normal>
collision collide(Sim& sim, Overlap overlapping, Normal normal_speed, double v_in) {
  long in_contact = 0;
  bool started = false;
  for (long s = 0; s < 2000000; ++s) {
    sim.run(1);
    if (overlapping()) {
      started = true;
      ++in_contact;
    } else if (started) {
      break;
    }
  }
  REQUIRE(started);
  return {double(in_contact) * sim.dt(), normal_speed() / v_in};
}

}  // namespace

TEST_CASE("undamped Hertz collision time matches 2.94 (m*^2/((16/15)^2 Y*^2 R* v))^(1/5) within 0.5%") {
  const auto m = materials(1.0);
  const double yeff = m.mixed(1, 1).youngs_effective;
  for (double v : {0.1, 1.0, 5.0}) {
    CAPTURE(v);
    const double expected_pp = hertz_contact_time(mass / 2, radius / 2, yeff, v);
    const double dt = expected_pp / 4000;
    auto pp = gd::make_simulation(pair_head_on(v), gd::domain{}, m, normal_only{}, gd::velocity_verlet{},
                                  {.dt = dt});
    const collision c = collide(
        pp, [&] { return pp.state().position(1).x - pp.state().position(0).x < 2 * radius; },
        [&] { return pp.state().velocity(1).x - pp.state().velocity(0).x; }, v);
    CHECK(c.duration == doctest::Approx(expected_pp).epsilon(0.005));
    CHECK(c.rebound == doctest::Approx(1.0).epsilon(1e-6));

    const double expected_pw = hertz_contact_time(mass, radius, yeff, v);
    auto pw = gd::make_simulation(above_floor(v), gd::domain{}, m, normal_only{}, gd::velocity_verlet{},
                                  {.dt = dt}, gd::plane_wall<normal_only>({.normal = gd::axis::z}));
    const collision w = collide(
        pw, [&] { return pw.state().position(0).z < radius; }, [&] { return pw.state().velocity(0).z; }, v);
    CHECK(w.duration == doctest::Approx(expected_pw).epsilon(0.005));
    std::printf("  v = %g m/s: contact time sphere-sphere %.6g s (formula %.6g), sphere-wall %.6g s (formula %.6g)\n",
                v, c.duration, expected_pp, w.duration, expected_pw);
  }
}

TEST_CASE("coefficient of restitution is reproduced within 1e-3 (limitForce off)") {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    CAPTURE(e);
    const auto m = materials(e);
    const double v = 0.5;
    const double dt = 1e-7;
    auto pp = gd::make_simulation(pair_head_on(v), gd::domain{}, m, normal_only{}, gd::velocity_verlet{},
                                  {.dt = dt});
    const collision c = collide(
        pp, [&] { return pp.state().position(1).x - pp.state().position(0).x < 2 * radius; },
        [&] { return pp.state().velocity(1).x - pp.state().velocity(0).x; }, v);
    auto pw = gd::make_simulation(above_floor(v), gd::domain{}, m, normal_only{}, gd::velocity_verlet{},
                                  {.dt = dt}, gd::plane_wall<normal_only>({.normal = gd::axis::z}));
    const collision w = collide(
        pw, [&] { return pw.state().position(0).z < radius; }, [&] { return pw.state().velocity(0).z; }, v);
    std::printf("  e = %.1f: sphere-sphere %.5f, sphere-wall %.5f\n", e, c.rebound, w.rebound);
    CHECK(std::fabs(c.rebound - e) < 1e-3);
    CHECK(std::fabs(w.rebound - e) < 1e-3);
  }
}

namespace {

// Elastic Hertz energy stored in all overlapping pairs: (8/15) Y* sqrt(R*) d^(5/2).
template <class Sim>
double elastic_energy(const Sim& sim) {
  const auto& p = sim.state();
  const auto& list = sim.neighbors();
  const gd::image_shifts shifts(sim.box());
  double u = 0;
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::size_t j = list.partner(k);
      const gd::vec3d d = p.position(i) - (p.position(j) + shifts.shift[list.image(k)]);
      const double overlap = p.radius(i) + p.radius(j) - gd::norm(d);
      if (overlap <= 0) continue;
      const double reff = p.radius(i) * p.radius(j) / (p.radius(i) + p.radius(j));
      const double yeff = sim.materials().mixed(p.type()[i], p.type()[j]).youngs_effective;
      u += 8.0 / 15.0 * yeff * std::sqrt(reff) * std::pow(overlap, 2.5);
    }
  return u;
}

gd::particles random_gas(std::size_t n, double box, double speed, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  gd::particles p;
  while (p.size() < n) {
    const gd::vec3d x{u(rng) * box, u(rng) * box, u(rng) * box};
    bool free = true;
    for (std::size_t i = 0; i < p.size() && free; ++i) {
      gd::vec3d d = x - p.position(i);
      for (int a = 0; a < 3; ++a) gd::component(d, a) -= box * std::round(gd::component(d, a) / box);
      free = gd::norm(d) > 2.2 * radius;
    }
    if (free)
      p.add({.radius = radius, .mass = mass, .position = x,
             .velocity = {speed * (2 * u(rng) - 1), speed * (2 * u(rng) - 1), speed * (2 * u(rng) - 1)},
             .angular_velocity = {100 * (2 * u(rng) - 1), 100 * (2 * u(rng) - 1), 100 * (2 * u(rng) - 1)}});
  }
  return p;
}

gd::domain periodic_cube(double box) {
  gd::domain d;
  for (auto& a : d.axes) a = {gd::axis_kind::periodic, 0.0, box};
  return d;
}

}  // namespace

TEST_CASE("total energy is conserved to 1e-6 over many elastic frictionless collisions") {
  const double box = 0.015;
  auto sim = gd::make_simulation(random_gas(60, box, 0.5, 7), periodic_cube(box), materials(1.0),
                                 normal_only{}, gd::velocity_verlet{}, {.dt = 2e-7});
  const double e0 = sim.translational_kinetic_energy() + elastic_energy(sim);
  double worst = 0;
  long collisions = 0;
  std::size_t previous = 0;
  for (int s = 0; s < 500000; ++s) {
    sim.run(1);
    if (sim.contact_count() > previous) collisions += long(sim.contact_count() - previous);
    previous = sim.contact_count();
    if (s % 50 == 0) {
      const double e = sim.translational_kinetic_energy() + elastic_energy(sim);
      worst = std::max(worst, std::fabs(e - e0) / e0);
    }
  }
  std::printf("  %ld collisions, largest relative energy deviation %.3g\n", collisions, worst);
  CHECK(collisions >= 200);
  CHECK(worst < 1e-6);
}

TEST_CASE("linear and angular momentum are conserved to round-off in free pair collisions") {
  using law = gd::paper_law<gd::coulomb::total_force>;
  const gd::material_table m = gd::test::paper_materials();
  gd::particles p;
  p.add({.radius = radius, .mass = mass, .position = {-1.4e-3, 1.1e-3, 2e-4}, .velocity = {0.4, -0.1, 0},
         .angular_velocity = {-30, 0, 80}});
  p.add({.radius = 0.8 * radius, .mass = gd::sphere_mass(0.8 * radius, density), .position = {1.2e-3, -6e-4, -1e-4},
         .velocity = {-0.3, 0.15, 0.05}, .angular_velocity = {0, 60, 0}});
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, m, law{}, gd::velocity_verlet{}, {.dt = 1e-6});
  auto momenta = [&](double& scale_p, double& scale_l) {
    const auto& q = sim.state();
    gd::vec3d P{}, L{};
    scale_p = scale_l = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const gd::vec3d mv = q.velocity(i) * q.mass(i);
      const gd::vec3d spin = q.angular_velocity(i) * gd::sphere_inertia(q.mass(i), q.radius(i));
      P += mv;
      L += gd::cross(q.position(i), mv) + spin;
      scale_p += gd::norm(mv);
      scale_l += gd::norm(q.position(i)) * gd::norm(mv) + gd::norm(spin);
    }
    return std::pair{P, L};
  };
  double sp, sl;
  const auto [P0, L0] = momenta(sp, sl);
  double worst_p = 0, worst_l = 0;
  std::size_t max_contacts = 0;
  for (int s = 0; s < 4000; ++s) {
    sim.run(1);
    max_contacts = std::max(max_contacts, sim.contact_count());
    const auto [P, L] = momenta(sp, sl);
    worst_p = std::max(worst_p, gd::norm(P - P0) / sp);
    worst_l = std::max(worst_l, gd::norm(L - L0) / sl);
  }
  std::printf("  relative change: linear momentum %.3g, angular momentum %.3g\n", worst_p, worst_l);
  CHECK(max_contacts == 1);
  CHECK(worst_p < 1e-14);
  CHECK(worst_l < 1e-12);
}

namespace {

struct transition {
  double speed = 0;     // speed when slipping stops
  double distance = 0;  // distance travelled until then
};

// A sphere launched without spin along a floor under gravity: returns where
// and at what speed it stops slipping.
template <class Limit>
transition slide_to_roll(double v0, double mu, double g) {
  using law = gd::contact_law<gd::hertz, gd::tangential_history<Limit>>;
  const gd::material_table m = materials(0.5, mu);
  const double yeff = m.mixed(1, 1).youngs_effective;
  const double overlap = std::pow(3 * mass * g / (4 * yeff * std::sqrt(radius)), 2.0 / 3.0);
  gd::particles p;
  p.add({.radius = radius, .mass = mass, .position = {0, 0, radius - overlap}, .velocity = {v0, 0, 0}});
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, m, law{}, gd::velocity_verlet{}, {.dt = 1e-6},
                                 gd::gravity{{0, 0, -g}}, gd::plane_wall<law>({.normal = gd::axis::z}));
  for (long s = 0; s < 1000000; ++s) {
    sim.run(1);
    const auto& q = sim.state();
    const double arm = q.position(0).z;  // the contact arm at a floor: the centre's height
    const double slip = q.velocity(0).x - arm * q.angular_velocity(0).y;
    if (slip <= 1e-3 * v0) return {q.velocity(0).x, q.position(0).x};
  }
  FAIL("the sphere never stopped slipping");
  return {};
}

}  // namespace

TEST_CASE("a sliding sphere starts rolling at 5/7 v0 after 12 v0^2/(49 mu g)") {
  const double v0 = 0.5, mu = 0.5, g = 9.81;
  const double speed = 5.0 / 7.0 * v0;
  const double distance = 12 * v0 * v0 / (49 * mu * g);
  const transition t = slide_to_roll<gd::coulomb::total_force>(v0, mu, g);
  const transition s = slide_to_roll<gd::coulomb::spring_only>(v0, mu, g);
  std::printf("  total_force: speed %.6g (5/7 v0 = %.6g, %+.3g%%), distance %.6g m (%.6g, %+.3g%%)\n", t.speed,
              speed, 100 * (t.speed / speed - 1), t.distance, distance, 100 * (t.distance / distance - 1));
  std::printf("  spring_only: speed %.6g (%+.3g%%), distance %.6g m (%+.3g%%)\n", s.speed,
              100 * (s.speed / speed - 1), s.distance, 100 * (s.distance / distance - 1));
  CHECK(t.speed == doctest::Approx(speed).epsilon(0.01));
  CHECK(t.distance == doctest::Approx(distance).epsilon(0.01));
}
