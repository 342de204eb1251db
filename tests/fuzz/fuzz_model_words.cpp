// Fuzz target: LAMMPS' granular model words (`pair_coeff * * ...`, `fix ID
// group wall/gran granular ...`) read by graindem::lammps::parse_granular,
// then the material table they make, for the pair style and the wall.
//
// Any graindem::error is a correct refusal; anything else is a defect.
#include <string>
#include <string_view>
#include <vector>

#include <graindem/graindem.hpp>
#include <graindem/contact/lammps/model_string.hpp>

namespace gd = graindem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // the first byte: pair style or wall; the rest: the words
  if (size == 0) return 0;
  const bool wall = data[0] & 1;
  const std::string_view words(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    std::vector<std::string> rest;
    const gd::lammps::granular_model m = gd::lammps::parse_granular(words, wall, &rest);
    (void)gd::lammps::granular_materials(m, 1 + int(data[0] >> 6), wall ? &m : nullptr);
  } catch (const gd::error&) {
  }
  return 0;
}
