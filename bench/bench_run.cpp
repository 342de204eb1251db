// Whole-run throughput on any bed: reads a LIGGGHTS/LAMMPS dump (the last
// frame), sets up the seed paper's channel around it (periodic x, floor and
// end walls, lunar gravity, the paper's contact stack), gives the sheet
// y < 2R a 10 m/s +y velocity (the virtual piston) and runs N steps.
//
// usage: bench_run BED.dump STEPS [--threads N] [--loop vectorized|reference]
//                  [--sort-every N] [--length L] [--density RHO]
//                  [--replicate K]   tile the bed K times along the channel (K x length)
//                  [--check]         compare the vectorized and reference forces after one step
// Prints the throughput and the peak memory per particle.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <graindem/graindem.hpp>

namespace gd = graindem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_run BED.dump STEPS [--threads N] [--loop vectorized|reference] [--skin S] [--profile] "
                         "[--length L] [--density RHO]\n");
    return 2;
  }
  const std::string path = argv[1];
  const long steps = std::atol(argv[2]);
  double length = 0.2, density = 2500, skin = 5e-4;
  int threads = 1, replicate = 1;
  bool check = false, profile = false;
  std::size_t sort_every = 1;
  gd::force_loop loop = gd::force_loop::vectorized;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--check" || a == "--profile") {
      (a == "--check" ? check : profile) = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_run: %s needs a value\n", a.c_str());
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--length") length = std::atof(v.c_str());
    else if (a == "--density") density = std::atof(v.c_str());
    else if (a == "--skin") skin = std::atof(v.c_str());
    else if (a == "--threads") threads = std::atoi(v.c_str());
    else if (a == "--sort-every") sort_every = std::size_t(std::atol(v.c_str()));
    else if (a == "--replicate") replicate = std::max(1, std::atoi(v.c_str()));
    else if (a == "--loop" && (v == "vectorized" || v == "reference"))
      loop = v == "vectorized" ? gd::force_loop::vectorized : gd::force_loop::reference;
    else {
      std::fprintf(stderr, "bench_run: unknown option %s %s\n", a.c_str(), v.c_str());
      return 2;
    }
  }
  try {
    const gd::io::dump_frame frame = gd::io::read_last_frame(path);
    const gd::particles bed = gd::io::to_particles(frame, {.density = density, .radius = std::nullopt});
    gd::particles p;
    p.reserve(bed.size() * std::size_t(replicate));
    for (int k = 0; k < replicate; ++k)
      for (std::size_t i = 0; i < bed.size(); ++i) {
        gd::particle q = bed.get(i);
        q.id = -1;
        q.position.y += k * length;
        p.add(q);
      }
    const double R = p.max_radius();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.position(i).y < 2 * R) p.set_velocity(i, {0, 10, 0});
    using law = gd::paper_law<gd::coulomb::spring_only>;
    const gd::material_table m({{5e6, 0.2}}, {.restitution = 0.5, .friction = 1.0, .rolling_friction = 0.8,
                                              .rolling_damping = 2.0, .cohesion_energy_density = 1000.0});
    const double total = replicate * length;
    gd::domain d = gd::domain::channel(frame.hi[0] - frame.lo[0], total);
    d.axes[0] = {gd::axis_kind::periodic, frame.lo[0], frame.hi[0]};
    if (check) {
      // one step with each loop, without sorting so the particles stay in the same order
      auto a = gd::make_simulation(p, d, m, law{}, gd::velocity_verlet{}, {.dt = 1e-6, .skin = skin, .loop = gd::force_loop::reference},
                                   gd::gravity::lunar(), gd::plane_wall<law>({.normal = gd::axis::z}),
                                   gd::plane_wall<law>({.normal = gd::axis::y, .position = 0.0}),
                                   gd::plane_wall<law>({.normal = gd::axis::y, .position = total}));
      auto b = gd::make_simulation(p, d, m, law{}, gd::velocity_verlet{}, {.dt = 1e-6, .skin = skin, .loop = gd::force_loop::vectorized, .threads = threads},
                                   gd::gravity::lunar(), gd::plane_wall<law>({.normal = gd::axis::z}),
                                   gd::plane_wall<law>({.normal = gd::axis::y, .position = 0.0}),
                                   gd::plane_wall<law>({.normal = gd::axis::y, .position = total}));
      a.run(1);
      b.run(1);
      double worst = 0, worst_abs = 0, scale = 0;
      for (std::size_t i = 0; i < p.size(); ++i) scale = std::max(scale, gd::norm(a.state().force(i)));
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double diff = gd::norm(a.state().force(i) - b.state().force(i));
        const double f = gd::norm(a.state().force(i));
        worst_abs = std::max(worst_abs, diff / scale);
        if (f > 1e-6 * scale) worst = std::max(worst, diff / f);
      }
      std::printf("bench_run --check: after one step the vectorized and reference forces differ by at most %.3g "
                  "of the particle's force (%.3g of the largest force)\n", worst, worst_abs);
    }
    auto sim = gd::make_simulation(std::move(p), d, m, law{}, gd::velocity_verlet{},
                                   {.dt = 1e-6, .skin = skin, .sort_every = sort_every, .loop = loop, .threads = threads},
                                   gd::gravity::lunar(), gd::plane_wall<law>({.normal = gd::axis::z}),
                                   gd::plane_wall<law>({.normal = gd::axis::y, .position = 0.0}),
                                   gd::plane_wall<law>({.normal = gd::axis::y, .position = total}));
    sim.run(0);
    sim.set_profiling(profile);
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double n = double(sim.state().size());
    std::printf("bench_run: %.0f particles, %ld steps, %d thread%s, %s loop, SIMD width %zu: %.3f s, "
                "%.3f million particle-steps/s (%zu contacts, %zu neighbour builds)\n",
                n, steps, gd::thread_count(threads), gd::thread_count(threads) == 1 ? "" : "s",
                loop == gd::force_loop::vectorized ? "vectorized" : "reference", xsimd::batch<double>::size, wall,
                n * double(steps) / wall / 1e6, sim.contact_count(), sim.rebuild_count());
    if (profile) {
      const gd::step_profile pr = sim.profile();
      const double per = 1e3 / double(pr.steps);
      std::printf("  per step (ms): integration %.3f, rebuild check %.3f, rebuild %.3f, pair forces %.3f "
                  "(search %.3f, evaluation %.3f, sums %.3f), walls and gravity %.3f; total %.3f\n",
                  pr.integration * per, pr.rebuild_check * per, pr.rebuild * per, pr.pair_forces * per,
                  pr.contact_search * per, pr.contact_evaluation * per, pr.contact_sums * per,
                  pr.external_forces * per, pr.total() * per);
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("  %zu neighbour pairs listed; peak memory %.0f MiB, %.0f bytes per particle\n",
                sim.neighbors().pair_count(), double(usage.ru_maxrss) / 1024, double(usage.ru_maxrss) * 1024 / n);
  } catch (const gd::error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
