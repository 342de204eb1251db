// Differential tests of the LAMMPS `pair_style granular` slots against
// Debian's lammps 20220106. The reference dumps in lammps/reference were
// written by `lmp` from the input scripts beside them (lammps/regenerate.sh).
// Each case starts graindem from the reference's step-0 frame and compares
// every particle at every dumped step, with the reference loop and the
// vectorised one.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <graindem/graindem.hpp>

#include "support/trajectory_compare.hpp"

namespace gd = graindem;
namespace lm = graindem::lammps;

namespace {

const std::string ref = GRAINDEM_TEST_DATA "/lammps/reference/";

using gd::test::bounded_box;
using gd::test::compare;
using gd::test::deviation;

// The materials of a case: E and nu for both types (hertz/material and dmt
// take them from here; hooke and hertz ignore them), mu and mu_roll.
gd::material_table materials(double youngs, double poisson, double friction, double rolling_friction = 0.0) {
  const gd::type_properties t{.youngs_modulus = youngs, .poisson_ratio = poisson};
  return gd::material_table({t, t}, {.friction = friction, .rolling_friction = rolling_friction});
}

constexpr gd::force_loop loops[] = {gd::force_loop::reference, gd::force_loop::vectorized};
const char* name(gd::force_loop l) { return l == gd::force_loop::reference ? "reference" : "vectorized"; }

// Runs one case with both loops; the trajectories must agree with LAMMPS'
// within `tolerance` relative (0: to the bit).
// `tolerance_first_half` bounds the first half of the run alone (a many-body
// case, where differences of summation order grow with the collisions).
template <class Law>
void check_case(const std::string& case_name, const Law& law, const gd::material_table& m, double tolerance,
                double box = 5.0, double tolerance_first_half = -1, double skin = 0.2) {
  const auto frames = gd::io::read_dump(ref + case_name + ".dump.gz");
  REQUIRE(!frames.empty());
  REQUIRE(frames.front().timestep == 0);
  double rmin = 1e300;
  for (std::size_t r = 0; r < frames.front().atoms(); ++r)
    rmin = std::min(rmin, frames.front().at(r, std::size_t(frames.front().column("radius"))));
  for (const gd::force_loop loop : loops) {
    CAPTURE(case_name);
    CAPTURE(name(loop));
    std::printf("  %s [%s loop]\n", case_name.c_str(), name(loop));
    auto sim = gd::make_simulation(gd::io::to_particles(frames.front()), bounded_box(-box, box), m, law,
                                   gd::velocity_verlet{}, {.dt = 1e-4, .skin = skin, .loop = loop});
    const deviation d = compare(sim, frames, rmin, -1, "LAMMPS");
    CHECK(d.position <= tolerance);
    CHECK(d.velocity <= tolerance);
    CHECK(d.angular_velocity <= tolerance);
    if (tolerance_first_half >= 0) CHECK(d.worst_at_half <= tolerance_first_half);
  }
}

template <class N, class T, class R = gd::none>
using lammps_law = gd::contact_law<N, T, gd::none, R, gd::reset_on_separation>;

}  // namespace

TEST_CASE("LAMMPS: hertz/material, viscoelastic damping, mindlin (k_t NULL), rolling sds, twisting marshall") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz_material>, lm::tangential<lm::tangential_model::mindlin>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::marshall>>;
  const law l{{.p = {.damping = 0.3}}, {.p = {.damping_ratio = 1.0}}, {}, {.p = {.rolling_stiffness = 500,
                                                                                 .rolling_damping = 200}}};
  check_case("hertz_material_mindlin", l, materials(1e5, 0.3, 0.5, 0.3), 0.0);
}

TEST_CASE("LAMMPS: hooke, mass_velocity damping, limit_damping, linear_history") {
  using law = lammps_law<lm::normal<lm::normal_model::hooke, lm::damping_model::mass_velocity>,
                         lm::tangential<lm::tangential_model::linear_history>>;
  const law l{{.p = {.stiffness = 1000, .damping = 50, .limit_damping = true}},
              {.p = {.stiffness = 500, .damping_ratio = 1.0}}};
  check_case("hooke_linear_history", l, materials(1e5, 0.3, 0.4), 0.0);
}

