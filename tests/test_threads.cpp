// The vectorized force loop: bit-identical results for any number of threads,
// and agreement with the scalar reference loop to round-off.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <utility>

#include <graindem/graindem.hpp>

#include "support/paper.hpp"

namespace gd = graindem;
using gd::test::radius;

namespace {

using law = gd::paper_law<gd::coulomb::total_force>;

// A random loose packing falling onto a floor, periodic in x and y.
gd::particles falling_bed(std::size_t n, double box, std::uint64_t seed) {
  gd::random_stream rng(seed);
  gd::particles p;
  const double m = gd::sphere_mass(radius, 2500);
  while (p.size() < n) {
    const gd::vec3d x{rng.uniform(0, box), rng.uniform(0, box), rng.uniform(1.1 * radius, 0.025)};
    bool free = true;
    for (std::size_t i = 0; i < p.size() && free; ++i) {
      gd::vec3d d = x - p.position(i);
      d.x -= box * std::round(d.x / box);
      d.y -= box * std::round(d.y / box);
      free = gd::norm_squared(d) > 4.2 * radius * radius;
    }
    if (free)
      p.add({.radius = radius * rng.uniform(0.9, 1.1), .mass = m, .position = x,
             .velocity = {rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), -0.5},
             .angular_velocity = {rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50)}});
  }
  return p;
}

gd::domain cell(double box) {
  gd::domain d;
  d.axes[0] = {gd::axis_kind::periodic, 0, box};
  d.axes[1] = {gd::axis_kind::periodic, 0, box};
  return d;
}

auto make(const gd::particles& p, double box, gd::force_loop loop, int threads) {
  return gd::make_simulation(p, cell(box), gd::test::paper_materials(), law{}, gd::velocity_verlet{},
                             {.dt = 1e-6, .sort_every = 4, .loop = loop, .threads = threads},
                             gd::gravity::lunar(), gd::plane_wall<law>({.normal = gd::axis::z}));
}

// Two runs ended in the same state, bit for bit: positions, velocities,
// forces, ids, contacts and the history, entry by entry (and the slots it is
// kept in, which are handed out in entry order whatever the thread count).
template <class SimA, class SimB>
void check_same_state(const SimA& one, const SimB& other, std::size_t history_size) {
  const gd::particles& a = one.state();
  const gd::particles& b = other.state();
  REQUIRE(a.size() == b.size());
  for (gd::field f : {gd::field::x, gd::field::y, gd::field::z, gd::field::vx, gd::field::vy, gd::field::vz,
                      gd::field::wx, gd::field::wy, gd::field::wz, gd::field::fx, gd::field::fz, gd::field::tx,
                      gd::field::tz})
    CHECK(std::memcmp(a[f], b[f], a.size() * sizeof(double)) == 0);
  CHECK(std::memcmp(a.id(), b.id(), a.size() * sizeof(std::int64_t)) == 0);
  CHECK(one.contact_count() == other.contact_count());
  REQUIRE(one.history().size() == other.history().size());
  CHECK(one.history().slots_in_use() == other.history().slots_in_use());
  std::size_t same = 0;
  for (std::size_t k = 0; k < one.history().size(); ++k) {
    bool equal = one.history().slot(k) == other.history().slot(k);
    for (std::size_t c = 0; c < history_size; ++c) {
      const double u = one.history().value(k, c), v = other.history().value(k, c);
      equal = equal && std::memcmp(&u, &v, sizeof(double)) == 0;
    }
    same += equal;
  }
  CHECK(same == one.history().size());
}

}  // namespace

TEST_CASE("the vectorized loop gives bit-identical results for 1, 2 and 3 threads") {
  const double box = 0.04;
  // settle a while first so that the bed is dense with contacts
  auto start = make(falling_bed(1000, box, 5), box, gd::force_loop::vectorized, 1);
  start.run(50000);
  REQUIRE(start.contact_count() > 300);
  std::printf("  %zu particles, %zu contacts; OpenMP %s; SIMD width %zu\n", start.state().size(),
              start.contact_count(), gd::has_openmp() ? "on" : "off (all runs use one thread)",
              xsimd::batch<double>::size);
  auto one = make(start.state(), box, gd::force_loop::vectorized, 1);
  one.run(2000);
  for (int threads : {2, 3}) {
    CAPTURE(threads);
    auto many = make(start.state(), box, gd::force_loop::vectorized, threads);
    many.run(2000);
    check_same_state(one, many, law::history_size);
  }
}

