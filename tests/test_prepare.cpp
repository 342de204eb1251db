// Bed preparation: stream insertion, settling, trimming, the floor sheet and
// tapping.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {

using law = gd::paper_law<gd::coulomb::spring_only>;
constexpr double R = gd::paper::radius;
constexpr double width = 0.02, length = 0.04;

auto channel_sim(gd::particles p = {}) {
  std::vector<gd::plane_wall<law>> walls{gd::plane_wall<law>({.normal = gd::axis::z, .position = 0}),
                                         gd::plane_wall<law>({.normal = gd::axis::y, .position = 0}),
                                         gd::plane_wall<law>({.normal = gd::axis::y, .position = length})};
  return gd::make_simulation(std::move(p), gd::domain::channel(width, length), gd::paper::pouring_materials(), law{},
                             gd::velocity_verlet{}, {.dt = 1e-6}, gd::plane_walls<law>(walls), gd::gravity::lunar());
}

gd::stream_params small_stream(std::uint64_t seed) {
  return {.x_lo = 0, .x_hi = width, .y_lo = 0, .y_hi = length, .z_face = 0.03, .extrude = 0.02,
          .total = 500, .rate = 25000, .density = gd::paper::density, .seed = seed};
}

// Smallest gap |x_i - x_j| - (R_i + R_j) between particle `i` and any other.
template <class Sim>
double smallest_gap(const Sim& sim, std::size_t i) {
  const gd::particles& p = sim.state();
  double g = 1e300;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (j == i) continue;
    gd::vec3d d = p.position(i) - p.position(j);
    d.x -= width * std::round(d.x / width);
    g = std::min(g, std::sqrt(gd::norm_squared(d)) - p.radius(i) - p.radius(j));
  }
  return g;
}

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("stream insertion: batches of rate x interval, no overlaps, ballistic until the face") {
  auto sim = channel_sim();
  gd::stream_insertion pour(small_stream(7), gd::monodisperse(R));
  CHECK(pour.interval() == doctest::Approx(0.01));  // 2 cm extrusion at 2 m/s
  CHECK(pour.batch_size() == 250);
  double worst_gap = 1e300;
  std::size_t checked = 0;
  bool ballistic = true;
  sim.run(20500, [&](auto& s) {
    const std::size_t before = s.state().size();
    const std::size_t n = pour.step(s);
    if (n) {
      // every new particle is clear of every other particle and of the walls
      for (std::size_t i = before; i < s.state().size(); ++i, ++checked) {
        worst_gap = std::min(worst_gap, smallest_gap(s, i));
        const gd::vec3d x = s.state().position(i);
        CHECK(x.y - R >= 0);
        CHECK(x.y + R <= length);
        CHECK(x.z - R >= 0.03);
        CHECK(x.z + R <= 0.05);
      }
    }
    // particles above the face move at exactly the insertion velocity
    const gd::particles& p = s.state();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.position(i).z > 0.03 + 1e-9 && p.driven(i))
        ballistic = ballistic && p.velocity(i).x == 0 && p.velocity(i).y == 0 && p.velocity(i).z == -2.0;
  });
  CHECK(pour.done());
  CHECK(pour.batches() == 2);
  CHECK(checked == 500);
  CHECK(sim.state().size() == 500);
  CHECK(worst_gap >= 0);
  CHECK(ballistic);
  // once through the face they fall freely: faster than the stream
  double vz_min = 0;
  for (std::size_t i = 0; i < sim.state().size(); ++i) vz_min = std::min(vz_min, sim.state().velocity(i).z);
  CHECK(vz_min < -2.0);
}

TEST_CASE("stream insertion is reproducible from its seed") {
  auto run = [](std::uint64_t seed) {
    auto sim = channel_sim();
    gd::stream_insertion pour(small_stream(seed), gd::monodisperse(R));
    sim.run(12000, [&](auto& s) { pour.step(s); });
    return sim;
  };
  auto a = run(11), b = run(11), c = run(12);
  REQUIRE(a.state().size() == b.state().size());
  bool same = true, differs = false;
  for (std::size_t i = 0; i < a.state().size(); ++i) {
    const gd::vec3d xa = a.state().position(i), xb = b.state().position(i), xc = c.state().position(i);
    same = same && xa.x == xb.x && xa.y == xb.y && xa.z == xb.z && a.state().id()[i] == b.state().id()[i];
    differs = differs || xa.x != xc.x;
  }
  CHECK(same);
  CHECK(differs);
}

