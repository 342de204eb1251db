// Structure-of-arrays particle storage.
#include <doctest/doctest.h>

#include <cstdint>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {
gd::particle sphere(std::int64_t id, double x) {
  return {.id = id, .type = 1, .radius = 1e-3, .mass = 1e-5, .position = {x, 2 * x, 3 * x},
          .velocity = {-x, 0, 0}, .angular_velocity = {0, x, 0}};
}
}  // namespace

TEST_CASE("fields are padded, aligned and inert beyond size()") {
  gd::particles p;
  for (int i = 0; i < 5; ++i) p.add(sphere(-1, i));
  CHECK(p.size() == 5);
  CHECK(p.padded_size() == 8);
  for (gd::field f : {gd::field::x, gd::field::vx, gd::field::radius, gd::field::mass})
    CHECK(reinterpret_cast<std::uintptr_t>(p[f]) % gd::storage_alignment == 0);
  for (std::size_t i = 5; i < 8; ++i) {
    CHECK(p[gd::field::radius][i] == 1.0);
    CHECK(p[gd::field::mass][i] == 1.0);
    CHECK(p[gd::field::x][i] == 0.0);
    CHECK(p.motion_of()[i] == gd::motion::driven);
  }
  CHECK(p.id()[0] == 1);  // ids are assigned from 1 when not given
  CHECK(p.id()[4] == 5);
}

TEST_CASE("ids are stable through permutation and removal; attached data moves along") {
  gd::particles p;
  for (int i = 0; i < 10; ++i) p.add(sphere(100 + i, 0.001 * i));
  const std::size_t h = p.attach("tag", 2);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.attached(h)[2 * i] = double(p.id()[i]);
    p.attached(h)[2 * i + 1] = -double(p.id()[i]);
  }
  const std::uint32_t g = p.define_group("even");
  CHECK(p.add_to_group(g, [&](std::size_t i) { return p.id()[i] % 2 == 0; }) == 5);
  p.permute({9, 8, 7, 6, 5, 4, 3, 2, 1, 0});
  CHECK(p.id()[0] == 109);
  CHECK(p.index_of(100) == 9);
  CHECK(p.position(0).x == doctest::Approx(0.009));
  const auto removed = p.remove_if([&](std::size_t i) { return p.id()[i] % 3 == 0; });
  CHECK(removed.size() == 3);  // 102, 105, 108
  CHECK(p.size() == 7);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.attached(h)[2 * i] == double(p.id()[i]));
    CHECK(p.attached(h)[2 * i + 1] == -double(p.id()[i]));
    CHECK(bool(p.groups()[i] & g) == (p.id()[i] % 2 == 0));
    CHECK(p.position(i).y == doctest::Approx(2 * 0.001 * double(p.id()[i] - 100)));
  }
  CHECK(p.index_of(102) == -1);
  CHECK(p.index_of(101) >= 0);
  CHECK(p.members(g).size() == 3);
  CHECK(p.group_mask("even") == g);
  CHECK(p.group_mask("odd") == 0);
  CHECK_THROWS_AS(p.attach("tag", 1), gd::configuration_error);
}

TEST_CASE("get returns what add stored") {
  gd::particles p;
  const auto q = sphere(42, 0.5);
  p.add(q);
  const auto r = p.get(0);
  CHECK(r.id == 42);
  CHECK(r.position.z == 1.5);
  CHECK(r.velocity.x == -0.5);
  CHECK(r.angular_velocity.y == 0.5);
  CHECK(gd::sphere_inertia(r.mass, r.radius) == doctest::Approx(0.4 * 1e-5 * 1e-6));
}