TEST_CASE("LAMMPS: hertz, velocity damping, mindlin_rescale, rolling sds, twisting sds") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz, lm::damping_model::velocity>,
                         lm::tangential<lm::tangential_model::mindlin_rescale>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::sds>>;
  const law l{{.p = {.stiffness = 1000, .damping = 50}},
              {.p = {.stiffness = 800, .damping_ratio = 0.5}},
              {},
              {.p = {.rolling_stiffness = 50, .rolling_damping = 2, .twisting_stiffness = 10, .twisting_damping = 5,
                     .twisting_friction = 0.2}}};
  check_case("hertz_mindlin_rescale", l, materials(1e5, 0.3, 0.3, 0.1), 0.0);
}

TEST_CASE("LAMMPS: dmt, viscoelastic damping, mindlin/force (k_t NULL), head-on") {
  // LAMMPS 20220106 bounds DMT's friction with a variable its DMT branch
  // never assigns: an oblique DMT pair's dump differs between runs of the
  // same input (docs/lammps_models.md), so the case without friction is the
  // one to compare.
  using law = lammps_law<lm::normal<lm::normal_model::dmt>, lm::tangential<lm::tangential_model::mindlin_force>>;
  const law l{{.p = {.damping = 0.5, .surface_energy = 5}}, {.p = {.damping_ratio = 1.0}}};
  check_case("dmt_headon", l, materials(1e5, 0.3, 0.3), 0.0);
}

TEST_CASE("LAMMPS: hertz/material, viscoelastic damping, mindlin/force (k_t NULL), rolling sds") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz_material>,
                         lm::tangential<lm::tangential_model::mindlin_force>,
                         lm::roll_twist<lm::rolling_model::sds>>;
  const law l{{.p = {.damping = 0.3}}, {.p = {.damping_ratio = 1.0}}, {},
              {.p = {.rolling_stiffness = 500, .rolling_damping = 200}}};
  check_case("hertz_material_mindlin_force", l, materials(1e5, 0.3, 0.5, 0.3), 0.0);
}

TEST_CASE("LAMMPS: hertz/material, tsuji damping, linear_nohistory") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz_material, lm::damping_model::tsuji>,
                         lm::tangential<lm::tangential_model::linear_nohistory>>;
  const law l{{.p = {.damping = 0.3}}, {.p = {.damping_ratio = 1.0}}};
  check_case("hertz_material_nohistory", l, materials(1e5, 0.3, 0.5), 0.0);
}

TEST_CASE("LAMMPS: hertz/material, tsuji damping, mindlin_rescale/force (k_t NULL), rolling sds, twisting marshall") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz_material, lm::damping_model::tsuji>,
                         lm::tangential<lm::tangential_model::mindlin_rescale_force>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::marshall>>;
  const law l{{.p = {.damping = 0.3}}, {.p = {.damping_ratio = 1.0}}, {}, {.p = {.rolling_stiffness = 500,
                                                                                 .rolling_damping = 200}}};
  check_case("hertz_material_rescale_force", l, materials(1e5, 0.3, 0.5, 0.3), 0.0);
}

TEST_CASE("LAMMPS: 20 spheres thrown together (many contacts at once)") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz_material>,
                         lm::tangential<lm::tangential_model::mindlin_rescale>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::sds>>;
  const law l{{.p = {.damping = 0.5}},
              {.p = {.damping_ratio = 1.0}},
              {},
              {.p = {.rolling_stiffness = 500, .rolling_damping = 50, .twisting_stiffness = 20,
                     .twisting_damping = 2, .twisting_friction = 0.2}}};
  // Several contacts add into one sphere's force and torque in an order of
  // their own (LAMMPS adds each term into the sphere's total as it goes,
  // graindem a contact's sum), so the runs part by an ulp at step 1500, and
  // the collisions amplify it: 1.5e-13 by step 3000, 3e-12 by 6000.
  check_case("cluster", l, materials(1e5, 0.3, 0.5, 0.3), 1e-10, 6.0, 1e-12);
}