TEST_CASE("a batch the region cannot take is refused whole, with the numbers") {
  auto sim = channel_sim();
  gd::stream_params p = small_stream(3);
  p.total = 20000;
  p.rate = 2e6;  // 20,000 particles into 16 cm^3
  gd::stream_insertion pour(p, gd::monodisperse(R));
  const std::string e = error_of([&] { pour.insert_batch(sim); });
  CHECK(e.find("batch 1") != std::string::npos);
  CHECK(e.find("of 20000 particles") != std::string::npos);
  CHECK(e.find("Lower the rate") != std::string::npos);
  CHECK(sim.state().size() == 0);
  CHECK(pour.inserted() == 0);
  CHECK(error_of([&] {
          gd::stream_params q = small_stream(3);
          q.velocity = {0, 0, 1};
          gd::stream_insertion bad(q, gd::monodisperse(R));
        }).find("must be negative") != std::string::npos);
}

TEST_CASE("polydisperse streams: discrete mass fractions and a truncated log-normal") {
  gd::random_stream rng(5);
  // equal mass fractions of r and 2r: eight times as many small ones by number
  gd::discrete_sizes two({1e-3, 2e-3}, {0.5, 0.5});
  CHECK(two.number_fractions()[0] == doctest::Approx(8.0 / 9.0));
  std::size_t small = 0;
  for (int k = 0; k < 90000; ++k) small += two.sample(rng) == 1e-3;
  CHECK(double(small) / 90000 == doctest::Approx(8.0 / 9.0).epsilon(0.01));
  gd::lognormal_sizes ln(1e-3, 0.3, 0.5e-3, 2e-3);
  std::vector<double> r;
  for (int k = 0; k < 20001; ++k) r.push_back(ln.sample(rng));
  std::sort(r.begin(), r.end());
  CHECK(r.front() >= 0.5e-3);
  CHECK(r.back() <= 2e-3);
  CHECK(r[10000] == doctest::Approx(1e-3).epsilon(0.02));  // the median survives the symmetric-in-log truncation
  CHECK(ln.max_radius() == 2e-3);
  // a polydisperse pour still never overlaps
  auto sim = channel_sim();
  gd::stream_params p = small_stream(9);
  p.total = 300;
  gd::stream_insertion pour(p, gd::lognormal_sizes(R, 0.25, 0.7 * R, 1.4 * R));
  pour.insert_batch(sim);
  double worst = 1e300;
  for (std::size_t i = 0; i < sim.state().size(); ++i) worst = std::min(worst, smallest_gap(sim, i));
  CHECK(worst >= 0);
  CHECK(sim.state().max_radius() <= 1.4 * R);
}

TEST_CASE("settling stops on the mean-force criterion, and at the time limit otherwise") {
  // a layer of spheres dropped from just above the floor: they ring on their
  // wall contacts until damping and the zeroing bring them to rest
  gd::particles layer;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 12; ++j)
      layer.add({.radius = R, .mass = gd::sphere_mass(R, gd::paper::density),
                 .position = {(i + 0.5) * width / 6, (j + 0.5) * length / 12, 1.02 * R}});
  auto sim = channel_sim(std::move(layer));
  sim.set_materials(gd::paper::materials());
  const gd::settle_result quick = gd::settle(sim, {.zero_every = 0.001, .threshold = 1e-9, .time_limit = 0.5});
  CHECK(quick.settled);
  REQUIRE(quick.history.size() >= 2);
  CHECK(quick.history.back().mean_force < 1e-9);
  for (std::size_t k = 0; k + 1 < quick.history.size(); ++k) CHECK(quick.history[k].mean_force >= 1e-9);
  CHECK(quick.elapsed < 0.5);
  CHECK(quick.elapsed == doctest::Approx(0.001 * double(quick.history.size())));
  // a criterion it cannot meet ends at the time limit, sampled at each zeroing
  const gd::settle_result limited = gd::settle(sim, {.zero_every = 0.001, .threshold = 1e-300, .time_limit = 0.004});
  CHECK_FALSE(limited.settled);
  CHECK(limited.history.size() == 4);
  CHECK(limited.elapsed == doctest::Approx(0.004));
  CHECK(error_of([&] { gd::settle(sim, {.zero_every = 0}); }).find("must be positive") != std::string::npos);
}

