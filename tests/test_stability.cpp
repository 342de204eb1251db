// The stability guard stops a run whose contacts overlap too much, names the
// pair and the likely cause, and leaves a checkpoint of the state it stopped in.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include <graindem/graindem.hpp>
#include <graindem/run/guarded_run.hpp>
#include <graindem/prepare/channel.hpp>

namespace gd = graindem;
namespace fs = std::filesystem;

namespace {
constexpr double R = gd::paper::radius;

// Two spheres 1 um apart along y; the second driven into the first.
auto colliding(double speed) {
  gd::particles p;
  p.add({.id = 7, .radius = R, .mass = gd::sphere_mass(R, 2500), .position = {0.01, 0.02, 0.01}});
  p.add({.id = 9, .radius = R, .mass = gd::sphere_mass(R, 2500), .position = {0.01, 0.02 + 2 * R + 1e-6, 0.01}});
  auto sim = gd::channel::make(std::move(p), {.length = 0.05, .width = 0.02, .gravity = 0}, gd::paper::materials());
  const std::uint32_t g = sim.define_group("ram");
  sim.add_to_group(g, [&](std::size_t i) { return sim.state().id()[i] == 9; });
  sim.drive(g, gd::prescribed_velocity{.velocity = {0, -speed, 0}});
  return sim;
}
// An external force that turns non-finite on one particle at a given step,
// as a user's own interaction with a division by zero would.
struct poisoned_force {
  std::int64_t id, at_step;
  std::int64_t calls = 0;
  void add_forces(gd::force_context& ctx) {
    if (++calls < at_step) return;
    for (std::size_t i = 0; i < ctx.p.size(); ++i)
      if (ctx.p.id()[i] == id) ctx.p[gd::field::fz][i] += std::numeric_limits<double>::infinity() * 0.0;
  }
};

// The message of the instability that stops a guarded run, or "" if it ran through.
template <class Sim>
std::string stop_message(Sim& sim, std::int64_t steps, const gd::stability_guard& guard, const std::string& stop) {
  try {
    gd::run_guarded(sim, steps, guard, stop);
  } catch (const gd::instability_error& e) {
    return e.what();
  }
  return {};
}
}  // namespace

TEST_CASE("a non-finite force stops the run within two steps, naming particle, field and step, with a checkpoint") {
  gd::particles p;
  for (int k = 0; k < 4; ++k)
    p.add({.id = 20 + k, .radius = R, .mass = gd::sphere_mass(R, 2500),
           .position = {0.01, 0.01 + 3 * R * k, 1.2 * R}});
  const gd::material_table m = gd::paper::materials();
  // no rebuild is due when the force turns bad: the particles barely move
  auto sim = gd::make_simulation(std::move(p), gd::domain::channel(0.02, 0.05), m, gd::channel::law{},
                                 gd::velocity_verlet{}, {.dt = 1e-6}, gd::gravity::lunar(),
                                 poisoned_force{.id = 22, .at_step = 500});
  const fs::path stop = fs::temp_directory_path() / "graindem_test_nan_stop.gdck";
  fs::remove(stop);
  const std::string what =
      stop_message(sim, 2000, gd::stability_guard({.max_overlap = 0.05, .every = 1000}), stop.string());
  REQUIRE(!what.empty());
  CHECK(what.find("particle 22 has fz = ") != std::string::npos);
  CHECK(what.find("nan at step ") != std::string::npos);
  CHECK(what.find("Hertz time") != std::string::npos);
  CHECK(what.find("the state at the stop is in " + stop.string()) != std::string::npos);
  // the force of step 499 (calls count the setup evaluation too) spreads to
  // the velocity, then the position, which forces the rebuild that checks
  CHECK(sim.step_count() >= 498);
  CHECK(sim.step_count() <= 501);
  CHECK(fs::exists(stop));
  fs::remove(stop);
}

