// The Verlet list against brute force, its rebuild rule, and the k-d tree
// overlap queries.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <vector>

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
  SUBCASE("grains thrown far above a channel bed keep the bed's cells at the cutoff, and their pairs") {
    // a 30 cm x 2 cm x 1.5 cm bed, periodic in x, and 1 % of its grains
    // flying up to 30 m (10 m/s under lunar gravity), some in touching
    // pairs, some beside the channel's far end: spanned, the grid would
    // need 2,000 times its cells and be coarsened eightfold per axis
    const double R = 1.25e-3, skin = 5e-4, cutoff = 2 * R + skin;
    const gd::domain d = gd::domain::channel(0.02, 0.3);
    gd::particles p = random_spheres(6000, {0.02, 0.3, 0.015}, R, R, 6);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 30; ++k) {
      const gd::vec3d x{0.02 * u(rng), 0.3 * u(rng), 0.02 + 30 * u(rng)};
      p.add({.radius = R, .mass = 2e-5, .position = x});
      p.add({.radius = R, .mass = 2e-5, .position = {x.x, x.y + 2 * R - 1e-5, x.z}});  // its touching partner
    }
    p.add({.radius = R, .mass = 2e-5, .position = {0.01, 2.5, 0.001}});  // past the far wall
    p.add({.radius = R, .mass = 2e-5, .position = {0.0101, 2.5 + 2 * R, 0.001}});
    gd::verlet_list list;
    list.build(p, d, skin);
    const auto counts = list.grid().counts();
    // y: the bed's length (less its outer 1 % at each end) in cells of the cutoff
    CHECK(counts[1] >= long(0.3 / cutoff * 0.95));
    CHECK(counts[1] <= long(0.3 / cutoff));
    CHECK(counts[2] >= long(0.015 / cutoff * 0.9));
    CHECK(counts[2] <= long(0.015 / cutoff) + 1);
    const auto expected = gd::brute_force_pairs(p, d, skin);
    const auto actual = gd::listed_pairs(list);
    std::size_t flying = 0;  // pairs of thrown grains found
    for (const auto& q : expected) flying += p.position(q.i).z > 0.02 || p.position(q.i).y > 0.31;
    CHECK(flying >= 31);
    CHECK(actual == expected);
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

TEST_CASE("every pair is listed in the row of its higher-index particle") {
  const gd::particles p = random_spheres(600, {0.03, 0.02, 0.025}, 1e-3, 1.4e-3, 11);
  gd::verlet_list list;
  list.build(p, gd::domain::channel(0.03, 0.02), 5e-4);
  REQUIRE(list.pair_count() > 500);
  CHECK(list.oriented());
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) CHECK(list.partner(k) < i);
}

TEST_CASE("the list is the same whatever the number of threads building it") {
  const gd::particles p = random_spheres(3000, {0.03, 0.04, 0.05}, 1e-3, 1.4e-3, 13);
  const gd::domain d = gd::domain::channel(0.03, 0.04);
  gd::verlet_list one;
  one.build(p, d, 5e-4, 1);
  REQUIRE(one.pair_count() > 3000);
  for (int threads : {2, 3, 7}) {
    CAPTURE(threads);
    gd::verlet_list many;
    many.build(p, d, 5e-4, threads);
    REQUIRE(many.pair_count() == one.pair_count());
    bool same = true;
    for (std::size_t i = 0; i < one.rows(); ++i) same = same && one.begin(i) == many.begin(i);
    for (std::size_t k = 0; k < one.pair_count(); ++k)
      same = same && one.partner(k) == many.partner(k) && one.image(k) == many.image(k);
    CHECK(same);
  }
}

// A file written before pairs were kept in the higher-index row holds a list
// in the other orientation; loading re-orients it and moves the history.
TEST_CASE("a list restored in the other orientation is re-oriented, its history following with the sign") {
  const gd::particles p = random_spheres(400, {0.03, 0.02, 0.025}, 1e-3, 1.4e-3, 12);
  const gd::domain d = gd::domain::channel(0.03, 0.02);
  gd::verlet_list list;
  list.build(p, d, 5e-4);
  const std::size_t n = list.rows(), pairs = list.pair_count();
  REQUIRE(pairs > 300);
  // every pair moved into the row of its partner, seen from there
  struct entry {
    std::uint32_t row, partner;
    std::uint8_t image;
    std::size_t original;
  };
  std::vector<entry> flipped;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k)
      flipped.push_back({list.partner(k), std::uint32_t(i), std::uint8_t(26 - list.image(k)), k});
  std::stable_sort(flipped.begin(), flipped.end(), [](const entry& a, const entry& b) { return a.row < b.row; });
  std::vector<std::uint32_t> offset(n + 1, 0), partner, owner;
  std::vector<std::uint8_t> image;
  for (const entry& e : flipped) {
    ++offset[e.row + 1];
    partner.push_back(e.partner);
    image.push_back(e.image);
  }
  for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
  std::vector<double> hold;
  for (std::size_t i = 0; i < n; ++i)
    for (const double v : {p[gd::field::x][i], p[gd::field::y][i], p[gd::field::z][i]}) hold.push_back(v);
  gd::io::binary_writer w;
  w.tag("verlet_list");
  w.put(list.skin());
  w.put(list.cutoff());
  w.put(std::uint64_t(1));
  w.put_array(offset);
  w.put_array(partner);
  w.put_array(image);
  w.put_array(hold);
  gd::verlet_list back;
  const std::vector<unsigned char> bytes = w.contiguous();
  gd::io::binary_reader r(bytes.data(), bytes.size(), "test");
  back.load_state(r);
  REQUIRE(back.pair_count() == pairs);
  CHECK_FALSE(back.oriented());
  // history of the flipped entries: the original entry's values, negated;
  // every third pair has not touched and has no record
  gd::pair_history history(2);
  history.resize(pairs);
  auto has_record = [](std::size_t original) { return original % 3 != 0; };
  for (std::size_t k = 0; k < pairs; ++k) {
    if (!has_record(flipped[k].original)) continue;
    const std::uint32_t slot = history.open(k);
    const double v = double(flipped[k].original + 1);
    history.slot_values(0)[slot] = -v;
    history.slot_values(1)[slot] = -0.5 * v;
  }
  history.rearrange(back.reorient());
  CHECK(back.oriented());
  // the same pairs in the same rows as a fresh build (order within a row may
  // differ), each with its own history
  std::size_t matched = 0;
  for (std::size_t i = 0; i < n; ++i) {
    REQUIRE(back.end(i) - back.begin(i) == list.end(i) - list.begin(i));
    for (std::uint32_t k = back.begin(i); k < back.end(i); ++k) {
      std::size_t original = pairs;
      for (std::uint32_t e = list.begin(i); e < list.end(i); ++e)
        if (list.partner(e) == back.partner(k) && list.image(e) == back.image(k)) original = e;
      REQUIRE(original < pairs);
      CHECK(history.touched(k) == has_record(original));
      const double v = has_record(original) ? double(original + 1) : 0.0;
      CHECK(history.value(k, 0) == v);
      CHECK(history.value(k, 1) == 0.5 * v);
      ++matched;
    }
  }
  CHECK(matched == pairs);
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

