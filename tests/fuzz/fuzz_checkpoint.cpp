// Fuzz target: the checkpoint reader and every load_state behind it, with
// the channel composition the programs use. The first byte chooses how the
// rest is used: even, as the whole file; odd, as the content behind a valid
// header (magic, version, byte order, size and checksum), so mutations reach
// the section parser and the state loaders instead of stopping at the
// checksum. A state that loads is run for two steps.
//
// Any graindem::error is a correct refusal; anything else (another
// exception, a crash, a sanitizer report) is a defect.
#include <cstring>
#include <vector>

#include <graindem/graindem.hpp>

#include "fuzz_input.hpp"

namespace gd = graindem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::uint8_t> file;
  if (data[0] % 2 == 0) {
    file.assign(data + 1, data + size);
  } else {
    const std::uint8_t* payload = data + 1;
    const std::size_t n = size - 1;
    file.resize(32 + n);
    std::memcpy(file.data(), gd::io::checkpoint_magic, 8);
    const std::uint32_t version = gd::io::checkpoint_version, order = gd::io::checkpoint_byte_order;
    const std::uint64_t length = n, sum = gd::io::fnv1a64(payload, n);
    std::memcpy(file.data() + 8, &version, 4);
    std::memcpy(file.data() + 12, &order, 4);
    std::memcpy(file.data() + 16, &length, 8);
    std::memcpy(file.data() + 24, &sum, 8);
    if (n > 0) std::memcpy(file.data() + 32, payload, n);
  }
  const gd::fuzz::input_file in(file.data(), file.size(), ".gdck");
  try {
    auto sim = gd::channel::make(gd::particles{}, {.length = 0.05}, gd::paper::materials());
    gd::io::load_checkpoint(in.path(), sim);
    if (sim.state().size() <= 64) sim.run(2);
  } catch (const gd::error&) {
  }
  return 0;
}
