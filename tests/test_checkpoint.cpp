// Checkpoints: a restored run continues bit for bit as the uninterrupted
// one, and damaged files are refused with a message saying what is wrong.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {

using law = gd::paper_law<gd::coulomb::spring_only>;
constexpr double R = gd::paper::radius;
constexpr double width = 0.02, length = 0.04;

auto channel_sim(double dt = 1e-6) {
  std::vector<gd::plane_wall<law>> walls{gd::plane_wall<law>({.normal = gd::axis::z, .position = 0}),
                                         gd::plane_wall<law>({.normal = gd::axis::y, .position = 0}),
                                         gd::plane_wall<law>({.normal = gd::axis::y, .position = length})};
  return gd::make_simulation(gd::particles{}, gd::domain::channel(width, length), gd::paper::pouring_materials(), law{},
                             gd::velocity_verlet{}, {.dt = dt, .sort_every = 3, .threads = 2},
                             gd::plane_walls<law>(walls), gd::gravity::lunar());
}
using channel = decltype(channel_sim());

gd::stream_insertion<gd::monodisperse> stream() {
  return gd::stream_insertion<gd::monodisperse>(
      {.x_lo = 0, .x_hi = width, .y_lo = 0, .y_hi = length, .z_face = 0.02, .extrude = 0.02, .total = 600,
       .rate = 30000, .density = gd::paper::density, .seed = 17},
      gd::monodisperse(R));
}

std::string temp(const char* name) { return (std::filesystem::temp_directory_path() / name).string(); }

void save(const std::string& path, const channel& sim, const gd::stream_insertion<gd::monodisperse>& pour) {
  gd::io::checkpoint_writer w;
  sim.save_state(w.section("simulation"));
  pour.save_state(w.section("insertion"));
  w.write(path);
}
void load(const std::string& path, channel& sim, gd::stream_insertion<gd::monodisperse>& pour) {
  gd::io::checkpoint_reader r(path);
  auto s = r.section("simulation");
  sim.load_state(s);
  CHECK(s.at_end());
  auto i = r.section("insertion");
  pour.load_state(i);
}

bool identical(const channel& a, const channel& b) {
  const gd::particles &p = a.state(), &q = b.state();
  if (p.size() != q.size() || a.step_count() != b.step_count() || a.time() != b.time()) return false;
  for (std::size_t f = 0; f < gd::field_count; ++f)
    if (std::memcmp(p[gd::field(f)], q[gd::field(f)], p.size() * sizeof(double)) != 0) return false;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id()[i] != q.id()[i] || p.groups()[i] != q.groups()[i] || p.driven(i) != q.driven(i)) return false;
  return true;
}

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const gd::io_error& e) {
    return e.what();
  }
  return "no error";
}

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void write_bytes(const std::string& path, const std::vector<char>& b) {
  std::ofstream(path, std::ios::binary).write(b.data(), std::streamsize(b.size()));
}

}  // namespace

TEST_CASE("a run restored from a checkpoint continues bit for bit: pouring, trimming, tapping") {
  const std::string path = temp("graindem_test_checkpoint.gdck");
  auto straight = channel_sim();
  auto pour = stream();
  auto step = [](auto& p) { return [&p](auto& s) { p.step(s); }; };

  // mid-pour: particles streaming, others falling and colliding, walls touched
  straight.run(26000, step(pour));
  save(path, straight, pour);
  straight.run(4000, step(pour));
  {
    auto restored = channel_sim();
    auto pour2 = stream();
    load(path, restored, pour2);
    restored.run(4000, step(pour2));
    CHECK(identical(straight, restored));
    CHECK(pour2.inserted() == pour.inserted());
  }

  // right after a structural change (trimming) and with the floor sheet tapping
  gd::trim_above(straight, 0.008);
  const gd::sheet floor = gd::select_sheet(straight, "floor", 2, 0.0, 2 * R);
  straight.drive(floor.mask, gd::oscillation{{0, 0, 5e-4}, 30, 1.0});
  save(path, straight, pour);
  straight.run(3000);
  {
    auto restored = channel_sim();
    auto pour2 = stream();
    load(path, restored, pour2);
    restored.run(3000);
    CHECK(identical(straight, restored));
    CHECK(restored.contact_count() == straight.contact_count());
    // contact and wall history carried over
    const gd::particles& p = straight.state();
    std::size_t compared = 0;
    for (std::size_t i = 0; i < p.size() && compared < 50; ++i)
      for (std::size_t j = i + 1; j < p.size() && compared < 50; ++j)
        if (auto h = straight.pair_record(p.id()[i], p.id()[j])) {
          CHECK(*h == *restored.pair_record(p.id()[i], p.id()[j]));
          ++compared;
        }
    CHECK(compared > 0);
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto a = straight.external<0>()[k].record(p.id()[i]), b = restored.external<0>()[k].record(p.id()[i]);
        CHECK(a.has_value() == b.has_value());
        if (a && b) CHECK(*a == *b);
      }
  }
  std::filesystem::remove(path);
}