TEST_CASE("the vectorized and reference loops agree to round-off (bit for bit where the arithmetic is contracted alike)") {
  const double box = 0.04;
  auto start = make(falling_bed(1000, box, 6), box, gd::force_loop::reference, 1);
  start.run(50000);
  REQUIRE(start.contact_count() > 300);
  auto ref = make(start.state(), box, gd::force_loop::reference, 1);
  auto vec = make(start.state(), box, gd::force_loop::vectorized, 2);
  ref.run(1);
  vec.run(1);
  // forces after one step
  double worst = 0, scale = 0;
  const gd::particles& a = ref.state();
  const gd::particles& b = vec.state();
  for (std::size_t i = 0; i < a.size(); ++i) scale = std::max(scale, gd::norm(a.force(i)));
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, gd::norm(a.force(i) - b.force(i)) / scale);
  std::printf("  largest force difference after one step: %.3g of the largest force\n", worst);
  // Both loops sum a particle's contacts in one order (its own row, then
  // the rows that have it as partner, in row order), so they agree bit for
  // bit unless the compiler contracts the slot arithmetic differently in the
  // scalar and the vectorised code; round-off is all that is allowed. With
  // fused multiply-adds (a native build) the two loops contract differently,
  // and a force that is the small sum of large contact forces keeps a few
  // more ulps of the largest.
#if defined(__FMA__)
  CHECK(worst < 1e-12);
#else
  CHECK(worst < 1e-13);
#endif
  // Trajectories stay together: at round-off over a short run; over a longer
  // one a round-off difference may tip a contact across one of the model's
  // switches (the EPSD dashpot acts only below the rolling limit, the
  // spring-only Coulomb limit drops the dashpot while sliding), after which
  // the two differ by that one step's jump, still far below any real error.
  ref.run(99);
  vec.run(99);
  auto largest_difference = [&] {
    double dv = 0, vscale = 0;
    for (std::size_t i = 0; i < a.size(); ++i) vscale = std::max(vscale, gd::norm(a.velocity(i)));
    for (std::size_t i = 0; i < a.size(); ++i) dv = std::max(dv, gd::norm(a.velocity(i) - b.velocity(i)) / vscale);
    return dv;
  };
  const double dv100 = largest_difference();
  ref.run(900);
  vec.run(900);
  const double dv1000 = largest_difference();
  std::printf("  largest velocity difference after 100 and 1000 steps: %.3g and %.3g of the largest speed\n", dv100,
              dv1000);
  CHECK(dv100 < 1e-13);
  CHECK(dv1000 < 1e-6);
  CHECK(ref.contact_count() == vec.contact_count());
}

