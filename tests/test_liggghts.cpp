// Differential tests against LIGGGHTS 3.8.0. The reference dumps in
// liggghts/reference were written by Debian's liggghts package from the input
// scripts beside them (liggghts/regenerate.sh). Each case starts graindem
// from the reference's step-0 frame and compares every particle at every
// dumped step.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <graindem/graindem.hpp>

#include "support/paper.hpp"
#include "support/trajectory_compare.hpp"

namespace gd = graindem;

namespace {

const std::string ref = GRAINDEM_TEST_DATA "/liggghts/reference/";

using law = gd::paper_law<gd::coulomb::spring_only>;

using gd::test::bounded_box;
using gd::test::deviation;

// Every comparison with LIGGGHTS' dump floors relative position errors at
// the paper's radius.
template <class Sim>
deviation compare(Sim& sim, const std::vector<gd::io::dump_frame>& frames) {
  return gd::test::compare(sim, frames, gd::test::radius, -1, "LIGGGHTS");
}

gd::particles start(const std::vector<gd::io::dump_frame>& frames) {
  REQUIRE(!frames.empty());
  REQUIRE(frames.front().timestep == 0);
  return gd::io::to_particles(frames.front());
}

constexpr double tolerance = 1e-9;

// Every case runs with the LIGGGHTS-order reference loop and the vectorized one.
constexpr gd::force_loop loops[] = {gd::force_loop::reference, gd::force_loop::vectorized};
const char* name(gd::force_loop l) { return l == gd::force_loop::reference ? "reference" : "vectorized"; }
gd::simulation_options options(gd::force_loop loop) { return {.dt = 1e-6, .skin = 0.0005, .loop = loop}; }

}  // namespace

TEST_CASE("LIGGGHTS: head-on collisions for several restitution coefficients") {
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    for (const char* e : {"0.1", "0.5", "0.9"}) {
      CAPTURE(e);
      std::printf("  head-on, e = %s\n", e);
      const auto frames = gd::io::read_dump(ref + "headon_e" + e + ".dump");
      auto sim = gd::make_simulation(start(frames), bounded_box(-0.01, 0.01),
                                     gd::test::paper_materials(std::stod(e)), law{}, gd::velocity_verlet{},
                                     options(loop));
      const deviation d = compare(sim, frames);
      CHECK(d.position <= tolerance);
      CHECK(d.velocity <= tolerance);
      CHECK(d.angular_velocity <= tolerance);
    }
  }
}

TEST_CASE("LIGGGHTS: oblique collision of spinning spheres") {
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    std::printf("  oblique, spinning\n");
    const auto frames = gd::io::read_dump(ref + "oblique_spin.dump");
    auto sim = gd::make_simulation(start(frames), bounded_box(-0.01, 0.01), gd::test::paper_materials(),
                                   law{}, gd::velocity_verlet{}, options(loop));
    const deviation d = compare(sim, frames);
    CHECK(d.position <= tolerance);
    CHECK(d.velocity <= tolerance);
    CHECK(d.angular_velocity <= tolerance);
  }
}

TEST_CASE("LIGGGHTS: spinning cohesive sphere sliding and rolling on a plane") {
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    std::printf("  sphere on a plane\n");
    const auto frames = gd::io::read_dump(ref + "plane_roll.dump");
    gd::domain d;
    d.axes = {gd::axis_bounds{gd::axis_kind::bounded, -0.05, 0.05}, {gd::axis_kind::bounded, -0.05, 0.05},
              {gd::axis_kind::bounded, -0.01, 0.05}};
    auto sim = gd::make_simulation(start(frames), d, gd::test::paper_materials(), law{}, gd::velocity_verlet{},
                                   options(loop),
                                   gd::gravity::from_direction(9.81, {0, 0, -1}),
                                   gd::plane_wall<law>({.normal = gd::axis::z, .position = 0.0}));
    const deviation dev = compare(sim, frames);
    CHECK(dev.position <= tolerance);
    CHECK(dev.velocity <= tolerance);
    CHECK(dev.angular_velocity <= tolerance);
  }
}