TEST_CASE("damaged or mismatched checkpoints are refused with a clear error") {
  const std::string path = temp("graindem_test_checkpoint_bad.gdck"), bad = path + ".bad";
  auto sim = channel_sim();
  auto pour = stream();
  sim.run(6000, [&](auto& s) { pour.step(s); });
  save(path, sim, pour);
  const std::vector<char> good = bytes_of(path);
  REQUIRE(good.size() > 1000);
  auto fresh_load = [&](const std::string& p) {
    auto s = channel_sim();
    auto q = stream();
    load(p, s, q);
  };

  std::vector<char> b(good.begin(), good.end() - 100);
  write_bytes(bad, b);
  CHECK(error_of([&] { fresh_load(bad); }).find("truncated or appended to") != std::string::npos);

  b.assign(good.begin(), good.begin() + 20);
  write_bytes(bad, b);
  CHECK(error_of([&] { fresh_load(bad); }).find("too short") != std::string::npos);

  b = good;
  b[b.size() / 2] ^= 0x10;
  write_bytes(bad, b);
  CHECK(error_of([&] { fresh_load(bad); }).find("checksum mismatch") != std::string::npos);

  b = good;
  b[0] = 'X';
  write_bytes(bad, b);
  CHECK(error_of([&] { fresh_load(bad); }).find("not a graindem checkpoint") != std::string::npos);

  b = good;
  b[8] = 7;  // version
  write_bytes(bad, b);
  CHECK(error_of([&] { fresh_load(bad); }).find("format version 7") != std::string::npos);

  b = good;
  std::swap(b[12], b[15]);  // byte-order mark as another machine would write it
  std::swap(b[13], b[14]);
  write_bytes(bad, b);
  CHECK(error_of([&] { fresh_load(bad); }).find("other byte order") != std::string::npos);

  CHECK(error_of([&] { fresh_load(path + ".missing"); }).find("cannot open") != std::string::npos);

  // a valid file for another composition: different time step
  CHECK(error_of([&] {
          auto s = channel_sim(2e-6);
          auto q = stream();
          load(path, s, q);
        }).find("construct it with the file's options") != std::string::npos);
  // a section that is not there
  CHECK(error_of([&] { gd::io::checkpoint_reader(path).section("sensors"); }).find("no section 'sensors'") !=
        std::string::npos);

  // the original still loads, and an interrupted write never replaces it
  CHECK(error_of([&] { fresh_load(path); }) == "no error");
  CHECK_FALSE(std::filesystem::exists(path + ".partial"));
  std::filesystem::remove(path);
  std::filesystem::remove(bad);
}

TEST_CASE("a user-function motion cannot be stored, and says so") {
  auto sim = channel_sim();
  auto pour = stream();
  sim.run(6000, [&](auto& s) { pour.step(s); });
  const auto g = sim.define_group("shaker");
  sim.add_to_group(g, [](std::size_t i) { return i < 3; });
  sim.drive(g, gd::prescribed_trajectory{[](double) { return gd::vec3d{}; }, [](double) { return gd::vec3d{}; }});
  gd::io::checkpoint_writer w;
  CHECK_THROWS_WITH_AS(sim.save_state(w.section("simulation")),
                       doctest::Contains("cannot be stored in a checkpoint"), gd::configuration_error);
}

namespace {
// The paper's Hertz slot under the same name, deriving a stiffer Y*: a law
// whose coefficients differ from the file's for the same materials.
struct stiffer_hertz : gd::hertz {
  coefficients<double> derive(const gd::material_table& m, int ti, int tj) const {
    coefficients<double> k = gd::hertz::derive(m, ti, tj);
    k.youngs_effective *= 2;
    return k;
  }
};

template <class Law>
auto small_sim() {
  gd::particles p;
  for (int k = 0; k < 4; ++k)
    p.add({.radius = R, .mass = gd::sphere_mass(R, gd::paper::density), .position = {0.01, 0.01 + 1.9 * R * k, R * (1 + 0.1 * k)}});
  return gd::make_simulation(std::move(p), gd::domain::channel(width, length), gd::paper::materials(), Law{},
                             gd::velocity_verlet{}, {.dt = 1e-6}, gd::gravity::lunar());
}
}  // namespace