// The paper's beds are monodisperse and driven by a piston: the vectorised
// loop then broadcasts radius and mass and selects the effective mass of
// driven pairs; both paths must keep thread-count independence and agree
// with the reference loop.
TEST_CASE("monodisperse bed with a driven piston: bit-identical for 1, 2, 3 threads, round-off from the reference") {
  const double box = 0.04;
  gd::particles bed = falling_bed(800, box, 7);
  for (std::size_t i = 0; i < bed.size(); ++i) bed[gd::field::radius][i] = radius;
  auto start = make(bed, box, gd::force_loop::vectorized, 1);
  start.run(50000);
  REQUIRE(start.contact_count() > 150);
  auto run = [&](gd::force_loop loop, int threads) {
    auto s = make(start.state(), box, loop, threads);
    const std::uint32_t piston = s.define_group("piston");
    REQUIRE(s.add_to_group(piston, [&](std::size_t i) { return s.state().position(i).z < 3 * radius; }) > 20);
    REQUIRE(s.drive(piston, gd::prescribed_velocity{.velocity = {0, 0, 0.5}}) > 20);
    s.set_profiling(true);
    s.run(1500);
    return s;
  };
  auto one = run(gd::force_loop::vectorized, 1);
  const gd::step_profile pr = one.profile();
  CHECK(pr.steps == 1500);
  CHECK(pr.pair_forces > 0);
  CHECK(pr.contact_search + pr.contact_evaluation + pr.contact_sums <= pr.pair_forces);
  CHECK(pr.contact_evaluation > 0);
  for (int threads : {2, 3}) {
    CAPTURE(threads);
    auto many = run(gd::force_loop::vectorized, threads);
    for (gd::field f : {gd::field::x, gd::field::y, gd::field::z, gd::field::vx, gd::field::vz, gd::field::wx,
                        gd::field::fx, gd::field::fz, gd::field::ty})
      CHECK(std::memcmp(one.state()[f], many.state()[f], one.state().size() * sizeof(double)) == 0);
    CHECK(one.contact_count() == many.contact_count());
  }
  // against the reference over 100 steps (before any switch of the model can tip, see above)
  auto short_run = [&](gd::force_loop loop) {
    auto s = make(start.state(), box, loop, loop == gd::force_loop::vectorized ? 2 : 1);
    const std::uint32_t piston = s.define_group("piston");
    s.add_to_group(piston, [&](std::size_t i) { return s.state().position(i).z < 3 * radius; });
    s.drive(piston, gd::prescribed_velocity{.velocity = {0, 0, 0.5}});
    s.run(100);
    return s;
  };
  auto ref = short_run(gd::force_loop::reference);
  auto vec = short_run(gd::force_loop::vectorized);
  double dv = 0, vscale = 0;
  for (std::size_t i = 0; i < ref.state().size(); ++i) vscale = std::max(vscale, gd::norm(ref.state().velocity(i)));
  for (std::size_t i = 0; i < ref.state().size(); ++i)
    dv = std::max(dv, gd::norm(ref.state().velocity(i) - vec.state().velocity(i)) / vscale);
  std::printf("  monodisperse, driven: largest velocity difference from the reference after 100 steps: %.3g\n", dv);
  CHECK(dv < 1e-13);
  CHECK(ref.contact_count() == vec.contact_count());
}

namespace {
// An external interaction with no range form: a simulation holding it runs
// each part of the step as its own loop.
struct no_range_form {
  void add_forces(gd::force_context&) {}
};
}  // namespace

TEST_CASE("the fused step equals the step done part by part, bit for bit") {
  const double box = 0.04;
  auto start = make(falling_bed(800, box, 8), box, gd::force_loop::vectorized, 1);
  start.run(30000);
  REQUIRE(start.contact_count() > 150);
  auto run = [&](auto s) {
    const std::uint32_t piston = s.define_group("piston");
    const std::uint32_t shaker = s.define_group("shaker");
    const std::uint32_t pushed = s.define_group("pushed");
    REQUIRE(s.add_to_group(piston, [&](std::size_t i) { return s.state().position(i).z < 3 * radius; }) > 20);
    REQUIRE(s.add_to_group(shaker, [&](std::size_t i) {
      const gd::vec3d x = s.state().position(i);
      return x.z >= 3 * radius && x.x < 0.2 * box;
    }) > 20);
    REQUIRE(s.add_to_group(pushed, [&](std::size_t i) { return s.state().position(i).x > 0.8 * box; }) > 20);
    s.drive(piston, gd::prescribed_velocity{.velocity = {0.3, 0, 0}});
    s.drive(shaker, gd::oscillation{.amplitude = {1e-5, 0, 2e-5}, .frequency = 2000, .duration = 3e-4});
    s.template external<2>().group = pushed;
    s.run(1200);
    return s;
  };
  const gd::group_force push{.force = {1e-4, 0, -2e-4}};
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    const gd::simulation_options o{.dt = 1e-6, .sort_every = 4, .threads = threads};
    auto fused = run(gd::make_simulation(start.state(), cell(box), gd::test::paper_materials(), law{},
                                         gd::velocity_verlet{}, o, gd::gravity::lunar(),
                                         gd::plane_wall<law>({.normal = gd::axis::z}), push));
    auto parts = run(gd::make_simulation(start.state(), cell(box), gd::test::paper_materials(), law{},
                                         gd::velocity_verlet{}, o, gd::gravity::lunar(),
                                         gd::plane_wall<law>({.normal = gd::axis::z}), push, no_range_form{}));
    REQUIRE(fused.fused_step());
    REQUIRE(!parts.fused_step());
    REQUIRE(fused.rebuild_count() > 2);
    for (gd::field f : {gd::field::x, gd::field::y, gd::field::z, gd::field::vx, gd::field::vy, gd::field::vz,
                        gd::field::wx, gd::field::wy, gd::field::wz, gd::field::fx, gd::field::fy, gd::field::fz,
                        gd::field::tx, gd::field::ty, gd::field::tz})
      CHECK(std::memcmp(fused.state()[f], parts.state()[f], fused.state().size() * sizeof(double)) == 0);
    CHECK(fused.contact_count() == parts.contact_count());
    CHECK(fused.template external<1>().touching() == parts.template external<1>().touching());
    CHECK(fused.template external<1>().touching() > 0);
  }
}

