#pragma once
// The benchmark's setup around a bed, shared by bench_run and soak_run: the
// last frame of a LIGGGHTS/LAMMPS dump, optionally tiled K times along the
// channel, in the seed paper's channel (periodic x, floor and end walls,
// lunar gravity, the paper's contact stack with LIGGGHTS' Coulomb limit),
// with the sheet y < 2R given 10 m/s in +y at t = 0 (the virtual piston).
// bench/liggghts/in.bench_data is the same run for LIGGGHTS.
#include <string>

#include <graindem/graindem.hpp>

namespace bench {

namespace gd = graindem;
using law = gd::paper_law<gd::coulomb::spring_only>;

struct bed_setup {
  double length = 0.2;     // [m] of the bed along y (one tile)
  double density = 2500;   // [kg/m^3] when the dump has no mass column
  int replicate = 1;       // tiles along y
  double piston_speed = 10;  // [m/s]
};

struct benchmark_bed {
  gd::particles particles;
  gd::domain domain;
  double total_length = 0;
};

inline benchmark_bed read_bed(const std::string& path, const bed_setup& s) {
  const gd::io::dump_frame frame = gd::io::read_last_frame(path);
  const gd::particles bed = gd::io::to_particles(frame, {.density = s.density, .radius = std::nullopt});
  benchmark_bed b;
  b.particles.reserve(bed.size() * std::size_t(s.replicate));
  for (int k = 0; k < s.replicate; ++k)
    for (std::size_t i = 0; i < bed.size(); ++i) {
      gd::particle q = bed.get(i);
      q.id = -1;
      q.position.y += k * s.length;
      b.particles.add(q);
    }
  const double R = b.particles.max_radius();
  for (std::size_t i = 0; i < b.particles.size(); ++i)
    if (b.particles.position(i).y < 2 * R) b.particles.set_velocity(i, {0, s.piston_speed, 0});
  b.total_length = s.replicate * s.length;
  b.domain = gd::domain::channel(frame.hi[0] - frame.lo[0], b.total_length);
  b.domain.axes[0] = {gd::axis_kind::periodic, frame.lo[0], frame.hi[0]};
  return b;
}

inline gd::material_table bed_materials() {
  return gd::material_table({{5e6, 0.2}}, {.restitution = 0.5, .friction = 1.0, .rolling_friction = 0.8,
                                           .rolling_damping = 2.0, .cohesion_energy_density = 1000.0});
}

// The run over a decomposition (serial_decomposition: the serial run).
template <class Decomposition>
auto make_run(Decomposition dec, gd::particles p, const benchmark_bed& b, gd::simulation_options o) {
  return gd::make_distributed_simulation(std::move(dec), std::move(p), b.domain, bed_materials(), law{},
                                         gd::velocity_verlet{}, o, gd::gravity::lunar(),
                                         gd::plane_wall<law>({.normal = gd::axis::z}),
                                         gd::plane_wall<law>({.normal = gd::axis::y, .position = 0.0}),
                                         gd::plane_wall<law>({.normal = gd::axis::y, .position = b.total_length}));
}
inline auto make_run(gd::particles p, const benchmark_bed& b, gd::simulation_options o) {
  return make_run(gd::serial_decomposition{}, std::move(p), b, o);
}

}  // namespace bench
