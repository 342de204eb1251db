// Contact history: its lifetime policies, and its survival of neighbour
// rebuilds, reordering and periodic wrapping.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <tuple>

#include <graindem/graindem.hpp>

#include "support/paper.hpp"

namespace gd = graindem;
using gd::test::radius;

namespace {

const double mass = gd::sphere_mass(radius, 2500);

// A sphere bounced sideways-sliding off a frozen one, twice: it touches,
// leaves and touches again; the skin is large so no rebuild happens between.
template <class Lifetime>
std::pair<double, double> record_at_second_touch(double skin) {
  using law = gd::contact_law<gd::hertz, gd::tangential_history<>, gd::none, gd::none, Lifetime>;
  gd::particles p;
  p.add({.id = 1, .radius = radius, .mass = mass});
  p.add({.id = 2, .radius = radius, .mass = mass, .position = {0.3e-3, 0, 2 * radius + 1e-6},
         .velocity = {0.05, 0.02, -0.05}});
  const auto base = p.define_group("base");
  p.add_to_group(base, [&](std::size_t i) { return p.id()[i] == 1; });
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, gd::test::paper_materials(0.9), law{},
                                 gd::velocity_verlet{}, {.dt = 1e-6, .skin = skin},
                                 gd::gravity{{0, 0, -9.81}});
  sim.drive(base, gd::frozen{});
  int phase = 0;  // 0 before, 1 in first contact, 2 apart, 3 second contact
  double after_first = 0;
  for (int s = 0; s < 200000 && phase < 3; ++s) {
    sim.run(1);
    const bool touching = sim.contact_count() > 0;
    if (phase == 0 && touching) phase = 1;
    else if (phase == 1 && !touching) {
      phase = 2;
      after_first = gd::norm(gd::vec3d{(*sim.pair_record(1, 2))[0], (*sim.pair_record(1, 2))[1],
                                       (*sim.pair_record(1, 2))[2]});
    } else if (phase == 2 && touching) {
      phase = 3;
    }
  }
  REQUIRE(phase == 3);
  const auto r = sim.pair_record(1, 2);
  REQUIRE(r);
  return {after_first, gd::norm(gd::vec3d{(*r)[0], (*r)[1], (*r)[2]})};
}

}  // namespace

TEST_CASE("keep_until_rebuild reuses history on re-contact; reset_on_separation does not") {
  const auto [kept_after, kept_again] = record_at_second_touch<gd::keep_until_rebuild>(0.01);
  const auto [reset_after, reset_again] = record_at_second_touch<gd::reset_on_separation>(0.01);
  CHECK(kept_after > 0);
  CHECK(reset_after == 0.0);
  // at the first step of the second contact the kept record still holds the
  // first contact's displacement plus one increment; the reset one only the increment
  CHECK(kept_again > 10 * reset_again);
  CHECK(reset_again > 0);
}

TEST_CASE("a rebuild drops the history of pairs that are apart") {
  // same bounce with a tiny skin: the gap between contacts triggers rebuilds
  const auto [after, again] = record_at_second_touch<gd::keep_until_rebuild>(1e-6);
  const auto [reset_after, reset_again] = record_at_second_touch<gd::reset_on_separation>(1e-6);
  CHECK(after > 0);
  CHECK(again == doctest::Approx(reset_again).epsilon(1e-9));
}

namespace {

gd::particles packing(std::size_t n, double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  gd::particles p;
  while (p.size() < n) {
    const gd::vec3d x{box * u(rng), box * u(rng), 0.002 + 0.03 * u(rng)};
    bool free = true;
    for (std::size_t i = 0; i < p.size() && free; ++i) {
      gd::vec3d d = x - p.position(i);
      d.x -= box * std::round(d.x / box);
      free = gd::norm(d) > 2.05 * radius;
    }
    if (free)
      p.add({.radius = radius, .mass = mass, .position = x,
             .velocity = {0.2 * (u(rng) - 0.5), 0.2 * (u(rng) - 0.5), -0.3},
             .angular_velocity = {50 * (u(rng) - 0.5), 50 * (u(rng) - 0.5), 50 * (u(rng) - 0.5)}});
  }
  return p;
}

}  // namespace

