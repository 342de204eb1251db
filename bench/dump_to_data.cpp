// dump_to_data: the last frame of a dump custom file as a LAMMPS data file
// (atom_style granular), with full precision, for read_data.
// usage: dump_to_data IN.dump OUT.data [--density RHO]
#include <cstdio>
#include <cstdlib>
#include <string>

#include <graindem/io/data_file.hpp>
#include <graindem/io/dump.hpp>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: dump_to_data IN.dump OUT.data [--density RHO]\n");
    return 2;
  }
  std::optional<double> density;
  if (argc >= 5 && std::string(argv[3]) == "--density") density = std::atof(argv[4]);
  try {
    const auto frame = graindem::io::read_last_frame(argv[1]);
    const auto p = graindem::io::to_particles(frame, {.density = density, .radius = std::nullopt});
    graindem::io::write_data_file(argv[2], p, frame.box());
    std::printf("dump_to_data: %zu particles from %s (timestep %lld) to %s\n", p.size(), argv[1],
                static_cast<long long>(frame.timestep), argv[2]);
  } catch (const graindem::error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
