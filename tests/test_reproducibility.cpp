// Reproducibility of whole runs, judged on the files a user keeps: the same
// inputs and seed give byte-identical checkpoint and dump files whatever the
// thread count; another seed gives different files; a run interrupted at a
// checkpoint and resumed (with another thread count) ends in the same bytes
// as the run that was never interrupted.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {

constexpr double length = 0.04;
const double R = gd::paper::radius;

std::string temp(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

auto channel(int threads) {
  return gd::channel::make(gd::particles{}, {.length = length}, gd::paper::pouring_materials(),
                           {.dt = 1e-6, .sort_every = 1, .threads = threads});
}

auto stream(std::uint64_t seed) {
  return gd::stream_insertion({.x_lo = 0, .x_hi = gd::paper::channel_width, .y_lo = 0, .y_hi = length,
                               .z_face = 0.03, .extrude = 0.02, .total = 300, .rate = 20000,
                               .density = gd::paper::density, .seed = seed},
                              gd::monodisperse(R));
}

// Pours `steps` steps from `seed` and writes the checkpoint and a dump.
void pour(std::uint64_t seed, int threads, std::int64_t steps, const std::string& stem) {
  auto sim = channel(threads);
  auto in = stream(seed);
  sim.run(steps, [&](auto& s) { in.step(s); });
  REQUIRE(sim.state().size() > 100);
  REQUIRE(sim.contact_count() > 20);
  gd::io::checkpoint_writer w;
  sim.save_state(w.section("simulation"));
  in.save_state(w.section("stream"));
  w.write(stem + ".gdck");
  gd::io::dump_writer d(stem + ".dump", {"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "omegax",
                                         "omegay", "omegaz", "fx", "fy", "fz", "tqx", "tqy", "tqz"});
  d.write(sim.state(), sim.box(), sim.step_count());
}

}  // namespace

TEST_CASE("the same inputs and seed give byte-identical files for 1, 2 and 3 threads; another seed does not") {
  const std::string a = temp("gd_repro_a"), b = temp("gd_repro_b"), c = temp("gd_repro_c"), e = temp("gd_repro_e");
  pour(21, 1, 30000, a);
  pour(21, 2, 30000, b);
  pour(21, 3, 30000, c);
  pour(22, 1, 30000, e);
  for (const char* ext : {".gdck", ".dump"}) {
    CAPTURE(ext);
    const std::vector<char> one = bytes_of(a + ext);
    CHECK(one == bytes_of(b + ext));
    CHECK(one == bytes_of(c + ext));
    CHECK(one != bytes_of(e + ext));
  }
  for (const std::string& s : {a, b, c, e})
    for (const char* ext : {".gdck", ".dump"}) std::filesystem::remove(s + ext);
}

TEST_CASE("a run resumed from its checkpoint, with another thread count, ends in the same bytes") {
  const std::string straight = temp("gd_repro_straight.gdck"), middle = temp("gd_repro_middle.gdck"),
                    resumed = temp("gd_repro_resumed.gdck");
  auto save = [](const std::string& path, const auto& sim, const auto& in) {
    gd::io::checkpoint_writer w;
    sim.save_state(w.section("simulation"));
    in.save_state(w.section("stream"));
    w.write(path);
  };
  {
    auto sim = channel(1);
    auto in = stream(5);
    sim.run(15000, [&](auto& s) { in.step(s); });
    save(middle, sim, in);
    sim.run(15000, [&](auto& s) { in.step(s); });
    save(straight, sim, in);
  }
  {
    auto sim = channel(2);
    auto in = stream(5);
    const gd::io::checkpoint_reader r(middle);
    gd::io::binary_reader s = r.section("simulation");
    sim.load_state(s);
    gd::io::binary_reader t = r.section("stream");
    in.load_state(t);
    sim.run(15000, [&](auto& x) { in.step(x); });
    save(resumed, sim, in);
  }
  CHECK(bytes_of(straight) == bytes_of(resumed));
  CHECK(bytes_of(straight) != bytes_of(middle));
  for (const std::string& s : {straight, middle, resumed}) std::filesystem::remove(s);
}