namespace {
using reset_law = gd::contact_law<gd::hertz, gd::tangential_history<gd::coulomb::total_force>, gd::sjkr, gd::epsd,
                                  gd::reset_on_separation>;

template <class L>
auto make_near(const gd::particles& p, double box, double near_fraction, int threads) {
  return gd::make_simulation(p, cell(box), gd::test::paper_materials(), L{}, gd::velocity_verlet{},
                             {.dt = 1e-6, .near_skin_fraction = near_fraction, .sort_every = 4, .threads = threads},
                             gd::gravity::lunar(), gd::plane_wall<L>({.normal = gd::axis::z}));
}
}  // namespace

TEST_CASE_TEMPLATE("the near pairs change the time, never the result", L, law, reset_law) {
  // A polydisperse bed still falling onto the floor, with a fast piston
  // driven into it, so the near pairs are measured again and again and
  // pairs come and go between the measurements.
  const double box = 0.04;
  auto start = make_near<L>(falling_bed(1000, box, 8), box, 0.0, 1);
  start.run(8000);
  REQUIRE(start.contact_count() > 100);
  auto run = [&](double fraction, int threads, gd::vec3d velocity = {0, 0, 2.0}) {
    auto s = make_near<L>(start.state(), box, fraction, threads);
    const std::uint32_t piston = s.define_group("piston");
    REQUIRE(s.add_to_group(piston, [&](std::size_t i) { return s.state().position(i).z < 3 * radius; }) > 20);
    s.drive(piston, gd::prescribed_velocity{.velocity = velocity});
    s.run(3000);
    return s;
  };
  auto every_pair = run(0.0, 1);
  CHECK(every_pair.near_pair_measurements() == 0);
  {
    // the floor sheet ploughing along x at 12 m/s: measured again every
    // third step, were its grains' pairs and those of the grains it pushes
    // not all near pairs (fast: near_skin / 2 in under 16 steps)
    auto every_pair_fast = run(0.0, 1, {12.0, 0, 0});
    for (const int threads : {1, 2}) {
      auto near = run(0.15, threads, {12.0, 0, 0});
      std::printf("  plough at 12 m/s, %d thread(s): near pairs measured %zu times in 3000 steps, %zu rebuilds\n",
                  threads, near.near_pair_measurements(), near.rebuild_count());
      CHECK(near.near_pair_measurements() < 3 * near.rebuild_count());
      check_same_state(every_pair_fast, near, L::history_size);
    }
  }
  for (const auto& [fraction, threads] : {std::pair{0.3, 1}, {0.3, 3}, {0.05, 2}, {1.0, 1}}) {
    CAPTURE(fraction);
    CAPTURE(threads);
    auto near = run(fraction, threads);
    const std::size_t measured = near.near_pair_measurements();
    std::printf("  near_skin_fraction %.2f, %d thread(s): near pairs measured %zu times in 3000 steps, %zu rebuilds\n",
                fraction, threads, measured, near.rebuild_count());
    // measured at every rebuild and, unless the near skin is the whole
    // skin, in between, but not at every step
    CHECK(measured >= near.rebuild_count());
    if (fraction < 1) CHECK(measured > near.rebuild_count());
    CHECK(measured < 3000);
    check_same_state(every_pair, near, L::history_size);
  }
}