namespace {
// A wall case: the sphere under gravity 1 on the plane z = -5, with the
// wall's law (its slots set `.wall`, LAMMPS' fix wall/gran conversions).
// One sphere: the pair law (the same) never acts.
template <class Law>
void check_wall_case(const std::string& case_name, const Law& law, const gd::material_table& m, double tolerance) {
  const auto frames = gd::io::read_dump(ref + case_name + ".dump.gz");
  REQUIRE(!frames.empty());
  for (const gd::force_loop loop : loops) {
    CAPTURE(case_name);
    CAPTURE(name(loop));
    std::printf("  %s [%s loop]\n", case_name.c_str(), name(loop));
    auto sim = gd::make_simulation(gd::io::to_particles(frames.front()), bounded_box(-5, 5), m, law,
                                   gd::velocity_verlet{}, {.dt = 1e-4, .skin = 0.2, .loop = loop},
                                   gd::plane_wall<Law>({.normal = gd::axis::z, .position = -5.0, .law = law}),
                                   gd::gravity::from_direction(1.0, {0, 0, -1}));
    const deviation d = compare(sim, frames, 0.5, -1, "LAMMPS");
    CHECK(d.position <= tolerance);
    CHECK(d.velocity <= tolerance);
    CHECK(d.angular_velocity <= tolerance);
  }
}
gd::material_table one_material(double youngs, double poisson, double friction, double rolling_friction = 0.0) {
  return gd::material_table({{.youngs_modulus = youngs, .poisson_ratio = poisson}},
                            {.friction = friction, .rolling_friction = rolling_friction});
}
}  // namespace

TEST_CASE("LAMMPS wall: hertz/material, tsuji damping, mindlin (k_t NULL), rolling sds, twisting marshall") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz_material, lm::damping_model::tsuji>,
                         lm::tangential<lm::tangential_model::mindlin>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::marshall>>;
  const law l{{.p = {.damping = 0.3, .wall = true}}, {.p = {.damping_ratio = 1.0, .wall = true}}, {},
              {.p = {.rolling_stiffness = 500, .rolling_damping = 200}}};
  check_wall_case("wall_hertz_material_mindlin", l, one_material(1e5, 0.3, 0.5, 0.3), 0.0);
}

TEST_CASE("LAMMPS wall: hooke, mass_velocity damping, limit_damping, linear_nohistory") {
  using law = lammps_law<lm::normal<lm::normal_model::hooke, lm::damping_model::mass_velocity>,
                         lm::tangential<lm::tangential_model::linear_nohistory>>;
  const law l{{.p = {.stiffness = 1000, .damping = 50, .limit_damping = true, .wall = true}},
              {.p = {.damping_ratio = 1.0, .wall = true}}};
  check_wall_case("wall_hooke_nohistory", l, one_material(1e5, 0.3, 0.4), 0.0);
}

TEST_CASE("LAMMPS wall: hertz, viscoelastic damping, linear_history, rolling sds, twisting sds") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz>, lm::tangential<lm::tangential_model::linear_history>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::sds>>;
  const law l{{.p = {.stiffness = 1000, .damping = 50, .wall = true}},
              {.p = {.stiffness = 800, .damping_ratio = 0.5, .wall = true}},
              {},
              {.p = {.rolling_stiffness = 50, .rolling_damping = 2, .twisting_stiffness = 10, .twisting_damping = 5,
                     .twisting_friction = 0.2}}};
  check_wall_case("wall_hertz_linear_history", l, one_material(1e5, 0.3, 0.3, 0.1), 0.0);
}

