// Prescribed motion of groups, the displacement-limited integrator, and the
// handling of lost and non-finite particles.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include <graindem/graindem.hpp>

#include "support/errors.hpp"
#include "support/paper.hpp"

namespace gd = graindem;
using gd::test::radius;

namespace {
const double mass = gd::sphere_mass(radius, 2500);
using normal_only = gd::contact_law<gd::hertz>;

gd::material_table elastic(double e) {
  return gd::material_table({{5e6, 0.2}}, {.restitution = e});
}
}  // namespace

TEST_CASE("a frozen sphere stays put, is felt as infinitely massive, and reports its force") {
  gd::particles p;
  p.add({.id = 1, .radius = radius, .mass = mass});
  p.add({.id = 2, .radius = radius, .mass = mass, .position = {0, 0, 2 * radius + 1e-6}, .velocity = {0, 0, -0.3}});
  const auto base = p.define_group("base");
  p.add_to_group(base, [&](std::size_t i) { return p.id()[i] == 1; });
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, elastic(0.6), normal_only{}, gd::velocity_verlet{},
                                 {.dt = 1e-7});
  CHECK(sim.drive(base, gd::frozen{}) == 1);
  double min_force = 0;
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    sim.run(1);
    min_force = std::min(min_force, sim.state().force(0).z);
    touched = touched || sim.contact_count() > 0;
    if (touched && sim.contact_count() == 0) break;
  }
  const auto& q = sim.state();
  CHECK(q.position(0).z == 0.0);
  CHECK(q.velocity(0).z == 0.0);
  CHECK(min_force < -0.01);  // pushed down by the moving sphere, and reported
  // an infinitely massive partner: rebound ratio e, as off a wall
  CHECK(q.velocity(1).z / 0.3 == doctest::Approx(0.6).epsilon(2e-3));
}

TEST_CASE("prescribed velocity and trajectory move a group exactly; release returns it to the integrator") {
  gd::particles p;
  for (int i = 0; i < 4; ++i)
    p.add({.id = i + 1, .radius = radius, .mass = mass, .position = {0.01 * i, 0, 0}});
  const auto piston = p.define_group("piston");
  const auto floor = p.define_group("floor");
  p.add_to_group(piston, [&](std::size_t i) { return i < 2; });
  p.add_to_group(floor, [&](std::size_t i) { return i == 2; });
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, elastic(0.5), normal_only{}, gd::velocity_verlet{},
                                 {.dt = 1e-6}, gd::gravity{{0, 0, -1.625}});
  sim.drive(piston, gd::prescribed_velocity{.velocity = {0, 10, 0}});
  const double A = 5e-4, f = 30;
  sim.drive(floor, gd::prescribed_trajectory{
                       [=](double t) { return gd::vec3d{0, 0, A * std::sin(2 * M_PI * f * t)}; },
                       [=](double t) { return gd::vec3d{0, 0, A * 2 * M_PI * f * std::cos(2 * M_PI * f * t)}; }});
  CHECK_THROWS_AS(sim.drive(piston, gd::frozen{}), gd::configuration_error);  // already driven
  sim.run(1000);
  const auto& q = sim.state();
  CHECK(q.position(0).y == doctest::Approx(10 * 1e-3).epsilon(1e-12));
  CHECK(q.velocity(1).y == 10.0);
  CHECK(q.position(2).z == doctest::Approx(A * std::sin(2 * M_PI * f * 1e-3)).epsilon(1e-12));
  CHECK(q.velocity(2).z == doctest::Approx(A * 2 * M_PI * f * std::cos(2 * M_PI * f * 1e-3)).epsilon(1e-12));
  CHECK(q.velocity(3).z == doctest::Approx(-1.625 * 1e-3).epsilon(1e-9));  // free particle falls
  sim.release(piston);
  sim.run(1000);
  CHECK(sim.state().velocity(0).y == doctest::Approx(10.0));
  CHECK(sim.state().velocity(0).z == doctest::Approx(-1.625 * 1e-3).epsilon(1e-9));  // integrated again
  CHECK(sim.state().position(2).z == doctest::Approx(A * std::sin(2 * M_PI * f * 2e-3)).epsilon(1e-12));
}

TEST_CASE("limited_velocity_verlet caps the displacement per step and counts the cappings") {
  gd::particles p;
  // two spheres overlapping by 40% of a radius: plain Verlet would fire them apart
  p.add({.radius = radius, .mass = mass});
  p.add({.radius = radius, .mass = mass, .position = {1.6 * radius, 0, 0}});
  const double cap = 1e-7;
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, elastic(0.5), normal_only{},
                                 gd::limited_velocity_verlet{.max_displacement = cap}, {.dt = 1e-6});
  double worst = 0;
  for (int s = 0; s < 100; ++s) {
    const double x0 = sim.state().position(1).x;
    sim.run(1);
    worst = std::max(worst, std::fabs(sim.state().position(1).x - x0));
  }
  CHECK(worst <= cap * (1 + 1e-12));
  CHECK(sim.integrator_state().limited > 100);
  CHECK(gd::norm(sim.state().velocity(1)) <= cap / 1e-6 * (1 + 1e-12));
}

TEST_CASE("a particle leaving a bounded axis stops the run, or is removed and reported") {
  auto make = [](gd::lost_particle_policy policy) {
    gd::particles p;
    p.add({.id = 5, .radius = radius, .mass = mass, .position = {0, 0, 0.009}, .velocity = {0, 0, 1}});
    p.add({.id = 6, .radius = radius, .mass = mass});
    gd::domain d;
    d.axes[2] = {gd::axis_kind::bounded, -0.01, 0.01};
    d.on_lost = policy;
    return gd::make_simulation(std::move(p), d, elastic(0.5), normal_only{}, gd::velocity_verlet{}, {.dt = 1e-6});
  };
  auto stop = make(gd::lost_particle_policy::stop);
  const std::string msg = gd::test::message_of<gd::instability_error>([&] { stop.run(3000); });
  CHECK(msg.find("particle 5 left the domain at step") != std::string::npos);
  CHECK(msg.find("remove_and_report") != std::string::npos);

  auto remove = make(gd::lost_particle_policy::remove_and_report);
  remove.run(3000);
  CHECK(remove.state().size() == 1);
  REQUIRE(remove.lost().size() == 1);
  CHECK(remove.lost()[0].last_state.id == 5);
  CHECK(remove.lost()[0].last_state.position.z >= 0.01);
  CHECK(remove.lost()[0].step > 1000);
}

TEST_CASE("a non-finite state stops the run with a message naming the particle and step") {
  gd::particles p;
  p.add({.id = 11, .radius = radius, .mass = mass});
  p.add({.id = 12, .radius = radius, .mass = mass, .position = {0.01, 0, 0}});
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, elastic(0.5), normal_only{}, gd::velocity_verlet{},
                                 {.dt = 1e-6});
  sim.run(10);
  sim.modify()[gd::field::vy][1] = NAN;
  const std::string msg = gd::test::message_of<gd::instability_error>([&] { sim.run(10); });
  CHECK(msg.find("particle 12 has vy = nan at step 10") != std::string::npos);
  CHECK(msg.find("Rayleigh time") != std::string::npos);
}