TEST_CASE("stability guard: an overlap beyond the limit stops the run, named, with a final checkpoint") {
  auto sim = colliding(5.0);
  const gd::stability_guard guard({.max_overlap = 0.05, .every = 1});
  const fs::path stop = fs::temp_directory_path() / "graindem_test_stability_stop.gdck";
  fs::remove(stop);
  const std::string what = stop_message(sim, 1000, guard, stop.string());
  REQUIRE(!what.empty());
  CHECK(what.find("particles 7 and 9 overlap by") != std::string::npos);
  CHECK(what.find("limit 0.05") != std::string::npos);
  CHECK(what.find("Rayleigh time") != std::string::npos);
  CHECK(what.find("the state at the stop is in " + stop.string()) != std::string::npos);
  // 5 m/s closes 5 um a step: the limit (62.5 um) is passed within 14 steps of touching
  CHECK(sim.step_count() < 16);
  REQUIRE(fs::exists(stop));
  auto back = colliding(5.0);
  gd::io::load_checkpoint(stop.string(), back);
  CHECK(back.step_count() == sim.step_count());
  CHECK(back.state().position(1).y == sim.state().position(1).y);
  fs::remove(stop);
}

TEST_CASE("stability guard: gentle contacts pass; nonsense limits are refused") {
  auto sim = colliding(0.01);
  const gd::stability_guard guard({.max_overlap = 0.05, .every = 10});
  CHECK_NOTHROW(gd::run_guarded(sim, 500, guard, (fs::temp_directory_path() / "graindem_never.gdck").string()));
  CHECK_FALSE(fs::exists(fs::temp_directory_path() / "graindem_never.gdck"));
  CHECK_THROWS_AS(gd::stability_guard({.max_overlap = 0}), gd::configuration_error);
  CHECK_THROWS_AS(gd::stability_guard({.max_overlap = 0.1, .every = 0}), gd::configuration_error);
}

TEST_CASE("start state: the largest overlap is measured, named and refused beyond the limit unless allowed") {
  const gd::domain d = gd::domain::channel(0.02, 0.1);  // periodic in x
  gd::particles p;
  p.add({.id = 7, .radius = 1e-3, .mass = 1e-5, .position = {0.01, 0.02, 0.005}});
  p.add({.id = 8, .radius = 1e-3, .mass = 1e-5, .position = {0.01, 0.0219, 0.005}});  // 0.1 mm: 10 % of R
  p.add({.id = 9, .radius = 5e-4, .mass = 1e-5, .position = {0.0002, 0.05, 0.005}});
  p.add({.id = 10, .radius = 1e-3, .mass = 1e-5, .position = {0.0196, 0.05, 0.005}});  // across x = 0: 0.6 mm apart
  const gd::start_overlap s = gd::largest_start_overlap(p, d);
  // the periodic pair: 1.5 mm of radii at 0.6 mm apart = 0.9 mm, 180 % of the smaller radius
  CHECK(s.id_i == 9);
  CHECK(s.id_j == 10);
  CHECK(s.overlap == doctest::Approx(9e-4).epsilon(1e-9));
  CHECK(s.fraction == doctest::Approx(1.8).epsilon(1e-9));
  CHECK(s.overlapping_pairs == 2);
  CHECK(gd::describe(s).find("particles 9 and 10; 2 pairs overlap") != std::string::npos);
  CHECK_THROWS_WITH_AS(gd::check_start_overlap(p, d, 0.1, false, "use --allow"),
                       doctest::Contains("particles 9 and 10 overlap by 0.0009 m, 180 % of the smaller radius, "
                                         "beyond the 10 % allowed (2 pairs overlap)"),
                       gd::configuration_error);
  CHECK_THROWS_WITH_AS(gd::check_start_overlap(p, d, 0.1, false, "use --allow"), doctest::Contains("; use --allow"),
                       gd::configuration_error);
  CHECK(gd::check_start_overlap(p, d, 0.1, true).fraction == doctest::Approx(1.8));
  CHECK(gd::check_start_overlap(p, d, 2.0, false).id_i == 9);
  CHECK_THROWS_AS(gd::check_start_overlap(p, d, -1, true), gd::configuration_error);
  CHECK_THROWS_AS(gd::check_start_overlap(p, d, std::nan(""), true), gd::configuration_error);
  // apart: nothing overlaps
  gd::particles q;
  q.add({.id = 1, .radius = 1e-3, .mass = 1e-5, .position = {0.01, 0.02, 0.005}});
  q.add({.id = 2, .radius = 1e-3, .mass = 1e-5, .position = {0.01, 0.0221, 0.005}});
  const gd::start_overlap none = gd::largest_start_overlap(q, d);
  CHECK(none.id_i == -1);
  CHECK(none.fraction == 0);
  CHECK(gd::describe(none) == "no two particles overlap");
}