TEST_CASE("LAMMPS wall: dmt, velocity damping, mindlin_rescale/force, a straight drop") {
  // LAMMPS 20220106 bounds a wall DMT contact's friction with a variable it
  // never assigns (in the Debian build the squared distance; docs/
  // lammps_granular.md Q1): a contact without friction is what compares.
  using law = lammps_law<lm::normal<lm::normal_model::dmt, lm::damping_model::velocity>,
                         lm::tangential<lm::tangential_model::mindlin_rescale_force>>;
  const law l{{.p = {.damping = 0.5, .surface_energy = 5, .wall = true}},
              {.p = {.stiffness = 2000, .damping_ratio = 1.0, .wall = true}}};
  check_wall_case("wall_dmt_drop", l, one_material(1e5, 0.3, 0.3), 0.0);
}

TEST_CASE("LAMMPS: jkr, tsuji damping, mindlin_rescale/force (k_t NULL), rolling sds, twisting marshall") {
  using law = lammps_law<lm::normal<lm::normal_model::jkr, lm::damping_model::tsuji>,
                         lm::tangential<lm::tangential_model::mindlin_rescale_force>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::marshall>>;
  const law l{{.p = {.damping = 0.3, .surface_energy = 10}}, {.p = {.damping_ratio = 1.0}}, {},
              {.p = {.rolling_stiffness = 500, .rolling_damping = 200}}};
  check_case("jkr_rescale_force", l, materials(1e5, 0.3, 0.5, 0.3), 0.0);
}

TEST_CASE("LAMMPS: jkr, viscoelastic damping, linear_history, twisting sds: a pair pulled apart past contact") {
  using law = lammps_law<lm::normal<lm::normal_model::jkr>, lm::tangential<lm::tangential_model::linear_history>,
                         lm::roll_twist<lm::rolling_model::none, lm::twisting_model::sds>>;
  const law l{{.p = {.damping = 0.3, .surface_energy = 10}},
              {.p = {.stiffness = 800, .damping_ratio = 1.0}},
              {},
              {.p = {.twisting_stiffness = 10, .twisting_damping = 5, .twisting_friction = 0.2}}};
  check_case("jkr_linear_history", l, materials(1e5, 0.3, 0.5), 0.0);
  // The pair holds on to a gap of 2.4e-3 past touching: with a skin of
  // 5e-4 only the law's reach keeps it in the neighbour list and the search.
  check_case("jkr_linear_history", l, materials(1e5, 0.3, 0.5), 0.0, 5.0, -1, 5e-4);
}

TEST_CASE("LAMMPS wall: jkr, viscoelastic damping, mindlin_rescale (k_t NULL), rolling sds, twisting sds") {
  using law = lammps_law<lm::normal<lm::normal_model::jkr>, lm::tangential<lm::tangential_model::mindlin_rescale>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::sds>>;
  const law l{{.p = {.damping = 0.3, .surface_energy = 10, .wall = true}},
              {.p = {.damping_ratio = 1.0, .wall = true}},
              {},
              {.p = {.rolling_stiffness = 500, .rolling_damping = 200, .twisting_stiffness = 10,
                     .twisting_damping = 5, .twisting_friction = 0.2}}};
  check_wall_case("wall_jkr_rescale", l, one_material(1e5, 0.3, 0.5, 0.3), 0.0);
}

namespace {
// The model words of a case's input script: what follows `pair_coeff * *`
// or `wall/gran granular`.
std::string model_words(const std::string& case_name, const std::string& after) {
  std::ifstream in(GRAINDEM_TEST_DATA "/lammps/in." + case_name);
  REQUIRE(in.good());
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find(after);
    if (at != std::string::npos && line[0] != '#') return line.substr(at + after.size());
  }
  FAIL("no '" << after << "' in in." << case_name);
  return {};
}
}  // namespace

