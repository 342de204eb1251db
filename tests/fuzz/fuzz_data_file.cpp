// Fuzz target: the LAMMPS/LIGGGHTS data-file reader (atom_style granular).
//
// Any graindem::error is a correct refusal; anything else is a defect.
#include <graindem/graindem.hpp>

#include "fuzz_input.hpp"

namespace gd = graindem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const gd::fuzz::input_file in(data, size, ".data");
  try {
    (void)gd::io::read_data_file(in.path());
  } catch (const gd::error&) {
  }
  return 0;
}
