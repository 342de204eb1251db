// Fuzz target: the LAMMPS/LIGGGHTS dump reader (frames of atoms and `dump
// local` frames of contacts), the conversion of each frame to particles (with
// and without density and radius defaults), and the overlaps of a frame of
// atoms read from the contacts' frame that follows it (analyze --pair-dumps).
//
// Any graindem::error is a correct refusal; anything else is a defect.
#include <graindem/analyze/dump_series.hpp>
#include <graindem/graindem.hpp>

#include "fuzz_input.hpp"

namespace gd = graindem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const gd::fuzz::input_file in(data, size, ".dump");
  try {
    const std::vector<gd::io::dump_frame> frames = gd::io::read_dump(in.path());
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const gd::io::dump_frame& f = frames[k];
      try {
        (void)gd::io::to_particles(f);
      } catch (const gd::error&) {
      }
      try {
        const gd::particles p = gd::io::to_particles(f, {.density = 2500.0, .radius = 5e-4});
        // a frame of atoms followed by a frame of its contacts
        if (k + 1 < frames.size() && frames[k + 1].local) {
          gd::analyze::particle_measures pm;
          pm.resize(p.size());
          gd::analyze::add_listed_overlaps(pm, p, f.timestep, frames[k + 1]);
        }
      } catch (const gd::error&) {
      }
    }
  } catch (const gd::error&) {
  }
  return 0;
}