TEST_CASE("LAMMPS model strings: each case's own pair_coeff or fix wall/gran line, read at run time") {
  // one law holds the whole menu, chosen per slot at run time: it must
  // give each case's trajectory to the bit, as the compiled compositions do
  for (const char* c : {"hertz_material_mindlin", "hooke_linear_history", "hertz_mindlin_rescale", "dmt_headon", "headon",
                        "hertz_material_mindlin_force",
                        "hertz_material_nohistory", "hertz_material_rescale_force", "jkr_rescale_force",
                        "jkr_linear_history"}) {
    const gd::lammps::granular_model m = gd::lammps::parse_granular(model_words(c, "pair_coeff * *"));
    std::printf("  %s: %s\n", c, m.describe().c_str());
    check_case(c, m.law, gd::lammps::granular_materials(m, 2), 0.0);
  }
  for (const char* c : {"wall_hertz_material_mindlin", "wall_hooke_nohistory", "wall_hertz_linear_history",
                        "wall_dmt_drop", "wall_jkr_rescale"}) {
    std::vector<std::string> rest;
    const gd::lammps::granular_model m = gd::lammps::parse_granular(model_words(c, "wall/gran granular"), true, &rest);
    REQUIRE(rest.size() == 3);
    CHECK(rest[0] == "zplane");
    std::printf("  %s: %s, then '%s %s %s'\n", c, m.describe().c_str(), rest[0].c_str(), rest[1].c_str(),
                rest[2].c_str());
    // the sphere is type 1, the wall type 2
    using law = gd::lammps::granular_law;
    const auto frames = gd::io::read_dump(ref + std::string(c) + ".dump.gz");
    auto sim = gd::make_simulation(gd::io::to_particles(frames.front()), bounded_box(-5, 5),
                                   gd::lammps::granular_materials(m, 1, &m), m.law, gd::velocity_verlet{},
                                   {.dt = 1e-4, .skin = 0.2},
                                   gd::plane_wall<law>({.normal = gd::axis::z, .position = -5.0, .type = 2, .law = m.law}),
                                   gd::gravity::from_direction(1.0, {0, 0, -1}));
    const deviation d = compare(sim, frames, 0.5, -1, "LAMMPS");
    CHECK(d.differing == 0);
  }
}

TEST_CASE("LAMMPS model strings: what is refused, and why") {
  using gd::lammps::parse_granular;
  const auto refused = [](const char* s, const char* why, bool wall = false) {
    CAPTURE(s);
    CHECK_THROWS_WITH_AS(parse_granular(s, wall), doctest::Contains(why), gd::configuration_error);
  };
  refused("tangential mindlin NULL 1.0 0.5", "no normal model");
  refused("hertz/material 1e5 0.3 0.3", "no tangential model");
  refused("hertz/material 1e5 0.3", "'hertz/material' needs more values");
  refused("hertz/material 1e5 0.3 x tangential mindlin NULL 1 0.5", "'x' after 'hertz/material' is not a number");
  refused("hooke 1000 50 tangential mindlin NULL 1 0.5", "NULL needs a normal model with material properties");
  refused("tangential mindlin NULL 1 0.5 hooke 1000 50", "NULL needs a normal model with material properties");
  refused("hertz/material 1e5 0.3 0.3 tangential linear_history NULL 1 0.5", "NULL is for the mindlin models only");
  refused("jkr 1e5 0.3 0.3 10 tangential mindlin NULL 1 0.5 limit_damping", "limit_damping cannot be used with jkr");
  refused("hertz/material 1e5 0.3 0.3 tangential linear_nohistory 1 0.5 twisting marshall",
          "linear_nohistory has none");
  refused("hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1 0.5 damping stokes", "unknown damping model 'stokes'");
  refused("hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1 0.5 rolling epsd 1 2 3", "unknown rolling model 'epsd'");
  refused("hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1 0.5 spin 3", "unknown keyword 'spin'");
  refused("hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1 0.5 cutoff 2", "unknown keyword 'cutoff'", true);
  // the last of a repeated keyword wins, as in LAMMPS; cutoff is read and has no effect
  const auto m = parse_granular("hertz 1000 50 damping tsuji damping velocity tangential linear_history 1 2 0.4 "
                                "cutoff 2.5");
  CHECK(m.describe() == "hertz damping velocity tangential linear_history rolling none twisting none");
  CHECK(m.friction == 0.4);
}

