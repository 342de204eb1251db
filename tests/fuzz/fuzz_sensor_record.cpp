// Fuzz target: the sensor record reader (analyze/sensor_record.hpp) as
// analyze and the Python tools' users feed it: whole, and with a run's
// incomplete last sample dropped (keep_complete), then every sample's
// fields read back.
//
// Any graindem::error is a correct refusal; anything else is a defect.
#include <graindem/graindem.hpp>
#include <graindem/analyze/sensor_record.hpp>

#include "fuzz_input.hpp"

namespace gd = graindem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const gd::fuzz::input_file in(data, size, ".gdsn");
  for (const bool keep_complete : {false, true}) {
    try {
      std::size_t dropped = 0;
      const gd::analyze::sensor_record r = gd::analyze::sensor_record::read(in.path(), keep_complete, &dropped);
      // every value the analyses read: the grid's quantities, the columns' heights
      double sum = 0;
      for (std::size_t k = 0; k < r.samples(); ++k) {
        sum += r.times()[k];
        for (std::size_t q = 0; q < r.quantity_names().size(); ++q)
          for (std::size_t b = 0; b < r.bins(); ++b) sum += r.value(k, q, b);
        for (std::size_t c = 0; c < r.columns(); ++c) sum += r.height(k, c) + r.tracked_height(k, c);
      }
      (void)sum;
    } catch (const gd::error&) {
    }
  }
  return 0;
}
