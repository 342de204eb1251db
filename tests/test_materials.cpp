// Material mixing, time-step estimates and the errors for invalid input.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include <graindem/graindem.hpp>

#include "support/errors.hpp"
#include "support/paper.hpp"

namespace gd = graindem;

namespace {
template <class F>
std::string error_of(F&& f) {
  return gd::test::message_of<gd::configuration_error>(std::forward<F>(f));
}
using gd::test::contains;
}  // namespace

TEST_CASE("pair mixing follows LIGGGHTS' Y*, G* and beta") {
  gd::material_table m({{5e6, 0.2}, {2e7, 0.35}}, {.restitution = 0.5});
  m.set_interaction(1, 2, {.restitution = 0.3, .friction = 0.7});
  const auto& k = m.mixed(1, 2);
  CHECK(k.youngs_effective == doctest::Approx(1.0 / ((1 - 0.04) / 5e6 + (1 - 0.35 * 0.35) / 2e7)));
  CHECK(k.shear_effective == doctest::Approx(1.0 / (2 * 1.8 * 1.2 / 5e6 + 2 * 1.65 * 1.35 / 2e7)));
  const double l = std::log(0.3);
  CHECK(k.beta == doctest::Approx(l / std::sqrt(l * l + M_PI * M_PI)));
  CHECK(k.friction == 0.7);
  CHECK(m.mixed(2, 1).friction == 0.7);  // symmetric
  CHECK(m.mixed(1, 1).friction == 0.0);
  CHECK(m.mixed(1, 1).beta < 0);
  CHECK(gd::material_table({{5e6, 0.2}}, {.restitution = 1.0}).mixed(1, 1).beta == 0.0);
}

TEST_CASE("the paper's pouring material: e = 0 by default, the authors' 0.06 on request, no rolling damping") {
  const auto table = gd::paper::materials().mixed(1, 1);
  const auto pour = gd::paper::pouring_materials().mixed(1, 1);
  const auto authors = gd::paper::pouring_materials(0.06).mixed(1, 1);
  CHECK(pour.beta == -1.0);  // e = 0: LIGGGHTS' limit, critical damping
  const double l = std::log(0.06);
  CHECK(authors.beta == doctest::Approx(l / std::sqrt(l * l + M_PI * M_PI)).epsilon(1e-15));
  CHECK(authors.beta > pour.beta);
  CHECK(authors.beta < table.beta);  // less elastic than the table's e = 0.5
  for (const auto& k : {pour, authors}) {
    CHECK(k.rolling_damping == 0.0);
    // everything else is the table's
    CHECK(k.youngs_effective == table.youngs_effective);
    CHECK(k.shear_effective == table.shear_effective);
    CHECK(k.friction == table.friction);
    CHECK(k.rolling_friction == table.rolling_friction);
    CHECK(k.cohesion_energy_density == table.cohesion_energy_density);
  }
  CHECK(table.rolling_damping == 2.0);
  CHECK(contains(error_of([] { gd::paper::pouring_materials(1.5); }), "coefficient of restitution 1.5"));
}