TEST_CASE("LAMMPS: head-on, no spin: hertz/material, viscoelastic damping, mindlin (k_t NULL)") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz_material>, lm::tangential<lm::tangential_model::mindlin>>;
  const law l{{.p = {.damping = 0.3}}, {.p = {.damping_ratio = 1.0}}};
  check_case("headon", l, materials(1e5, 0.3, 0.5), 0.0);
}

TEST_CASE("LAMMPS: 36 spheres falling into a small packing between walls (pairs, walls, gravity)") {
  using law = lammps_law<lm::normal<lm::normal_model::hertz_material>, lm::tangential<lm::tangential_model::mindlin>,
                         lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::marshall>>;
  const law pairs{{.p = {.damping = 0.5}}, {.p = {.damping_ratio = 1.0}}, {},
                  {.p = {.rolling_stiffness = 500, .rolling_damping = 50}}};
  law walls = pairs;
  walls.normal.p.wall = true;
  walls.tangential.p.wall = true;
  const auto frames = gd::io::read_dump(ref + "packing.dump.gz");
  REQUIRE(!frames.empty());
  for (const gd::force_loop loop : loops) {
    CAPTURE(name(loop));
    std::printf("  packing [%s loop]\n", name(loop));
    gd::domain box;
    box.axes = {gd::axis_bounds{gd::axis_kind::bounded, -2, 2}, {gd::axis_kind::bounded, -2, 2},
                {gd::axis_kind::bounded, -1, 8}};
    // fix wall/gran in the script's order: x, y, z; then gravity
    using wall = gd::plane_wall<law>;
    std::vector<wall> planes{wall({.normal = gd::axis::x, .position = -1.6, .law = walls}),
                             wall({.normal = gd::axis::x, .position = 1.6, .law = walls}),
                             wall({.normal = gd::axis::y, .position = -1.6, .law = walls}),
                             wall({.normal = gd::axis::y, .position = 1.6, .law = walls}),
                             wall({.normal = gd::axis::z, .position = 0.0, .law = walls})};
    auto sim = gd::make_simulation(gd::io::to_particles(frames.front()), box, materials(1e5, 0.3, 0.5, 0.3), pairs,
                                   gd::velocity_verlet{}, {.dt = 1e-4, .skin = 0.2, .loop = loop},
                                   gd::plane_walls<law>(std::move(planes)), gd::gravity::from_direction(1.0, {0, 0, -1}));
    // Up to step 5690 to the bit; then the summation order of a sphere's
    // several contacts parts the runs by an ulp, and the falling, colliding
    // grains amplify it (1e-12 by step 9730, as in the cluster case).
    const deviation d = compare(sim, frames, 0.4, 9000, "LAMMPS");
    CHECK(d.worst_at_half <= 1e-12);
    // The settled packing is the same packing: its height and its rest.
    const auto& last = frames.back();
    const auto& p = sim.state();
    double z_ref = 0, z = 0, ke = 0, ke_ref = 0;
    for (std::size_t r = 0; r < last.atoms(); ++r) {
      z_ref += last.at(r, std::size_t(last.column("z")));
      const double m = last.at(r, std::size_t(last.column("mass")));
      for (int a = 0; a < 3; ++a) ke_ref += 0.5 * m * std::pow(last.at(r, std::size_t(last.column("vx") + a)), 2);
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
      z += p.position(i).z;
      ke += 0.5 * p.mass(i) * gd::dot(p.velocity(i), p.velocity(i));
    }
    z /= double(p.size());
    z_ref /= double(last.atoms());
    std::printf("    settled at step %lld: mean height %.5f (LAMMPS %.5f, %.2e relative), kinetic energy %.3g (LAMMPS "
                "%.3g)\n",
                static_cast<long long>(last.timestep), z, z_ref, std::fabs(z - z_ref) / z_ref, ke, ke_ref);
    CHECK(std::fabs(z - z_ref) < 0.02 * z_ref);
    CHECK(ke < 0.05);
  }
}

