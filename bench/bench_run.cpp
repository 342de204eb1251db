// Whole-run throughput on any bed: reads a LIGGGHTS/LAMMPS dump (the last
// frame), sets up the seed paper's channel around it (periodic x, floor and
// end walls, lunar gravity, the paper's contact stack), gives the sheet
// y < 2R a 10 m/s +y velocity (the virtual piston) and runs N steps.
//
// usage: bench_run BED.dump STEPS [--threads N] [--loop vectorized|reference]
//                  [--length L] [--density RHO]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <graindem/graindem.hpp>

namespace gd = graindem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_run BED.dump STEPS [--threads N] [--loop vectorized|reference] "
                         "[--length L] [--density RHO]\n");
    return 2;
  }
  const std::string path = argv[1];
  const long steps = std::atol(argv[2]);
  double length = 0.2, density = 2500;
  int threads = 1;
  std::size_t sort_every = 1;
  gd::force_loop loop = gd::force_loop::vectorized;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--length") length = std::atof(v.c_str());
    else if (a == "--density") density = std::atof(v.c_str());
    else if (a == "--threads") threads = std::atoi(v.c_str());
    else if (a == "--sort-every") sort_every = std::size_t(std::atol(v.c_str()));
    else if (a == "--loop" && (v == "vectorized" || v == "reference"))
      loop = v == "vectorized" ? gd::force_loop::vectorized : gd::force_loop::reference;
    else {
      std::fprintf(stderr, "bench_run: unknown option %s %s\n", a.c_str(), v.c_str());
      return 2;
    }
  }
  try {
    const gd::io::dump_frame frame = gd::io::read_last_frame(path);
    gd::particles p = gd::io::to_particles(frame, {.density = density, .radius = std::nullopt});
    const double R = p.max_radius();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.position(i).y < 2 * R) p.set_velocity(i, {0, 10, 0});
    using law = gd::paper_law<gd::coulomb::spring_only>;
    const gd::material_table m({{5e6, 0.2}}, {.restitution = 0.5, .friction = 1.0, .rolling_friction = 0.8,
                                              .rolling_damping = 2.0, .cohesion_energy_density = 1000.0});
    gd::domain d = gd::domain::channel(frame.hi[0] - frame.lo[0], length);
    d.axes[0] = {gd::axis_kind::periodic, frame.lo[0], frame.hi[0]};
    auto sim = gd::make_simulation(std::move(p), d, m, law{}, gd::velocity_verlet{}, {.dt = 1e-6, .skin = 5e-4, .sort_every = sort_every, .loop = loop, .threads = threads},
                                   gd::gravity::lunar(), gd::plane_wall<law>({.normal = gd::axis::z}),
                                   gd::plane_wall<law>({.normal = gd::axis::y, .position = 0.0}),
                                   gd::plane_wall<law>({.normal = gd::axis::y, .position = length}));
    sim.run(0);
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double n = double(sim.state().size());
    std::printf("bench_run: %.0f particles, %ld steps, %d thread%s, %s loop, SIMD width %zu: %.3f s, "
                "%.3f million particle-steps/s (%zu contacts, %zu neighbour builds)\n",
                n, steps, gd::thread_count(threads), gd::thread_count(threads) == 1 ? "" : "s",
                loop == gd::force_loop::vectorized ? "vectorized" : "reference", xsimd::batch<double>::size, wall,
                n * double(steps) / wall / 1e6, sim.contact_count(), sim.rebuild_count());
    std::printf("  %zu neighbour pairs listed\n", sim.neighbors().pair_count());
  } catch (const gd::error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