TEST_CASE("invalid materials are refused with a message naming the value") {
  const gd::interaction_properties ok{};
  CHECK(contains(error_of([&] { gd::material_table({{0.0, 0.2}}, ok); }), "Young's modulus 0 Pa"));
  CHECK(contains(error_of([&] { gd::material_table({{-5e6, 0.2}}, ok); }), "Young's modulus -5000000 Pa"));
  CHECK(contains(error_of([&] { gd::material_table({{NAN, 0.2}}, ok); }), "Young's modulus nan"));
  CHECK(contains(error_of([&] { gd::material_table({{5e6, 0.6}}, ok); }), "Poisson ratio 0.6 is outside [0, 0.5]"));
  CHECK(contains(error_of([&] { gd::material_table({{5e6, -0.1}}, ok); }), "Poisson ratio -0.1"));
  // e = 0 is the limit beta = -1 (the paper pours with it); below 0 is refused
  CHECK(gd::material_table({{5e6, 0.2}}, {.restitution = 0.0}).mixed(1, 1).beta == -1.0);
  CHECK(contains(error_of([&] { gd::material_table({{5e6, 0.2}}, {.restitution = -0.1}); }),
                 "coefficient of restitution -0.1 is outside [0, 1]"));
  CHECK(contains(error_of([&] { gd::material_table({{5e6, 0.2}}, {.restitution = 1.2}); }),
                 "coefficient of restitution 1.2"));
  CHECK(contains(error_of([&] { gd::material_table({{5e6, 0.2}}, {.friction = -1}); }), "friction coefficient -1"));
  CHECK(contains(error_of([&] { gd::material_table({{5e6, 0.2}}, {.rolling_friction = -0.1}); }),
                 "rolling friction coefficient -0.1"));
  CHECK(contains(error_of([&] { gd::material_table({{5e6, 0.2}}, {.rolling_damping = -2}); }),
                 "rolling viscous damping -2"));
  CHECK(contains(error_of([&] { gd::material_table({{5e6, 0.2}}, {.cohesion_energy_density = -1}); }),
                 "cohesion energy density -1"));
  CHECK(contains(error_of([&] { gd::material_table({}, ok); }), "at least one type"));
  gd::material_table m({{5e6, 0.2}}, ok);
  CHECK(contains(error_of([&] { m.set_interaction(1, 3, ok); }), "material type 3 is not defined"));
  CHECK(contains(error_of([&] { m.set_interaction(1, 1, {.restitution = -0.5}); }), "types 1 and 1"));
}

TEST_CASE("invalid particles are refused with a message naming the particle") {
  gd::particles p;
  CHECK(contains(error_of([&] { p.add({.id = 7, .radius = -1e-3, .mass = 1}); }), "particle 7: radius -0.001"));
  CHECK(contains(error_of([&] { p.add({.id = 7, .radius = 0, .mass = 1}); }), "radius 0"));
  CHECK(contains(error_of([&] { p.add({.id = 8, .radius = 1e-3, .mass = 0}); }), "particle 8: mass 0"));
  CHECK(contains(error_of([&] { p.add({.id = 9, .type = 0, .radius = 1e-3, .mass = 1}); }), "type 0"));
  CHECK(contains(error_of([&] { p.add({.id = 10, .radius = 1e-3, .mass = 1, .position = {NAN, 0, 0}}); }),
                 "particle 10: position"));
  CHECK(contains(error_of([&] { p.add({.id = -5, .radius = 1e-3, .mass = 1}); }), "id -5"));
  p.add({.id = 3, .radius = 1e-3, .mass = 1});
  CHECK(contains(error_of([&] { p.add({.id = 3, .radius = 1e-3, .mass = 1}); }), "id 3 is used twice"));
  CHECK(p.size() == 1);  // nothing was added by the failures
}

TEST_CASE("Rayleigh and Hertz times as LIGGGHTS estimates them") {
  using gd::test::radius;
  const double tr = gd::rayleigh_time(radius, 2500, 5e6, 0.2);
  const double g = 5e6 / 2.4;
  CHECK(tr == doctest::Approx(M_PI * radius * std::sqrt(2500 / g) / (0.1631 * 0.2 + 0.8766)));
  CHECK(tr == doctest::Approx(1.4958e-4).epsilon(1e-3));
  const double m = gd::sphere_mass(radius, 2500);
  const double yeff = 5e6 / (2 * (1 - 0.04));
  CHECK(gd::hertz_time(m, radius, yeff, 20) ==
        doctest::Approx(2.87 * std::pow(m * m / (radius / 2 * yeff * yeff * 20), 0.2)));
  CHECK(std::isinf(gd::hertz_time(m, radius, yeff, 0)));

  gd::particles p;
  p.add({.radius = radius, .mass = m, .velocity = {3, 0, 0}});
  const auto e = gd::estimate_time_step(p, gd::test::paper_materials());
  CHECK(e.rayleigh == doctest::Approx(tr));
  CHECK(e.relative_speed == doctest::Approx(6));
  const auto f = gd::estimate_time_step(p, gd::test::paper_materials(), 10.0);
  CHECK(f.relative_speed == doctest::Approx(20));
}