TEST_CASE("saved history follows particle ids through reordering and rebuilds") {
  using law = gd::paper_law<>;
  gd::domain d;
  d.axes[0] = {gd::axis_kind::periodic, 0, 0.012};
  auto sim = gd::make_simulation(packing(150, 0.012, 11), d, gd::test::paper_materials(), law{},
                                 gd::velocity_verlet{}, {.dt = 1e-6},
                                 gd::gravity{{0, 0, -9.81}}, gd::plane_wall<law>({.normal = gd::axis::z}));
  sim.run(30000);
  REQUIRE(sim.contact_count() > 20);
  const gd::particles& p = sim.state();
  const gd::verlet_list& list = sim.neighbors();
  const gd::pair_history& h = sim.history();
  const auto saved = h.save(list, p);

  // reorder the particles at random and rebuild from scratch
  gd::particles q = p;
  std::vector<std::size_t> order(q.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), std::mt19937_64(12));
  q.permute(order);
  gd::verlet_list list2;
  list2.build(q, d, 5e-4);
  gd::pair_history h2(law::history_size);
  h2.restore(list2, q, d, saved);

  const gd::image_shifts shifts(d);
  std::size_t kept = 0, dropped = 0;
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      if (!h.touched(k)) continue;
      const std::size_t j = list.partner(k);
      const double r = gd::norm(p.position(i) - (p.position(j) + shifts.shift[list.image(k)]));
      const bool overlapping = r < p.radius(i) + p.radius(j);
      // the same pair in the new list, in the row of either particle
      const std::size_t a = std::size_t(q.index_of(p.id()[i])), b = std::size_t(q.index_of(p.id()[j]));
      for (const auto& [lo, hi, sign] : {std::tuple{a, b, 1.0}, std::tuple{b, a, -1.0}})
      for (std::uint32_t m = list2.begin(lo); m < list2.end(lo); ++m) {
        if (list2.partner(m) != hi) continue;
        for (std::size_t c = 0; c < law::history_size; ++c)
          CHECK(h2.value(m, c) == (overlapping ? sign * h.value(k, c) : 0.0));
        CHECK(h2.touched(m) == overlapping);
        ++(overlapping ? kept : dropped);
      }
    }
  CHECK(kept > 20);
  std::printf("  %zu records kept, %zu dropped (touched since the last rebuild, apart now)\n", kept, dropped);
}

TEST_CASE("spatial sorting at rebuilds changes only round-off") {
  using law = gd::paper_law<>;
  gd::domain d;
  d.axes[0] = {gd::axis_kind::periodic, 0, 0.012};
  // settle a packing first, then continue it with and without sorting
  auto settle = gd::make_simulation(packing(150, 0.012, 13), d, gd::test::paper_materials(), law{},
                                    gd::velocity_verlet{}, {.dt = 1e-6},
                                    gd::gravity{{0, 0, -9.81}}, gd::plane_wall<law>({.normal = gd::axis::z}));
  settle.run(25000);
  REQUIRE(settle.contact_count() > 20);
  auto run = [&](std::size_t sort_every) {
    auto sim = gd::make_simulation(settle.state(), d, gd::test::paper_materials(), law{},
                                   gd::velocity_verlet{}, {.dt = 1e-6, .sort_every = sort_every},
                                   gd::gravity{{0, 0, -9.81}}, gd::plane_wall<law>({.normal = gd::axis::z}));
    sim.run(3000);
    return sim;
  };
  auto plain = run(0);
  auto sorted = run(1);
  REQUIRE(plain.rebuild_count() > 3);
  const auto& a = plain.state();
  const auto& b = sorted.state();
  double worst = 0;
  bool reordered = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t j = std::size_t(b.index_of(a.id()[i]));
    reordered = reordered || j != i;
    worst = std::max(worst, gd::norm(a.velocity(i) - b.velocity(j)) / (gd::norm(a.velocity(i)) + 1e-3));
  }
  std::printf("  largest relative velocity difference after 3000 steps: %.3g\n", worst);
  CHECK(reordered);
  CHECK(worst < 1e-10);
  CHECK(plain.contact_count() == sorted.contact_count());
}

TEST_CASE("history survives periodic wrapping of a contact across the boundary") {
  using law = gd::contact_law<gd::hertz, gd::tangential_history<>>;
  gd::domain d;
  d.axes[0] = {gd::axis_kind::periodic, 0, 0.01};
  gd::particles p;
  // a pair straddling x = 0, both drifting in -x (so particle 1 wraps to the
  // far side), pressed together along x, shearing along y
  p.add({.id = 1, .radius = radius, .mass = mass, .position = {3e-5, 0, 0}, .velocity = {-0.25, 0.05, 0}});
  p.add({.id = 2, .radius = radius, .mass = mass, .position = {3e-5 - 2 * radius + 1e-6, 0, 0},
         .velocity = {-0.15, -0.05, 0}});
  auto sim = gd::make_simulation(std::move(p), d, gd::material_table({{5e6, 0.2}}, {.restitution = 0.9, .friction = 1}),
                                 law{}, gd::velocity_verlet{}, {.dt = 1e-6, .skin = 2e-5});
  double before = 0;
  bool wrapped = false;
  for (int s = 0; s < 20000 && !wrapped; ++s) {
    const auto r = sim.pair_record(1, 2);
    if (r) before = (*r)[1];
    const std::size_t builds = sim.rebuild_count();
    sim.run(1);
    const double x1 = sim.state().position(std::size_t(sim.state().index_of(1))).x;
    wrapped = x1 > 0.005 && sim.rebuild_count() > builds;
  }
  REQUIRE(wrapped);
  REQUIRE(sim.contact_count() == 1);
  const auto after = sim.pair_record(1, 2);
  REQUIRE(after);
  CHECK(before != 0.0);
  // one step's increment at most; a reset would start again from zero
  CHECK(std::fabs((*after)[1] - before) < 0.05 * std::fabs(before));
}