namespace {
// A cohesion slot whose reach shrinks as R* grows: a constant pull F0 from
// the touch until the gap reaches s_c = c / R*. The neighbour list and the
// search must reach as far as the smallest R* in the bed, R/2 for a pair of
// equal grains, not R.
struct shrinking_bridge {
  using slot_kind = gd::slot_kind::cohesion;
  static constexpr const char* name = "shrinking_bridge";
  static constexpr std::size_t history_size = 1;  // 1 once formed
  static constexpr bool beyond_contact = true;
  struct params {
    double force = 1e-4;    // F0 [N]
    double scale = 5e-8;    // c [m^2]: s_c = c / R*
  };
  params p{};
  template <class T>
  struct coefficients {
    T force, scale;
  };
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("force", c.force...);
    f("scale", c.scale...);
  }
  coefficients<double> derive(const gd::material_table&, int, int) const { return {p.force, p.scale}; }
  double reach(const coefficients<double>& k, double reff) const { return k.scale / reff; }
  template <class T, class K>
  GRAINDEM_INLINE auto acts(const gd::contact<T, K>& c, const coefficients<T>& k, const T* h) const {
    return (h[0] != T(0.0) && -c.deltan < k.scale / c.reff) || c.deltan > T(0.0);
  }
  template <class T, class K>
  GRAINDEM_INLINE void apply(gd::contact<T, K>& c, const coefficients<T>& k, T* h) const {
    h[0] = T(1.0);
    c.force_i -= c.en * k.force;
  }
};
}  // namespace

TEST_CASE("a law whose reach shrinks with R* is listed to its reach at the bed's smallest R*") {
  using law = gd::contact_law<gd::hertz, gd::tangential_history<>, shrinking_bridge, gd::epsd, gd::reset_on_separation>;
  const double R = 1e-3, m = gd::sphere_mass(R, 2500), mu = m / 2;
  const shrinking_bridge::params bridge{};
  const double sc = bridge.scale / (R / 2);  // 1e-4 m for the pair; 5e-5 m at R* = R
  const double v_escape = std::sqrt(2 * bridge.force * sc / mu);
  gd::domain box;
  for (auto& a : box.axes) a = {gd::axis_kind::bounded, -0.01, 0.01};
  const gd::material_table materials({{.youngs_modulus = 5e6, .poisson_ratio = 0.2}}, {.restitution = 0.5});
  for (const gd::force_loop loop : {gd::force_loop::reference, gd::force_loop::vectorized}) {
    CAPTURE(int(loop));
    // parting at 0.85 of the escape speed: the gap reaches 0.72 s_c = 7.2e-5 m before the pull brings them back
    const double v = 0.85 * v_escape;
    gd::particles p;
    p.add({.radius = R, .mass = m, .position = {-R + 5e-10, 0, 0}, .velocity = {-v / 2, 0, 0}});
    p.add({.radius = R, .mass = m, .position = {R - 5e-10, 0, 0}, .velocity = {v / 2, 0, 0}});
    auto sim = gd::make_simulation(std::move(p), box, materials, law{}, gd::velocity_verlet{},
                                   {.dt = 1e-7, .skin = 1e-6, .loop = loop});
    double widest = 0;
    bool back = false;
    for (int s = 0; s < 4000 && !back; ++s) {
      sim.run(10);
      const gd::particles& q = sim.state();
      const double gap = gd::norm(q.position(1) - q.position(0)) - 2 * R;
      widest = std::max(widest, gap);
      back = q.velocity(1).x - q.velocity(0).x < 0;  // turned round: still held
    }
    CHECK(widest > 1.2 * bridge.scale / R);  // past the reach at R* = R
    CHECK(widest < sc);
    CHECK(back);
  }
}
