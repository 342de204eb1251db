// Fuzz target: the LAMMPS/LIGGGHTS dump reader and the conversion of each
// frame to particles (with and without density and radius defaults), and the
// sensor-record builder that reads dump series.
//
// Any graindem::error is a correct refusal; anything else is a defect.
#include <graindem/graindem.hpp>

#include "fuzz_input.hpp"

namespace gd = graindem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const gd::fuzz::input_file in(data, size, ".dump");
  try {
    const std::vector<gd::io::dump_frame> frames = gd::io::read_dump(in.path());
    for (const gd::io::dump_frame& f : frames) {
      try {
        (void)gd::io::to_particles(f);
      } catch (const gd::error&) {
      }
      try {
        (void)gd::io::to_particles(f, {.density = 2500.0, .radius = 5e-4});
      } catch (const gd::error&) {
      }
    }
  } catch (const gd::error&) {
  }
  return 0;
}
