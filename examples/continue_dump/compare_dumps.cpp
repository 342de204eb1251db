// compare_dumps: compares two dump custom files frame by frame (frames with
// the same timestep, particles with the same id) and prints the largest
// relative deviation of positions, velocities and angular velocities. Exits
// with 1 if any deviation exceeds --tolerance (0 unless given: the files must
// agree exactly), 2 for a refused option or an unreadable file. Relative
// deviations use a floor (the particle radius for positions, 1e-3 of the
// largest speed for velocities) so values passing through zero do not
// dominate.
//
// usage: compare_dumps A.dump B.dump [--tolerance X]   (--help for all options)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include <graindem/io/dump.hpp>

#include "../common/command_line.hpp"

namespace gd = graindem;

int main(int argc, char** argv) {
  graindem_programs::command_line cli(
      "compare_dumps",
      "Compares two LAMMPS/LIGGGHTS dump custom files frame by frame (frames of the same timestep, particles of "
      "the same id) and prints the largest relative deviation of positions, velocities and angular velocities; "
      "exit status 1 when it exceeds --tolerance.");
  std::string a_path, b_path;
  double tolerance = 0;
  cli.text("A", a_path, "the first dump", "A.dump")->required()->check(CLI::ExistingFile);
  cli.text("B", b_path, "the second dump (the reference)", "B.dump")->required()->check(CLI::ExistingFile);
  cli.number("--tolerance", tolerance, "largest relative deviation allowed (0: the files agree exactly)")
      ->check(cli.non_negative);
  if (const auto done = cli.parse(argc, argv)) return *done;
  try {
    const auto a = gd::io::read_dump(a_path);
    const auto b = gd::io::read_dump(b_path);
    std::map<std::int64_t, const gd::io::dump_frame*> by_step;
    for (const auto& f : b) by_step[f.timestep] = &f;
    double vmax = 0, wmax = 0;
    for (const auto& f : b) {
      const gd::particles p = gd::io::to_particles(f, {.density = 1.0, .radius = 1.0});
      for (std::size_t i = 0; i < p.size(); ++i) {
        vmax = std::max(vmax, gd::norm(p.velocity(i)));
        wmax = std::max(wmax, gd::norm(p.angular_velocity(i)));
      }
    }
    double worst = 0;
    std::size_t compared = 0;
    std::printf("%12s %14s %14s %14s\n", "timestep", "position", "velocity", "ang. velocity");
    for (const auto& fa : a) {
      auto it = by_step.find(fa.timestep);
      if (it == by_step.end()) continue;
      const gd::particles pa = gd::io::to_particles(fa, {.density = 1.0, .radius = 1.0});
      const gd::particles pb = gd::io::to_particles(*it->second, {.density = 1.0, .radius = 1.0});
      if (pa.size() != pb.size()) {
        std::printf("timestep %lld: %zu particles against %zu\n", static_cast<long long>(fa.timestep), pa.size(),
                    pb.size());
        return 1;
      }
      double dx = 0, dv = 0, dw = 0;
      for (std::size_t i = 0; i < pb.size(); ++i) {
        const std::ptrdiff_t j = pa.index_of(pb.id()[i]);
        if (j < 0) {
          std::printf("timestep %lld: particle %lld missing from %s\n", static_cast<long long>(fa.timestep),
                      static_cast<long long>(pb.id()[i]), a_path.c_str());
          return 1;
        }
        const std::size_t k = std::size_t(j);
        for (int c = 0; c < 3; ++c) {
          auto rel = [](double x, double y, double floor) { return std::fabs(x - y) / (std::fabs(y) + floor); };
          dx = std::max(dx, rel(gd::component(pa.position(k), c), gd::component(pb.position(i), c), pb.radius(i)));
          dv = std::max(dv, rel(gd::component(pa.velocity(k), c), gd::component(pb.velocity(i), c), 1e-3 * vmax));
          dw = std::max(dw, rel(gd::component(pa.angular_velocity(k), c), gd::component(pb.angular_velocity(i), c),
                                1e-3 * wmax + 1e-300));
        }
      }
      std::printf("%12lld %14.3g %14.3g %14.3g\n", static_cast<long long>(fa.timestep), dx, dv, dw);
      worst = std::max({worst, dx, dv, dw});
      ++compared;
    }
    if (compared == 0) {
      std::puts("no common timesteps");
      return 1;
    }
    std::printf("largest relative deviation over %zu frames: %.3g\n", compared, worst);
    return worst <= tolerance ? 0 : 1;
  } catch (const gd::error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
