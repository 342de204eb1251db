// Writes a checkpoint with graindem as it was before the law's coefficients
// were stored (commit 6235807): four spheres of the paper's material.
#include <graindem/graindem.hpp>
namespace gd = graindem;
int main(int, char** argv) {
  const double R = gd::paper::radius;
  gd::particles p;
  for (int k = 0; k < 4; ++k)
    p.add({.radius = R, .mass = gd::sphere_mass(R, gd::paper::density), .position = {0.01, 0.01 + 1.9 * R * k, R * (1 + 0.1 * k)}});
  auto sim = gd::make_simulation(std::move(p), gd::domain::channel(0.02, 0.04), gd::paper::materials(), gd::paper_law<>{},
                                 gd::velocity_verlet{}, {.dt = 1e-6}, gd::gravity::lunar());
  sim.run(100);
  gd::io::checkpoint_writer w;
  sim.save_state(w.section("simulation"));
  w.write(argv[1]);
}
