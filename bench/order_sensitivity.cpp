// How far round-off and one extra rebuild carry a run of the benchmark bed
// (the figures docs/mpi.md compares the distributed runs with):
//  1. the reference and the vectorised force loops (two summation orders)
//     after 1,000 steps;
//  2. the same, with a restart (setup evaluation and rebuild) at step 500;
//  3. one run against the same run given one extra rebuild at step 300,
//     at step 600 (what loading a checkpoint adds).
// Prints the largest velocity difference, relative to the largest velocity.
//
// usage: order_sensitivity BED.dump
#include <cstdio>

#include <graindem/graindem.hpp>

#include "benchmark_bed.hpp"

namespace gd = graindem;

namespace {

template <class A, class B>
double velocity_difference(const A& a, const B& b) {
  double dv = 0, vmax = 0;
  for (std::size_t i = 0; i < a.state().size(); ++i) {
    vmax = std::max(vmax, gd::norm(a.state().velocity(i)));
    const std::ptrdiff_t j = b.state().index_of(a.state().id()[i]);
    dv = std::max(dv, gd::norm(a.state().velocity(i) - b.state().velocity(std::size_t(j))));
  }
  return dv / vmax;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: order_sensitivity BED.dump\n");
    return 2;
  }
  try {
    const bench::benchmark_bed bed = bench::read_bed(argv[1], {});
    gd::simulation_options o{.dt = 1e-6, .skin = 5e-4, .sort_every = 1};
    auto vectorised = [&] { return bench::make_run(bed.particles, bed, o); };
    auto reference = [&] {
      gd::simulation_options r = o;
      r.loop = gd::force_loop::reference;
      return bench::make_run(bed.particles, bed, r);
    };
    {
      auto a = reference(), b = vectorised();
      a.run(1000);
      b.run(1000);
      std::printf("reference against vectorised loop, 1,000 steps: velocity %.3g\n", velocity_difference(a, b));
    }
    {
      auto a = reference(), b = vectorised();
      a.run(500);
      b.run(500);
      a.modify();
      b.modify();
      a.run(500);
      b.run(500);
      std::printf("the same with a restart at step 500: velocity %.3g\n", velocity_difference(a, b));
    }
    {
      auto a = vectorised(), b = vectorised();
      a.run(300);
      b.run(300);
      b.add_particles({});  // a rebuild at the next step, nothing else
      a.run(300);
      b.run(300);
      std::printf("one extra rebuild at step 300, at step 600: velocity %.3g\n", velocity_difference(a, b));
    }
  } catch (const gd::error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
