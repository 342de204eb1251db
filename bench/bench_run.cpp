// Whole-run throughput on any bed: reads a LIGGGHTS/LAMMPS dump (the last
// frame), sets up the seed paper's channel around it (periodic x, floor and
// end walls, lunar gravity, the paper's contact stack), gives the sheet
// y < 2R a 10 m/s +y velocity (the virtual piston) and runs N steps.
//
// usage: bench_run BED.dump STEPS [--threads N] [--loop vectorized|reference]
//                  [--sort-every N] [--length L] [--density RHO] [--relist-share F]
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

#include "benchmark_bed.hpp"

namespace gd = graindem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_run BED.dump STEPS [--threads N] [--loop vectorized|reference] [--skin S] [--near F] "
                         "[--profile] [--length L] [--density RHO] [--sort-every N] [--relist-share F]\n");
    return 2;
  }
  const std::string path = argv[1];
  const long steps = std::atol(argv[2]);
  double length = 0.2, density = 2500, skin = 5e-4, near = gd::simulation_options{}.near_skin_fraction;
  double relist_share = 0.0;  // (a re-listing needs --sort-every above 1: a sorting rebuild is a full one)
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
    else if (a == "--near") near = std::atof(v.c_str());
    else if (a == "--relist-share") relist_share = std::atof(v.c_str());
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
    const bench::benchmark_bed bed =
        bench::read_bed(path, {.length = length, .density = density, .replicate = replicate});
    const gd::particles& p = bed.particles;
    if (check) {
      // one step with each loop, without sorting so the particles stay in the same order
      auto a = bench::make_run(p, bed, {.dt = 1e-6, .skin = skin, .loop = gd::force_loop::reference});
      auto b = bench::make_run(p, bed, {.dt = 1e-6, .skin = skin, .loop = gd::force_loop::vectorized, .threads = threads});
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
    auto sim = bench::make_run(p, bed, {.dt = 1e-6, .skin = skin, .near_skin_fraction = near, .sort_every = sort_every, .relist_share = relist_share, .loop = loop, .threads = threads});
    sim.run(0);
    sim.set_profiling(profile);
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double n = double(sim.state().size());
    std::printf("bench_run: %.0f particles, %ld steps, %d thread%s, %s loop, SIMD width %zu: %.3f s, "
                "%.3f million particle-steps/s (%zu contacts, %zu neighbour builds, %zu near-pair measurements)\n",
                n, steps, gd::thread_count(threads), gd::thread_count(threads) == 1 ? "" : "s",
                loop == gd::force_loop::vectorized ? "vectorized" : "reference", xsimd::batch<double>::size, wall,
                n * double(steps) / wall / 1e6, sim.contact_count(), sim.rebuild_count(), sim.near_pair_measurements());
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