TEST_CASE("a checkpoint holds its law's coefficients, and a law that derives others is refused") {
  using paper = gd::paper_law<>;
  using stiffer = gd::contact_law<stiffer_hertz, gd::tangential_history<>, gd::sjkr, gd::epsd>;
  using other_rolling = gd::contact_law<gd::hertz, gd::tangential_history<>, gd::sjkr, gd::epsd3>;
  const std::string path = temp("graindem_test_checkpoint_law.gdck");
  auto sim = small_sim<paper>();
  sim.run(100);
  {
    gd::io::checkpoint_writer w;
    sim.save_state(w.section("simulation"));
    w.write(path);
  }
  // the names and every pair's values, in slot order
  const std::vector<std::string> names = gd::coefficient_names<paper>();
  CHECK(names == std::vector<std::string>{"hertz.youngs_effective", "hertz.shear_effective", "hertz.beta",
                                          "tangential_history.friction", "sjkr.cohesion_energy_density",
                                          "epsd.rolling_friction", "epsd.rolling_damping"});
  auto load_into = [&](auto s) {
    gd::io::checkpoint_reader r(path);
    auto section = r.section("simulation");
    s.load_state(section);
    return s.step_count();
  };
  CHECK(load_into(small_sim<paper>()) == 100);
  const std::string derived = error_of([&] { load_into(small_sim<stiffer>()); });
  CHECK(derived.find("its run used hertz.youngs_effective = ") != std::string::npos);
  CHECK(derived.find("for types 1 and 1; this simulation's law derives ") != std::string::npos);
  const std::string renamed = error_of([&] { load_into(small_sim<other_rolling>()); });
  CHECK(renamed.find("written by a contact law with the coefficients (hertz.youngs_effective") != std::string::npos);
  CHECK(renamed.find("epsd3.rolling_friction") != std::string::npos);
  std::filesystem::remove(path);
}

TEST_CASE("a checkpoint from before the law's coefficients were stored loads and goes on exactly") {
  // tests/data/README.md: written by graindem at commit 932f91c, 100 steps
  auto loaded = small_sim<gd::paper_law<>>();
  {
    gd::io::checkpoint_reader r(GRAINDEM_TEST_DATA "/data/before_coefficients.gdck");
    auto s = r.section("simulation");
    loaded.load_state(s);
    CHECK(s.at_end());
  }
  CHECK(loaded.step_count() == 100);
  auto unbroken = small_sim<gd::paper_law<>>();
  unbroken.run(100);
  loaded.run(400);
  unbroken.run(400);
  const gd::particles &p = loaded.state(), &q = unbroken.state();
  REQUIRE(p.size() == q.size());
  for (std::size_t f = 0; f < gd::field_count; ++f)
    CHECK(std::memcmp(p[gd::field(f)], q[gd::field(f)], p.size() * sizeof(double)) == 0);
}

TEST_CASE("a simulation section written straight into the file is the same file, and a section is made once") {
  auto sim = channel_sim();
  auto pour = stream();
  sim.run(8000, [&](auto& s) { pour.step(s); });
  REQUIRE(sim.state().size() > 50);
  const std::string held = temp("graindem_test_held.gdck"), streamed = temp("graindem_test_streamed.gdck");
  save(held, sim, pour);
  {
    gd::io::checkpoint_writer w;
    gd::io::put_simulation(w, sim);
    pour.save_state(w.section("insertion"));
    w.write(streamed);
    // the writer can write again: the section is made from the simulation each time
    w.write(streamed);
    CHECK_THROWS_AS(w.section("simulation"), gd::configuration_error);
    CHECK_THROWS_AS(w.section_from("insertion", [](gd::io::stream_writer&) {}), gd::configuration_error);
  }
  const auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::vector<char> a = bytes(held), b = bytes(streamed);
  CHECK(a.size() > 20000);
  CHECK(a == b);
  auto restored = channel_sim();
  auto pour2 = stream();
  load(streamed, restored, pour2);
  CHECK(identical(sim, restored));
  // a section whose bytes differ between the count and the write is refused, and no file is left
  {
    gd::io::checkpoint_writer w;
    int calls = 0;
    w.section_from("unstable", [&](gd::io::stream_writer& out) {
      for (int k = 0; k <= calls; ++k) out.put(std::uint64_t(k));
      ++calls;
    });
    const std::string bad = temp("graindem_test_unstable.gdck");
    CHECK_THROWS_AS(w.write(bad), gd::io_error);
    CHECK_FALSE(std::filesystem::exists(bad));
    std::filesystem::remove(bad + ".partial");
  }
  std::filesystem::remove(held);
  std::filesystem::remove(streamed);
}