TEST_CASE("LIGGGHTS: the linear normal model (model hooke) on a plane and between spinning spheres") {
  // a new normal slot composed with the paper's other three, pairs and a wall
  using hooke_law = gd::contact_law<gd::hooke, gd::tangential_history<gd::coulomb::spring_only>, gd::sjkr, gd::epsd>;
  const gd::hooke slot{{.characteristic_velocity = 0.5}};
  const hooke_law l{slot};
  const gd::material_table m({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}},
                             {.restitution = 0.5, .friction = 0.6, .rolling_friction = 0.3, .rolling_damping = 0.5,
                              .cohesion_energy_density = 1000});
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    std::printf("  hooke: sphere on a plane, oblique spinning pair\n");
    const auto frames = gd::io::read_dump(ref + "hooke.dump");
    gd::domain d;
    d.axes = {gd::axis_bounds{gd::axis_kind::bounded, -0.02, 0.02}, {gd::axis_kind::bounded, -0.02, 0.02},
              {gd::axis_kind::bounded, -0.01, 0.03}};
    auto sim = gd::make_simulation(start(frames), d, m, l, gd::velocity_verlet{}, options(loop),
                                   gd::gravity::from_direction(9.81, {0, 0, -1}),
                                   gd::plane_wall<hooke_law>({.normal = gd::axis::z, .position = 0.0, .law = l}));
    const deviation dev = compare(sim, frames);
    // bit for bit: every expression in LIGGGHTS' order, gamma_n in its 3.8.0 form
    CHECK(dev.position == 0.0);
    CHECK(dev.velocity == 0.0);
    CHECK(dev.angular_velocity == 0.0);
  }
  // the stiffness needs its speed
  const auto no_speed = [&] {
    auto sim = gd::make_simulation(gd::particles{}, bounded_box(-0.01, 0.01), m, hooke_law{}, gd::velocity_verlet{},
                                   options(gd::force_loop::vectorized));
  };
  CHECK_THROWS_WITH_AS(no_speed(), doctest::Contains("hooke: characteristic velocity 0 m/s must be positive"),
                       gd::configuration_error);
}

TEST_CASE("LIGGGHTS: a sphere bouncing repeatedly on a frozen sphere (history lifetime)") {
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    std::printf("  bouncing on a frozen sphere\n");
    const auto frames = gd::io::read_dump(ref + "bounce_fixed.dump");
    gd::particles p = start(frames);
    const auto base = p.define_group("base");
    p.add_to_group(base, [&](std::size_t i) { return p.id()[i] == 1; });
    auto sim = gd::make_simulation(std::move(p), bounded_box(-0.02, 0.02), gd::test::paper_materials(0.7),
                                   law{}, gd::velocity_verlet{}, options(loop),
                                   gd::gravity::from_direction(9.81, {0, 0, -1}));
    sim.drive(base, gd::frozen{});
    const deviation dev = compare(sim, frames);
    CHECK(dev.position <= tolerance);
    CHECK(dev.velocity <= tolerance);
    CHECK(dev.angular_velocity <= tolerance);
  }
}

TEST_CASE("LIGGGHTS: particles left out of the integration (fix nve/sphere on a subgroup)") {
  // Spheres 1 and 4 are in no integrating fix: they keep their place and the
  // velocity and spin they were given, feel forces, and keep their own mass
  // in every contact. Holding them as frozen (`fix freeze`: infinitely
  // massive, at rest) instead must give other trajectories, or the case
  // would not tell the two apart.
  const auto frames = gd::io::read_dump(ref + "unintegrated.dump");
  auto make = [&](gd::force_loop loop) {
    gd::particles p = start(frames);
    const auto held = p.define_group("held");
    p.add_to_group(held, [&](std::size_t i) { return p.id()[i] == 1 || p.id()[i] == 4; });
    return std::pair{gd::make_simulation(std::move(p), bounded_box(-0.02, 0.02), gd::test::paper_materials(), law{},
                                         gd::velocity_verlet{}, options(loop),
                                         gd::gravity::from_direction(9.81, {0, 0, -1})),
                     held};
  };
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    std::printf("  two spheres left unintegrated\n");
    auto [sim, held] = make(loop);
    CHECK(sim.leave_unintegrated(held) == 2);
    const deviation dev = compare(sim, frames);
    CHECK(dev.position <= tolerance);
    CHECK(dev.velocity <= tolerance);
    CHECK(dev.angular_velocity <= tolerance);
    const std::size_t one = std::size_t(sim.state().index_of(1));
    CHECK(sim.state().velocity(one).x == 0.02);  // the stale velocity is kept
    CHECK(sim.state().position(one).x == 0.0);
  }
  std::printf("  the same two frozen instead (fix freeze), which must differ\n");
  auto [frozen, held] = make(gd::force_loop::reference);
  frozen.drive(held, gd::frozen{});
  const deviation dev = compare(frozen, frames);
  CHECK(dev.velocity > 1e-3);
}

TEST_CASE("LIGGGHTS: a held particle cannot be driven, nor a driven one held") {
  const auto frames = gd::io::read_dump(ref + "unintegrated.dump");
  gd::particles p = start(frames);
  const auto a = p.define_group("a"), b = p.define_group("b");
  p.add_to_group(a, [&](std::size_t i) { return p.id()[i] == 1; });
  p.add_to_group(b, [&](std::size_t i) { return p.id()[i] == 3; });
  auto sim = gd::make_simulation(std::move(p), bounded_box(-0.02, 0.02), gd::test::paper_materials(), law{},
                                 gd::velocity_verlet{}, options(gd::force_loop::reference));
  sim.leave_unintegrated(a);
  sim.drive(b, gd::frozen{});
  CHECK_THROWS_WITH_AS(sim.drive(a, gd::frozen{}), doctest::Contains("particle 1 is left out of the integration"),
                       gd::configuration_error);
  CHECK_THROWS_WITH_AS(sim.leave_unintegrated(b), doctest::Contains("particle 3 is driven by a group motion"),
                       gd::configuration_error);
  sim.release(a);  // releasing a group no motion drives leaves its held particles held
  const std::size_t one = std::size_t(sim.state().index_of(1));
  CHECK(sim.state().motion_of()[one] == gd::motion::held);
  CHECK(sim.integrate_again(a) == 1);
  CHECK(sim.state().motion_of()[one] == gd::motion::integrated);
}

