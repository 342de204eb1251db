#pragma once
// A seeded random stream whose sequence is the same on every platform and
// compiler (std::uniform_real_distribution is not), so a run is reproduced
// from its seed alone. xoshiro256** (Blackman & Vigna), seeded by splitmix64.
// Each object is an independent stream; there is no global state.
#include <array>
#include <cmath>
#include <cstdint>

#include <graindem/core/error.hpp>

namespace graindem {

class random_stream {
 public:
  explicit random_stream(std::uint64_t seed) {
    for (auto& s : s_) {
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      s = z ^ (z >> 31);
    }
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // The generator state, for checkpoints.
  std::array<std::uint64_t, 4> state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  void set_state(const std::array<std::uint64_t, 4>& s) {
    if ((s[0] | s[1] | s[2] | s[3]) == 0)
      throw configuration_error(message("random stream state of all zeros is invalid for xoshiro256**"));
    for (int k = 0; k < 4; ++k) s_[k] = s[std::size_t(k)];
  }

  // Standard normal deviate (Box-Muller from two uniforms; it uses the C
  // library's log and cos, so it is reproducible on one platform, not
  // guaranteed across C libraries).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace graindem
