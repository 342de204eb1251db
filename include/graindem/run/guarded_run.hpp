#pragma once
// A run that fails loudly and keeps its evidence: steps under a
// stability_guard, and on an instability a final checkpoint of the state
// the run stopped in, named in the error passed on.
//
//   graindem::stability_guard guard({.max_overlap = 0.05, .every = 100});
//   graindem::run_guarded(sim, steps, guard, "stopped.gdck");
#include <cstdint>
#include <string>

#include <graindem/core/error.hpp>
#include <graindem/io/checkpoint.hpp>
#include <graindem/run/stability_guard.hpp>

namespace graindem {

// Runs steps under the guard; on an instability writes the state it stopped
// in to `checkpoint` and rethrows with the file named.
template <class Sim, class Observer>
void run_guarded(Sim& sim, std::int64_t steps, const stability_guard& guard, const std::string& checkpoint,
                 Observer&& observe) {
  try {
    sim.run(steps, [&](auto& s) {
      guard(s);
      observe(s);
    });
  } catch (const instability_error& e) {
    try {
      io::save_checkpoint(checkpoint, sim);
    } catch (const error& w) {
      throw instability_error(message(std::string(e.what()).substr(11), "; the final checkpoint could not be written: ",
                                              std::string(w.what()).substr(11)));
    }
    throw instability_error(message(std::string(e.what()).substr(11), "; the state at the stop is in ", checkpoint));
  }
}

template <class Sim>
void run_guarded(Sim& sim, std::int64_t steps, const stability_guard& guard, const std::string& checkpoint) {
  run_guarded(sim, steps, guard, checkpoint, [](const auto&) {});
}

}  // namespace graindem
