// Wave generators move exactly the intended particles with the intended motion.
#include <doctest/doctest.h>

#include <cmath>

#include <graindem/drive/wave_generator.hpp>
#include <graindem/graindem.hpp>
#include <graindem/prepare/channel.hpp>

namespace gd = graindem;
namespace wave = graindem::wave;

namespace {
constexpr double R = gd::paper::radius, L = 0.05, W = 0.02, pi = 3.14159265358979323846;

// A loose simple cubic lattice (no contacts), 8 across, 18 along, 8 high.
gd::particles lattice() {
  gd::particles p;
  const double s = W / 8;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 18; ++j)
      for (int k = 0; k < 8; ++k)
        p.add({.radius = R, .mass = gd::sphere_mass(R, 2500), .position = {(i + 0.5) * s, 0.0011 + j * 0.0028, 0.0013 + k * s}});
  return p;
}
auto make() { return gd::channel::make(lattice(), {.length = L, .width = W}, gd::paper::materials()); }
const double surface = 0.0013 + 7 * W / 8 + R;
const wave::channel_frame frame{.length = L, .surface = surface, .radius = R, .x_origin = 0, .width = W};

bool in_sheet(const gd::vec3d& x) { return x.y < 2 * R && x.z >= 2 * R; }
}  // namespace

TEST_CASE("virtual piston: the end sheet above the frozen floor gets v_p in +y, nothing else moves") {
  auto sim = make();
  const wave::started s = wave::virtual_piston{{.speed = 10}}.start(sim, frame);
  const gd::particles& p = sim.state();
  std::size_t expect = 0, floor = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const gd::vec3d x = p.position(i), v = p.velocity(i);
    expect += in_sheet(x);
    floor += x.z < 2 * R;
    if (in_sheet(x)) CHECK((v.x == 0 && v.y == 10 && v.z == 0));
    else CHECK((v.x == 0 && v.y == 0 && v.z == 0));
    CHECK(p.driven(i) == (x.z < 2 * R));
  }
  CHECK(s.source_particles == expect);
  CHECK(s.source_particles == 8 * 7);
  CHECK(s.floor_particles == floor);
  // the sheet is integrated from there on; the floor stays put
  std::vector<gd::vec3d> floor0;
  for (std::size_t i : p.members(s.floor_mask)) floor0.push_back(p.position(i));
  sim.run(200);
  std::size_t k = 0;
  for (std::size_t i : sim.state().members(s.floor_mask)) {
    const gd::vec3d x = sim.state().position(i);
    CHECK((x.x == floor0[k].x && x.y == floor0[k].y && x.z == floor0[k].z));
    ++k;
  }
  for (std::size_t i : sim.state().members(s.source_mask)) CHECK_FALSE(sim.state().driven(i));
}