namespace {
// Runs `make()` to step `stop`, writes its checkpoint, loads it into a fresh
// `make()` and runs both to `end`: the resumed run must equal the unbroken
// one to the bit (the resumed run rebuilds its lists at its start: the
// records of pairs held past touching must survive that rebuild).
template <class Make>
void check_resume(const Make& make, std::int64_t stop, std::int64_t end, const std::string& file) {
  const std::string path = (std::filesystem::temp_directory_path() / file).string();
  auto unbroken = make();
  unbroken.run(stop);
  {
    gd::io::checkpoint_writer w;
    unbroken.save_state(w.section("simulation"));
    w.write(path);
  }
  unbroken.run(end - stop);
  auto resumed = make();
  {
    gd::io::checkpoint_reader r(path);
    auto s = r.section("simulation");
    resumed.load_state(s);
  }
  resumed.run(end - stop);
  std::filesystem::remove(path);
  REQUIRE(resumed.state().size() == unbroken.state().size());
  for (std::size_t i = 0; i < unbroken.state().size(); ++i) {
    CHECK(resumed.state().position(i).x == unbroken.state().position(i).x);
    CHECK(resumed.state().position(i).z == unbroken.state().position(i).z);
    CHECK(resumed.state().velocity(i).z == unbroken.state().velocity(i).z);
    CHECK(resumed.state().angular_velocity(i).y == unbroken.state().angular_velocity(i).y);
  }
}
}  // namespace

TEST_CASE("LAMMPS jkr: a run resumed while a pair and a wall contact hold on past touching equals the unbroken one") {
  {
    using law = lammps_law<lm::normal<lm::normal_model::jkr>, lm::tangential<lm::tangential_model::linear_history>,
                           lm::roll_twist<lm::rolling_model::none, lm::twisting_model::sds>>;
    const law l{{.p = {.damping = 0.3, .surface_energy = 10}},
                {.p = {.stiffness = 800, .damping_ratio = 1.0}},
                {},
                {.p = {.twisting_stiffness = 10, .twisting_damping = 5, .twisting_friction = 0.2}}};
    const auto frames = gd::io::read_dump(ref + "jkr_linear_history.dump.gz");
    // at step 600 the pair is 1.1e-3 past touching, held by JKR; the skin is smaller
    check_resume(
        [&] {
          return gd::make_simulation(gd::io::to_particles(frames.front()), bounded_box(-5, 5),
                                     materials(1e5, 0.3, 0.5), l, gd::velocity_verlet{}, {.dt = 1e-4, .skin = 5e-4});
        },
        600, 3000, "graindem_test_lammps_jkr_pair.gdck");
  }
  {
    using law = lammps_law<lm::normal<lm::normal_model::jkr>, lm::tangential<lm::tangential_model::mindlin_rescale>,
                           lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::sds>>;
    const law l{{.p = {.damping = 0.3, .surface_energy = 10, .wall = true}},
                {.p = {.damping_ratio = 1.0, .wall = true}},
                {},
                {.p = {.rolling_stiffness = 500, .rolling_damping = 200, .twisting_stiffness = 10,
                       .twisting_damping = 5, .twisting_friction = 0.2}}};
    const auto frames = gd::io::read_dump(ref + "wall_jkr_rescale.dump.gz");
    // at step 1160 the sphere is 3.8e-4 off the plane, held by JKR
    check_resume(
        [&] {
          return gd::make_simulation(gd::io::to_particles(frames.front()), bounded_box(-5, 5),
                                     one_material(1e5, 0.3, 0.5, 0.3), l, gd::velocity_verlet{},
                                     {.dt = 1e-4, .skin = 1e-4},
                                     gd::plane_wall<law>({.normal = gd::axis::z, .position = -5.0, .law = l}),
                                     gd::gravity::from_direction(1.0, {0, 0, -1}));
        },
        1160, 6000, "graindem_test_lammps_jkr_wall.gdck");
  }
}