TEST_CASE("a near_skin_fraction outside [0, 1] is refused, naming the value") {
  const double box = 0.04;
  const gd::particles p = falling_bed(10, box, 9);
  for (double bad : {-0.1, 1.5, std::nan("")}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS(make_near<law>(p, box, bad, 1), doctest::Contains("near_skin_fraction"),
                         gd::configuration_error);
  }
}

TEST_CASE("the threads' shares of the rows follow their measured speed") {
  // 1,000 rows of equal estimated cost; thread 0 took twice as long as
  // thread 1 for the same cost
  gd::detail::thread_shares w;
  w.cost_before.resize(1001);
  for (std::size_t i = 0; i <= 1000; ++i) w.cost_before[i] = double(i);
  w.share = {0.5, 0.5};
  gd::detail::split_rows(w.cost_before, w.share, w.row_start);
  REQUIRE(w.row_start == std::vector<std::size_t>{0, 496, 1000});
  w.busy = {2.0, 1.0};
  // nothing changes until enough calls have been timed
  for (int c = 1; c < gd::detail::thread_shares::calls_per_share_update; ++c) gd::detail::update_shares(w);
  CHECK(w.share[0] == 0.5);
  gd::detail::update_shares(w);
  // speeds 496/2 and 504/1: thread 0 should take 0.330 of the work; the
  // share moves half way there
  const double target = (496.0 / 2) / (496.0 / 2 + 504.0);
  CHECK(w.share[0] == doctest::Approx(0.5 * (0.5 + target)));
  CHECK(w.share[0] + w.share[1] == doctest::Approx(1.0));
  CHECK(w.row_start[1] == 408);  // 0.4148 of 1,000 rows, down to a multiple of particles::pad
  CHECK(w.row_start[1] % gd::particles::pad == 0);
  CHECK(w.busy == std::vector<double>{0.0, 0.0});
  // a thread that was not timed (no work) leaves the split alone
  w.busy = {1.0, 0.0};
  for (int c = 0; c < gd::detail::thread_shares::calls_per_share_update; ++c) gd::detail::update_shares(w);
  CHECK(w.row_start[1] == 408);
}

