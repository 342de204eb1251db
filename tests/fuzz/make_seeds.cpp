// Writes the seed inputs of the fuzz corpus: a small channel checkpoint (as
// a whole file and as content behind a valid header), a two-frame dump and a
// data file of the same particles.
//
// usage: make_seeds CORPUS_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include <graindem/graindem.hpp>

namespace gd = graindem;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds CORPUS_DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  for (const char* d : {"checkpoint", "dump", "data_file"}) std::filesystem::create_directories(dir / d);
  gd::particles p;
  const double r = gd::paper::radius;
  for (int k = 0; k < 6; ++k)
    p.add({.radius = r, .mass = gd::sphere_mass(r, gd::paper::density),
           .position = {0.004 + 2.2 * r * (k % 3), 0.01 + 2.2 * r * (k / 3), 1.05 * r + 0.5 * r * k},
           .velocity = {0, 0.01 * k, -0.05}});
  auto sim = gd::channel::make(p, {.length = 0.05}, gd::paper::materials());
  const std::uint32_t floor = sim.define_group("floor");
  sim.add_to_group(floor, [&](std::size_t i) { return i == 0; });
  sim.drive(floor, gd::frozen{});
  sim.run(200);
  const std::filesystem::path ck = dir / "checkpoint" / "channel.gdck";
  gd::io::save_checkpoint(ck.string(), sim);
  std::vector<char> bytes;
  {
    std::ifstream in(ck, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::filesystem::remove(ck);
  auto put = [](const std::filesystem::path& f, char first, const char* b, std::size_t n) {
    std::ofstream out(f, std::ios::binary);
    out.put(first);
    out.write(b, std::streamsize(n));
  };
  put(dir / "checkpoint" / "seed_whole_file", 0, bytes.data(), bytes.size());
  put(dir / "checkpoint" / "seed_content", 1, bytes.data() + 32, bytes.size() - 32);
  {
    gd::io::dump_writer w((dir / "dump" / "seed.dump").string());
    w.write(sim.state(), sim.box(), sim.step_count());
    sim.run(10);
    w.write(sim.state(), sim.box(), sim.step_count());
  }
  gd::io::write_data_file((dir / "data_file" / "seed.data").string(), sim.state(), sim.box());
  std::printf("seeds written under %s\n", dir.c_str());
  return 0;
}
