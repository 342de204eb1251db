#pragma once
// Differential tests against another code's dumps (LIGGGHTS, LAMMPS): a
// simulation run through a reference dump's frames and compared with it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <graindem/graindem.hpp>

namespace graindem::test {

inline graindem::domain bounded_box(double lo, double hi) {
  graindem::domain d;
  for (auto& a : d.axes) a = {graindem::axis_kind::bounded, lo, hi};
  return d;
}

struct deviation {
  double position = 0, velocity = 0, angular_velocity = 0;
  std::size_t differing = 0, values = 0;  // values not equal to the bit
  std::int64_t first_differing_step = -1;
  double worst_at_half = 0;  // the largest relative deviation over the first half of the run (or up to `until`)
};

// Runs sim through the frames of a reference dump and returns the largest
// relative deviation of positions, velocities and spins over every frame;
// relative errors use a floor (length_scale for positions, 1e-3 of the
// largest reference speed or spin otherwise) so that values passing through
// zero do not dominate. Counts the values that differ in any bit, the first
// step at which one does, and the largest deviation up to `until` (default:
// half the run).
template <class Sim>
deviation compare(Sim& sim, const std::vector<graindem::io::dump_frame>& frames, double length_scale,
                  std::int64_t until = -1, const char* reference = "the reference") {
  double vmax = 0, wmax = 0;
  for (const auto& f : frames)
    for (std::size_t r = 0; r < f.atoms(); ++r)
      for (int a = 0; a < 3; ++a) {
        vmax = std::max(vmax, std::fabs(f.at(r, std::size_t(f.column("vx") + a))));
        wmax = std::max(wmax, std::fabs(f.at(r, std::size_t(f.column("omegax") + a))));
      }
  deviation dev;
  const auto update = [&](double& worst, double a, double b, double scale) {
    worst = std::max(worst, std::fabs(a - b) / (std::fabs(b) + scale));
    ++dev.values;
    if (a != b) ++dev.differing;
  };
  const std::int64_t half = until >= 0 ? until : frames.back().timestep / 2;
  for (const auto& f : frames) {
    const std::size_t differing_before = dev.differing;
    sim.run(f.timestep - sim.step_count());
    const auto& p = sim.state();
    REQUIRE(p.size() == f.atoms());
    for (std::size_t r = 0; r < f.atoms(); ++r) {
      const std::ptrdiff_t i = p.index_of(static_cast<std::int64_t>(f.at(r, 0)));
      REQUIRE(i >= 0);
      const auto x = p.position(std::size_t(i)), v = p.velocity(std::size_t(i)),
                 w = p.angular_velocity(std::size_t(i));
      for (int a = 0; a < 3; ++a) {
        update(dev.position, graindem::component(x, a), f.at(r, std::size_t(f.column("x") + a)), length_scale);
        update(dev.velocity, graindem::component(v, a), f.at(r, std::size_t(f.column("vx") + a)), 1e-3 * vmax);
        update(dev.angular_velocity, graindem::component(w, a), f.at(r, std::size_t(f.column("omegax") + a)),
               1e-3 * wmax);
      }
    }
    if (dev.first_differing_step < 0 && dev.differing > differing_before) dev.first_differing_step = f.timestep;
    if (f.timestep <= half)
      dev.worst_at_half = std::max({dev.position, dev.velocity, dev.angular_velocity});
  }
  std::printf("    max relative deviation: position %.3g, velocity %.3g, angular velocity %.3g; "
              "%zu of %zu values differ from %s (to the bit)",
              dev.position, dev.velocity, dev.angular_velocity, dev.differing, dev.values, reference);
  if (dev.first_differing_step >= 0)
    std::printf(" (first at step %lld; largest over the first %lld steps %.3g)",
                static_cast<long long>(dev.first_differing_step), static_cast<long long>(half), dev.worst_at_half);
  std::printf("\n");
  return dev;
}

}  // namespace graindem::test