TEST_CASE("piston variants: thin strip, top and bottom halves, both ends, no frozen floor") {
  SUBCASE("thin strip: |x| < 2R around the origin, across the periodic boundary") {
    auto sim = make();
    const wave::started s = wave::virtual_piston{{.speed = 1, .sheet = wave::extent::thin_strip}}.start(sim, frame);
    // x columns at 1.25, 3.75, ..., 18.75 mm: within 2.5 mm of 0 (or 20 mm) are 1.25 and 18.75
    CHECK(s.source_particles == 2 * 7);
    for (std::size_t i : sim.state().members(s.source_mask)) {
      const double x = sim.state().position(i).x;
      CHECK((x < 2 * R || x > W - 2 * R));
    }
  }
  SUBCASE("top and bottom halves") {
    auto top = make();
    const wave::source_params tp{.speed = 1, .sheet = wave::extent::top_half, .half_depth = 0.01};
    const wave::started st = wave::virtual_piston{tp}.start(top, frame);
    for (std::size_t i : top.state().members(st.source_mask)) CHECK(top.state().position(i).z > surface - 0.01);
    auto bottom = make();
    wave::source_params bp = tp;
    bp.sheet = wave::extent::bottom_half;
    const wave::started sb = wave::virtual_piston{bp}.start(bottom, frame);
    for (std::size_t i : bottom.state().members(sb.source_mask)) CHECK(bottom.state().position(i).z < 0.01);
    CHECK(st.source_particles + sb.source_particles == 8 * 7);  // the halves split the sheet here
  }
  SUBCASE("two pistons at opposite ends") {
    auto sim = make();
    const wave::started s = wave::virtual_piston{{.speed = 3, .where = wave::ends::both}}.start(sim, frame);
    CHECK(s.far_source_particles == 8 * 7);
    for (std::size_t i : sim.state().members(s.far_source_mask)) {
      CHECK(sim.state().position(i).y > L - 2 * R);
      CHECK(sim.state().velocity(i).y == -3);
    }
  }
  SUBCASE("the frozen floor's height: below 2 mm (the authors' script) or 4 mm (two rows)") {
    auto low = make();
    const wave::started sl = wave::virtual_piston{{.speed = 1, .floor_height = 0.002}}.start(low, frame);
    CHECK(sl.source_particles == 8 * 7);  // the rows lie at z = 1.3 and 3.8 mm: one below either height
    CHECK(sl.floor_particles == 8 * 18);
    auto high = make();
    const wave::started sh = wave::virtual_piston{{.speed = 1, .floor_height = 0.004}}.start(high, frame);
    CHECK(sh.source_particles == 8 * 6);
    CHECK(sh.floor_particles == 2 * 8 * 18);
    for (std::size_t i = 0; i < high.state().size(); ++i)
      CHECK(high.state().driven(i) == (high.state().position(i).z < 0.004));
    // below the radius no centre lies; without the frozen floor a height means nothing
    auto refused = make();
    CHECK_THROWS_WITH_AS(wave::virtual_piston({.speed = 1, .floor_height = 0.001}).start(refused, frame),
                         doctest::Contains("frozen floor's height 0.001 m must be 0 (2R) or above the grains' radius"),
                         gd::configuration_error);
    CHECK_THROWS_WITH_AS(
        wave::virtual_piston({.speed = 1, .freeze_floor = false, .floor_height = 0.002}).start(refused, frame),
        doctest::Contains("height 0.002 m is given without the frozen floor"), gd::configuration_error);
  }
  SUBCASE("no frozen floor: the floor row is part of the sheet and free") {
    auto sim = make();
    const wave::started s = wave::virtual_piston{{.speed = 1, .freeze_floor = false}}.start(sim, frame);
    CHECK(s.source_particles == 8 * 8);
    CHECK(s.floor_mask == 0);
    for (std::size_t i = 0; i < sim.state().size(); ++i) CHECK_FALSE(sim.state().driven(i));
  }
}

TEST_CASE("virtual bender: one period of z0 + A sin(2 pi f t), A = v_p / (2 pi f), then at rest") {
  auto sim = make();
  const wave::virtual_bender bender{{.speed = 0.5}, 50e3};
  CHECK(bender.amplitude() == doctest::Approx(0.5 / (2 * pi * 50e3)));
  const wave::started s = bender.start(sim, frame);
  std::vector<std::pair<std::size_t, double>> z0;
  for (std::size_t i : sim.state().members(s.source_mask)) z0.emplace_back(i, sim.state().position(i).z);
  const double A = bender.amplitude(), w = 2 * pi * 50e3;
  bool follows = true, rests = true;
  sim.run(40, [&](const auto& m) {
    const double t = m.time();
    for (auto [i, z] : z0) {
      const gd::vec3d x = m.state().position(i), v = m.state().velocity(i);
      if (t < 1 / 50e3 - 1e-12) {
        follows = follows && std::fabs(x.z - (z + A * std::sin(w * t))) < 1e-15 &&
                  std::fabs(v.z - A * w * std::cos(w * t)) < 1e-12 && v.y == 0;
      } else if (t > 1 / 50e3 + 0.5e-6) {  // (the step at t = 1/f itself may take either side)
        rests = rests && std::fabs(x.z - z) < 1e-15 && v.z == 0 && v.y == 0;
      }
    }
  });
  CHECK(follows);
  CHECK(rests);
  CHECK(s.source_particles == 8 * 7);
}