TEST_CASE("re-listing only what moved gives the state of full rebuilds, bit for bit") {
  // A plough: a sheet of floor grains driven along x at 10 m/s through a
  // settling bed, across the periodic boundary, the grains it pushes fast
  // too, so most rebuilds re-list a few particles and some must be full.
  const double box = 0.04;
  auto start = make(falling_bed(800, box, 11), box, gd::force_loop::vectorized, 1);
  start.run(30000);
  REQUIRE(start.contact_count() > 150);
  auto run = [&](double share, int threads, bool sorted) {
    auto s = gd::make_simulation(start.state(), cell(box), gd::test::paper_materials(), law{}, gd::velocity_verlet{},
                                 {.dt = 1e-6, .sort_every = sorted ? 4u : 0u, .relist_share = share, .threads = threads},
                                 gd::gravity::lunar(), gd::plane_wall<law>({.normal = gd::axis::z}));
    const std::uint32_t plough = s.define_group("plough");
    REQUIRE(s.add_to_group(plough, [&](std::size_t i) {
      const gd::vec3d x = s.state().position(i);
      return x.z < 2.5 * radius && x.y < 0.15 * box;
    }) > 5);
    s.drive(plough, gd::prescribed_velocity{.velocity = {10, 0, 0}});
    s.run(4500);
    return s;
  };
  for (const bool sorted : {false, true}) {
    CAPTURE(sorted);
    auto full = run(0.0, 1, sorted);
    CHECK(full.relist_count() == 0);
    for (const auto& [share, threads] : {std::pair{0.25, 1}, {0.25, 2}, {0.1, 3}}) {
      CAPTURE(share);
      CAPTURE(threads);
      auto relisted = run(share, threads, sorted);
      std::printf("  %s, share %.2f, %d thread(s): %zu rebuilds, %zu of them re-listings, %zu new grids"
                  " (full rebuilds: %zu)\n",
                  sorted ? "sorted every 4 rebuilds" : "never sorted", share, threads, relisted.rebuild_count(),
                  relisted.relist_count(), relisted.neighbors().regrid_count(), full.rebuild_count());
      CHECK(relisted.rebuild_count() == full.rebuild_count());
      CHECK(relisted.relist_count() > (share > 0.2 ? relisted.rebuild_count() / 3 : 0));
      CHECK(relisted.relist_count() < relisted.rebuild_count());
      if (share > 0.2) CHECK(relisted.neighbors().regrid_count() > 0);
      const gd::particles& a = full.state();
      const gd::particles& b = relisted.state();
      REQUIRE(a.size() == b.size());
      for (gd::field f : {gd::field::x, gd::field::y, gd::field::z, gd::field::vx, gd::field::vy, gd::field::vz,
                          gd::field::wx, gd::field::wy, gd::field::wz, gd::field::fx, gd::field::fy, gd::field::fz,
                          gd::field::tx, gd::field::ty, gd::field::tz})
        CHECK(std::memcmp(a[f], b[f], a.size() * sizeof(double)) == 0);
      CHECK(full.contact_count() == relisted.contact_count());
      CHECK(full.template external<1>().touching() == relisted.template external<1>().touching());
      // every record of a touching pair, found by the pair (the lists may
      // differ in pairs listed beyond their reach, and in slots)
      std::map<std::pair<std::int64_t, std::int64_t>, std::array<double, law::history_size>> records;
      auto collect = [&](const auto& sim, bool fill) {
        std::size_t found = 0, same = 0;
        const auto& list = sim.neighbors();
        const auto& h = sim.history();
        for (std::size_t k = 0; k < list.pair_count(); ++k) {
          if (!h.touched(k)) continue;
          const std::pair key{sim.state().id()[list.owners()[k]], sim.state().id()[list.partner(k)]};
          std::array<double, law::history_size> v{};
          for (std::size_t c = 0; c < law::history_size; ++c) v[c] = h.value(k, c);
          if (fill) {
            records[key] = v;
          } else {
            ++found;
            const auto it = records.find(key);
            same += it != records.end() && std::memcmp(it->second.data(), v.data(), sizeof v) == 0;
          }
        }
        return std::pair{found, same};
      };
      collect(full, true);
      const auto [found, same] = collect(relisted, false);
      CHECK(found == records.size());
      CHECK(same == found);
    }
  }
  // A run saved and restored part-way re-lists as the unbroken one does, so
  // it writes the same bytes at the end (the list with its pairs beyond
  // reach, the records entry by entry).
  auto bytes_of = [](const auto& sim) {
    gd::io::binary_writer w;
    sim.save_state(w);
    return w.contiguous();
  };
  auto straight = run(0.25, 2, false);
  auto first = gd::make_simulation(start.state(), cell(box), gd::test::paper_materials(), law{}, gd::velocity_verlet{},
                                   {.dt = 1e-6, .relist_share = 0.25, .threads = 1}, gd::gravity::lunar(),
                                   gd::plane_wall<law>({.normal = gd::axis::z}));
  const std::uint32_t plough = first.define_group("plough");
  first.add_to_group(plough, [&](std::size_t i) {
    const gd::vec3d x = first.state().position(i);
    return x.z < 2.5 * radius && x.y < 0.15 * box;
  });
  first.drive(plough, gd::prescribed_velocity{.velocity = {10, 0, 0}});
  first.run(2203);
  REQUIRE(first.relist_count() > 10);
  const std::vector<unsigned char> middle = bytes_of(first);
  auto second = gd::make_simulation(start.state(), cell(box), gd::test::paper_materials(), law{}, gd::velocity_verlet{},
                                    {.dt = 1e-6, .relist_share = 0.25, .threads = 2}, gd::gravity::lunar(),
                                    gd::plane_wall<law>({.normal = gd::axis::z}));
  gd::io::binary_reader r(middle.data(), middle.size(), "the middle of the run");
  second.load_state(r);
  second.run(4500 - 2203);
  CHECK(second.relist_count() > 10);
  CHECK(bytes_of(second) == bytes_of(straight));
}