TEST_CASE("the time-step guard refuses an unsafe dt, naming both times, unless overridden") {
  using gd::test::radius;
  gd::particles p;
  p.add({.radius = radius, .mass = gd::sphere_mass(radius, 2500), .velocity = {1, 0, 0}});
  const auto m = gd::test::paper_materials();
  gd::time_step_guard guard;
  CHECK(error_of([&] { guard.check(p, m, 1e-6); }).empty());
  const std::string msg = error_of([&] { guard.check(p, m, 1e-4); });
  CHECK(contains(msg, "time step 0.0001 s exceeds 0.2 of the Rayleigh time 0.0001496"));
  CHECK(contains(msg, "Hertz time"));
  CHECK(contains(msg, "allow_unsafe"));
  guard.allow_unsafe = true;
  CHECK(error_of([&] { guard.check(p, m, 1e-4); }).empty());
  CHECK(contains(error_of([&] { guard.check(p, m, -1e-6); }), "time step -1e-06 s must be positive"));

  // A run refuses to start with an unsafe dt.
  using law = gd::contact_law<gd::hertz>;
  auto sim = gd::make_simulation(p, gd::domain{}, m, law{}, gd::velocity_verlet{}, {.dt = 1e-4});
  CHECK(contains(error_of([&] { sim.run(1); }), "exceeds 0.2 of the Rayleigh time"));
  CHECK(sim.step_count() == 0);
}

TEST_CASE("invalid simulation settings are refused") {
  using law = gd::contact_law<gd::hertz>;
  const auto m = gd::test::paper_materials();
  gd::particles p;
  p.add({.type = 2, .radius = 1e-3, .mass = 1e-5});
  CHECK(contains(error_of([&] { gd::make_simulation(p, gd::domain{}, m, law{}, gd::velocity_verlet{}, {}); }),
                 "material type 2 is not defined"));
  gd::particles q;
  q.add({.radius = 1e-3, .mass = 1e-5});
  CHECK(contains(error_of([&] { gd::make_simulation(q, gd::domain{}, m, law{}, gd::velocity_verlet{}, {.skin = -1}); }),
                 "skin -1"));
  gd::domain bad;
  bad.axes[0] = {gd::axis_kind::periodic, 1.0, 0.0};
  CHECK(contains(error_of([&] { gd::make_simulation(q, bad, m, law{}, gd::velocity_verlet{}, {}); }),
                 "axis x: bounds [1, 0]"));
  CHECK(contains(error_of([&] { gd::plane_wall<law>({.position = INFINITY}); }), "plane wall position inf"));
  CHECK(contains(error_of([&] { gd::gravity::from_direction(1.625, {0, 0, 0}); }), "gravity direction"));
  CHECK(contains(error_of([&] {
                   auto s = gd::make_simulation(q, gd::domain{}, m, law{},
                                                gd::limited_velocity_verlet{.max_displacement = 0}, {});
                   s.run(1);
                 }),
                 "max_displacement 0 m"));
  auto s = gd::make_simulation(q, gd::domain{}, m, law{}, gd::velocity_verlet{}, {});
  CHECK(contains(error_of([&] { s.run(-3); }), "run of -3 steps"));
  // A periodic box shorter than twice the cutoff cannot be represented.
  gd::domain tiny;
  tiny.axes[0] = {gd::axis_kind::periodic, 0.0, 3e-3};
  gd::particles two;
  two.add({.radius = 1e-3, .mass = 1e-5});
  two.add({.radius = 1e-3, .mass = 1e-5, .position = {1.5e-3, 0, 0}});
  auto t = gd::make_simulation(two, tiny, m, law{}, gd::velocity_verlet{}, {.skin = 5e-4});
  CHECK(contains(error_of([&] { t.run(1); }), "periodic axis x has length 0.003 m, less than twice"));
}
