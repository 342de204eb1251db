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

// Every external interaction adds its forces after the pair forces of a
// step; what else it does it declares (boundary/external_hooks.hpp).
template <class E>
concept external_interaction = requires(E e, force_context& ctx) { e.add_forces(ctx); };

}  // namespace graindem
