// Two spheres collide; prints the restitution the installed library gives.
#include <cmath>
#include <cstdio>

#include <graindem/graindem.hpp>

namespace gd = graindem;

int main() {
  using law = gd::paper_law<gd::coulomb::total_force>;
  const double R = 1.25e-3, m = gd::sphere_mass(R, 2500);
  gd::particles p;
  p.add({.radius = R, .mass = m, .position = {-R - 1e-5, 0, 0}, .velocity = {0.25, 0, 0}});
  p.add({.radius = R, .mass = m, .position = {R + 1e-5, 0, 0}, .velocity = {-0.25, 0, 0}});
  const gd::material_table mats({{5e6, 0.2}}, {.restitution = 0.5});
  auto sim = gd::make_simulation(std::move(p), gd::domain{}, mats, law{}, gd::velocity_verlet{}, {.dt = 1e-6});
  sim.run(2000);
  const double e = (sim.state().velocity(1).x - sim.state().velocity(0).x) / 0.5;
  std::printf("graindem %s: restitution %.4f\n", gd::version.text, e);
  return std::fabs(e - 0.5) < 1e-3 ? 0 : 1;
}