TEST_CASE("a settling stopped part-way and resumed from a checkpoint is the settling never stopped, bit for bit") {
  gd::particles layer;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 12; ++j)
      layer.add({.radius = R, .mass = gd::sphere_mass(R, gd::paper::density),
                 .position = {(i + 0.5) * width / 6, (j + 0.5) * length / 12, (1.02 + 0.01 * ((i + j) % 3)) * R}});
  const gd::settle_params params{.zero_every = 0.001, .threshold = 1e-300, .time_limit = 0.006};
  auto unbroken = channel_sim(layer);
  unbroken.set_materials(gd::paper::materials());
  const gd::settle_result whole = gd::settle(unbroken, params);
  REQUIRE(whole.history.size() == 6);

  // stopped at the 7th check: every 150 steps, six inside each 1000-step
  // interval (none at its end, where the velocities are zeroed), so the
  // first check of the second interval
  const std::string path = (std::filesystem::temp_directory_path() / "graindem_test_settle_progress.gdck").string();
  {
    auto first = channel_sim(layer);
    first.set_materials(gd::paper::materials());
    gd::settle_progress at;
    int checks = 0;
    const gd::settle_result part = gd::settle(
        first, params, at, [](const auto&, const gd::settle_sample&) { return true; },
        [&](const auto&) { return ++checks == 7; }, 150);
    CHECK(part.stopped);
    CHECK_FALSE(part.settled);
    CHECK(at.history.size() == 1);
    CHECK(at.into_interval == 150);
    gd::io::checkpoint_writer w;
    gd::io::put_simulation(w, first);
    at.save_state(w.section("settle"));
    w.write(path);
  }
  auto resumed = channel_sim();
  resumed.set_materials(gd::paper::materials());
  gd::settle_progress at;
  {
    gd::io::checkpoint_reader r(path);
    auto s = r.section("simulation");
    resumed.load_state(s);
    auto st = r.section("settle");
    at.load_state(st);
  }
  std::filesystem::remove(path);
  const gd::settle_result rest = gd::settle(
      resumed, params, at, [](const auto&, const gd::settle_sample&) { return true; }, [](const auto&) { return false; },
      150);
  CHECK_FALSE(rest.stopped);
  REQUIRE(rest.history.size() == whole.history.size());
  for (std::size_t k = 0; k < whole.history.size(); ++k) {
    CHECK(rest.history[k].time == whole.history[k].time);
    CHECK(rest.history[k].mean_force == whole.history[k].mean_force);
    CHECK(rest.history[k].kinetic_energy == whole.history[k].kinetic_energy);
  }
  CHECK(rest.elapsed == whole.elapsed);
  const gd::particles &a = resumed.state(), &b = unbroken.state();
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a.position(i).x == b.position(i).x);
    CHECK(a.position(i).z == b.position(i).z);
    CHECK(a.velocity(i).z == b.velocity(i).z);
  }
  // a progress from another time step is refused, not misread
  gd::settle_progress far;
  far.begun = true;
  far.into_interval = 5000;
  CHECK(error_of([&] { gd::settle(resumed, params, far, [](const auto&, const gd::settle_sample&) { return true; },
                                  [](const auto&) { return false; }, 150); })
            .find("5000 steps into an interval of 1000") != std::string::npos);
}

TEST_CASE("trimming removes every particle above the height and reports them; the floor sheet taps") {
  auto sim = channel_sim();
  gd::stream_params p = small_stream(4);
  p.total = 500;
  gd::stream_insertion pour(p, gd::monodisperse(R));
  sim.run(45000, [&](auto& s) { pour.step(s); });
  const std::size_t before = sim.state().size();
  const double H = 0.006;
  std::size_t above = 0;
  for (std::size_t i = 0; i < before; ++i) above += sim.state().position(i).z > H;
  REQUIRE(above > 0);
  const std::vector<gd::particle> removed = gd::trim_above(sim, H);
  CHECK(removed.size() == above);
  CHECK(sim.state().size() == before - above);
  for (std::size_t i = 0; i < sim.state().size(); ++i) CHECK(sim.state().position(i).z <= H);
  for (const gd::particle& q : removed) CHECK(q.position.z > H);
  sim.run(10);  // the run goes on with the trimmed bed

  const gd::sheet floor = gd::select_sheet(sim, "floor", 2, 0.0, 2 * R);
  REQUIRE(floor.members > 0);
  std::vector<std::pair<std::int64_t, double>> z0;
  for (std::size_t i : sim.state().members(floor.mask)) z0.emplace_back(sim.state().id()[i], sim.state().position(i).z);
  const double t0 = sim.time();
  bool follows = true;
  gd::tap(sim, floor.mask, {.amplitude = 5e-4, .frequency = 30, .duration = 0.01}, [&](const auto& s) {
    const double phase = 2 * 3.14159265358979323846 * 30 * (s.time() - t0);
    for (auto [id, z] : z0) {
      const std::ptrdiff_t i = s.state().index_of(id);
      follows = follows && std::fabs(s.state().position(std::size_t(i)).z - (z + 5e-4 * std::sin(phase))) < 1e-15;
      follows = follows && std::fabs(s.state().velocity(std::size_t(i)).z -
                                     2 * 3.14159265358979323846 * 30 * 5e-4 * std::cos(phase)) < 1e-12;
    }
  });
  CHECK(follows);
  // after tapping the sheet is integrated again
  for (std::size_t i : sim.state().members(floor.mask)) CHECK_FALSE(sim.state().driven(i));
}
