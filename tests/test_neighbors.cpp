// The Verlet list against brute force, its rebuild rule, and the k-d tree
// overlap queries.
#include <doctest/doctest.h>

#include <random>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {

gd::particles random_spheres(std::size_t n, const gd::vec3d& box, double rmin, double rmax, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  gd::particles p;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = rmin + (rmax - rmin) * u(rng);
    p.add({.radius = r, .mass = gd::sphere_mass(r, 2500),
           .position = {box.x * u(rng), box.y * u(rng), box.z * u(rng)}});
  }
  return p;
}

void check_against_brute_force(const gd::particles& p, const gd::domain& d, double skin) {
  gd::verlet_list list;
  list.build(p, d, skin);
  const auto expected = gd::brute_force_pairs(p, d, skin);
  const auto actual = gd::listed_pairs(list);
  CHECK(expected.size() > 0);
  CHECK(actual.size() == expected.size());
  CHECK(actual == expected);
}

}  // namespace

TEST_CASE("Verlet list equals brute force for random configurations") {
  const gd::vec3d box{0.03, 0.02, 0.025};
  SUBCASE("open box, monodisperse") {
    check_against_brute_force(random_spheres(800, box, 1.25e-3, 1.25e-3, 1), gd::domain{}, 5e-4);
  }
  SUBCASE("open box, polydisperse") {
    check_against_brute_force(random_spheres(800, box, 0.5e-3, 2e-3, 2), gd::domain{}, 3e-4);
  }
  SUBCASE("periodic in x and y") {
    gd::domain d;
    d.axes[0] = {gd::axis_kind::periodic, 0, box.x};
    d.axes[1] = {gd::axis_kind::periodic, 0, box.y};
    check_against_brute_force(random_spheres(800, box, 0.8e-3, 1.5e-3, 3), d, 5e-4);
  }
  SUBCASE("periodic on every axis, with only two cells along x") {
    gd::domain d;
    const gd::vec3d small{0.0075, 0.02, 0.02};  // 2.5 cutoffs along x
    d.axes[0] = {gd::axis_kind::periodic, 0, small.x};
    d.axes[1] = {gd::axis_kind::periodic, 0, small.y};
    d.axes[2] = {gd::axis_kind::periodic, 0, small.z};
    check_against_brute_force(random_spheres(300, small, 1.25e-3, 1.25e-3, 4), d, 5e-4);
  }
  SUBCASE("a particle far from the others does not inflate the grid") {
    gd::particles p = random_spheres(200, box, 1e-3, 1e-3, 5);
    p.add({.radius = 1e-3, .mass = 1e-5, .position = {1e3, -2e3, 5e2}});
    gd::verlet_list list;
    list.build(p, gd::domain{}, 5e-4);
    CHECK(list.grid().cell_count() <= 2 * p.size() + 64);
    CHECK(gd::listed_pairs(list) == gd::brute_force_pairs(p, gd::domain{}, 5e-4));
  }
}

TEST_CASE("the list is rebuilt once a particle moves more than half the skin") {
  gd::particles p = random_spheres(50, {0.02, 0.02, 0.02}, 1e-3, 1e-3, 6);
  gd::verlet_list list;
  list.build(p, gd::domain{}, 4e-4);
  CHECK_FALSE(list.needs_rebuild(p));
  p[gd::field::x][7] += 1.99e-4;
  CHECK_FALSE(list.needs_rebuild(p));
  p[gd::field::y][7] += 0.3e-4;
  CHECK(list.needs_rebuild(p));
}

TEST_CASE("sphere_index finds exactly the overlapping spheres, across periodic boundaries") {
  const gd::vec3d box{0.02, 0.02, 0.02};
  gd::particles p = random_spheres(400, box, 0.5e-3, 1.5e-3, 8);
  gd::domain d;
  d.axes[0] = {gd::axis_kind::periodic, 0, box.x};
  const gd::sphere_index index(p, d);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  std::size_t hits = 0;
  for (int q = 0; q < 500; ++q) {
    const gd::vec3d c{box.x * u(rng), box.y * u(rng), box.z * u(rng)};
    const double r = 1e-3;
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < p.size(); ++i) {
      gd::vec3d del = c - p.position(i);
      del.x -= box.x * std::round(del.x / box.x);
      if (gd::norm(del) < r + p.radius(i)) expected.push_back(i);
    }
    const auto found = index.overlapping(c, r);
    CHECK(found == expected);
    hits += found.size();
  }
  CHECK(hits > 100);
}
