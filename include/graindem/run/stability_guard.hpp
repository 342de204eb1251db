#pragma once
// Loud failure for long runs. The simulation itself stops on a non-finite
// particle state and on a particle leaving a bounded axis (or removes and
// counts it, as the domain says); the guard adds an overlap limit, checked
// every `every` steps (run/guarded_run.hpp runs steps under it and keeps
// the state it stopped in).
//
//   graindem::stability_guard guard({.max_overlap = 0.05, .every = 100});
//   sim.run(steps, guard);
#include <cmath>
#include <cstdint>
#include <string>

#include <graindem/contact/contact.hpp>
#include <graindem/core/error.hpp>
#include <graindem/material/time_step.hpp>

namespace graindem {

struct stability_limits {
  double max_overlap = 0.05;  // overlap / smaller radius that counts as a blow-up
  std::int64_t every = 100;   // steps between checks
};

class stability_guard {
 public:
  explicit stability_guard(stability_limits l = {}) : l_(l) {
    if (!(l_.max_overlap > 0) || l_.every < 1)
      throw configuration_error(message("stability guard: max_overlap ", l_.max_overlap,
                                                " must be positive and every ", l_.every, " at least 1"));
  }
  const stability_limits& limits() const { return l_; }

  // Throws instability_error naming the pair, step, time, positions and the
  // time step against the Rayleigh and Hertz times if a contact overlaps too
  // much. Under a distributed decomposition every process calls it and all
  // throw together (the others saying that another process found the pair).
  template <class Sim>
  void check(const Sim& sim) const {
    sim.decomposition().together([&] { check_here(sim); }, sim.step_count());
  }

  // As a per-step observer.
  template <class Sim>
  void operator()(const Sim& sim) const {
    if (sim.step_count() % l_.every == 0) check(sim);
  }

 private:
  template <class Sim>
  void check_here(const Sim& sim) const {
    const particles& p = sim.state();
    sim.visit_contacts([&](std::size_t a, std::size_t b, std::size_t, const contact<double, particle_pair>& c) {
      // two particles the integrator leaves alone (driven or held) move
      // nothing of each other: their overlap is the prescription's (a body
      // driven through a frozen sheet) or the start state's, not a blow-up
      if (!p.integrated(a) && !p.integrated(b)) return;
      const double r = std::min(p.radius(a), p.radius(b));
      if (!(c.deltan > l_.max_overlap * r)) return;
      // named lower id first, whichever row the list keeps the pair in
      const std::size_t i = p.id()[a] < p.id()[b] ? a : b, j = i == a ? b : a;
      const time_step_estimate e = estimate_time_step(p, sim.materials());
      const vec3d xi = p.position(i), xj = p.position(j);
      throw instability_error(message(
          "particles ", p.id()[i], " and ", p.id()[j], " overlap by ", c.deltan, " m (", c.deltan / r,
          " of the smaller radius, limit ", l_.max_overlap, ") at step ", sim.step_count(), " (t = ", sim.time(),
          " s), at (", xi.x, ", ", xi.y, ", ", xi.z, ") and (", xj.x, ", ", xj.y, ", ", xj.z, "); dt = ", sim.dt(),
          " s against the Rayleigh time ", e.rayleigh, " s and the Hertz time ", e.hertz, " s at ", e.relative_speed,
          " m/s: a time step above about a fifth of either, or a driven body pushing too fast, is the likely cause"));
    });
  }

  stability_limits l_;
};

}  // namespace graindem
