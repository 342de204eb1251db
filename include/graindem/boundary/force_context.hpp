#pragma once
// What an external interaction (a wall, gravity, ...) sees when it adds its
// forces after the particle-pair forces of a step.
#include <cstddef>

#include <graindem/material/material_table.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

struct force_context {
  particles& p;
  const material_table& materials;
  double dt;
  bool update_history;  // false during the setup evaluation of a run
  int threads = 1;      // for interactions that loop over particles in parallel
};

template <class E>
concept external_interaction = requires(E e, force_context& ctx) { e.add_forces(ctx); };

// An external interaction that can also add its forces a range of particles
// at a time, so that a step adds them inside the pair-force loop's threads,
// each thread for the particles whose pair forces it has just summed (no
// thread start of its own, no second pass over the forces):
//   begin_ranges(ctx, threads)                 once, before the ranges (optional)
//   add_forces_range(ctx, begin, end, thread)  for disjoint ranges covering
//                                              [0, size), concurrently, `thread`
//                                              in [0, threads)
//   end_ranges()                               once, after them (optional)
// A particle's forces must come out the same whatever the split, so results
// do not depend on the thread count; add_forces(ctx) must equal one range.
template <class E>
concept range_external = external_interaction<E> && requires(E e, force_context& ctx, std::size_t b, int t) {
  e.add_forces_range(ctx, b, b, t);
};

namespace detail {
template <class E>
void begin_ranges(E& e, force_context& ctx, int threads) {
  if constexpr (requires { e.begin_ranges(ctx, threads); }) e.begin_ranges(ctx, threads);
}
template <class E>
void end_ranges(E& e) {
  if constexpr (requires { e.end_ranges(); }) e.end_ranges();
}

// The optional hooks of an external interaction that keeps state beside
// the particles (a wall's near list and contact history):
//   attach(particles&, k)              once, as the k-th external interaction
//   rebuild(particles&, materials, skin)  at every neighbour rebuild
//   park_history(particles&)           its history onto the particles, so it
//                                      travels with them (then parked() is true)
//   unpark_history()                   the parked history is its own again
template <class E>
void attach_external(E& e, particles& p, std::size_t k) {
  if constexpr (requires { e.attach(p, k); }) e.attach(p, k);
}
template <class E>
void rebuild_near(E& e, particles& p, const material_table& m, double skin) {
  if constexpr (requires { e.rebuild(p, m, skin); }) e.rebuild(p, m, skin);
}
template <class E>
void park_history(E& e, particles& p) {
  if constexpr (requires { e.park_history(p); }) e.park_history(p);
}
template <class E>
void unpark_history(E& e) {
  if constexpr (requires { e.unpark_history(); }) e.unpark_history();
}
}  // namespace detail

}  // namespace graindem