TEST_CASE("LIGGGHTS: pair contact across the periodic x boundary") {
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    std::printf("  periodic pair\n");
    const auto frames = gd::io::read_dump(ref + "periodic_pair.dump");
    gd::domain d = bounded_box(-0.01, 0.01);
    d.axes[0] = {gd::axis_kind::periodic, 0.0, 0.01};
    auto sim = gd::make_simulation(start(frames), d, gd::test::paper_materials(), law{}, gd::velocity_verlet{},
                                   options(loop));
    const deviation dev = compare(sim, frames);
    CHECK(dev.position <= tolerance);
    CHECK(dev.velocity <= tolerance);
    CHECK(dev.angular_velocity <= tolerance);
  }
}

TEST_CASE("LIGGGHTS: twisting about the contact normal with torsionTorque on (pairs, and a wall with it off or on)") {
  // The seed paper's authors run their beds with `torsionTorque on` in the
  // pair style and off at the walls (twist.dump); twist_wall.dump has it on
  // at the wall too. Each case also fails if the twist were not resisted:
  // the spin of sphere 3 about the wall's normal only falls with it on.
  const law twisting{.rolling = gd::epsd{{.torsion = true}}};
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    for (const bool wall_torsion : {false, true}) {
      CAPTURE(wall_torsion);
      std::printf("  twisting pair, wall torsion %s\n", wall_torsion ? "on" : "off");
      const auto frames = gd::io::read_dump(ref + (wall_torsion ? "twist_wall.dump" : "twist.dump"));
      gd::domain d = bounded_box(-0.01, 0.01);
      d.axes[2] = {gd::axis_kind::bounded, -0.001, 0.01};
      const law wall_law = wall_torsion ? twisting : law{};
      auto sim = gd::make_simulation(start(frames), d, gd::test::paper_materials(), twisting, gd::velocity_verlet{},
                                     options(loop), gd::gravity::from_direction(1.62, {0, 0, -1}),
                                     gd::plane_wall<law>({.normal = gd::axis::z, .position = 0.0, .law = wall_law}));
      const deviation dev = compare(sim, frames);
      CHECK(dev.position <= tolerance);
      CHECK(dev.velocity <= tolerance);
      CHECK(dev.angular_velocity <= tolerance);
      const double spin = sim.state().angular_velocity(std::size_t(sim.state().index_of(3))).z;
      if (wall_torsion) CHECK(std::fabs(spin) < 10.0);
      else CHECK(spin == doctest::Approx(150.0));
    }
  }
}

TEST_CASE("LIGGGHTS: a random packing of 300 spheres with every model on") {
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  [%s loop]\n", name(loop));
    const auto frames = gd::io::read_dump(ref + "packing.dump");
    gd::domain d;
    d.axes = {gd::axis_bounds{gd::axis_kind::periodic, 0, 0.015}, {gd::axis_kind::periodic, 0, 0.015},
              {gd::axis_kind::bounded, 0, 0.06}};
    auto sim = gd::make_simulation(start(frames), d, gd::test::paper_materials(), law{}, gd::velocity_verlet{},
                                   options(loop),
                                   gd::gravity::from_direction(9.81, {0, 0, -1}),
                                   gd::plane_wall<law>({.normal = gd::axis::z, .position = 0.0}));
    std::ifstream thermo(ref + "packing.thermo");
    REQUIRE(thermo);
    std::string line;
    std::getline(thermo, line);
    double worst_ke_2000 = 0, worst_cn_2000 = 0, worst_ke = 0, worst_cn = 0;
    while (std::getline(thermo, line)) {
      std::istringstream in(line);
      long step;
      double ke, rke, cn;
      in >> step >> ke >> rke >> cn;
      sim.run(step - sim.step_count());
      const double my_ke = sim.translational_kinetic_energy();
      const double my_cn = 2.0 * double(sim.contact_count()) / double(sim.state().size());
      const double dke = std::fabs(my_ke - ke) / ke;
      const double dcn = cn > 0 ? std::fabs(my_cn - cn) / cn : std::fabs(my_cn);
      worst_ke = std::max(worst_ke, dke);
      worst_cn = std::max(worst_cn, dcn);
      if (step <= 2000) {
        worst_ke_2000 = std::max(worst_ke_2000, dke);
        worst_cn_2000 = std::max(worst_cn_2000, dcn);
      }
    }
    std::printf("  packing: kinetic energy within %.3g and mean contact count within %.3g up to step 2000;"
                " %.3g and %.3g up to step 20000\n",
                worst_ke_2000, worst_cn_2000, worst_ke, worst_cn);
    CHECK(worst_ke_2000 <= 1e-6);
    CHECK(worst_cn_2000 <= 1e-6);
  }
}
