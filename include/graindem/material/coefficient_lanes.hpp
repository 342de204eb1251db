#pragma once
// The mixed coefficients of a SIMD batch of contacts: the same for every lane
// when the bed has one type pair, or one pair of types per lane otherwise.
// The force loops for particle pairs and for walls both need this.
#include <array>
#include <cstddef>

#include <graindem/core/aligned_vector.hpp>
#include <graindem/material/material_table.hpp>

namespace graindem::detail {

template <class B>
pair_coefficients<B> broadcast_coefficients(const pair_coefficients<>& k) {
  return {B(k.youngs_effective), B(k.shear_effective), B(k.beta), B(k.friction),
          B(k.rolling_friction), B(k.rolling_damping), B(k.cohesion_energy_density)};
}

// coefficients_of(l) gives the scalar coefficients of lane l.
template <class B, class PerLane>
pair_coefficients<B> gather_coefficients(PerLane&& coefficients_of) {
  constexpr std::size_t W = B::size;
  alignas(storage_alignment) std::array<std::array<double, W>, 7> v;
  for (std::size_t l = 0; l < W; ++l) {
    const pair_coefficients<>& k = coefficients_of(l);
    v[0][l] = k.youngs_effective;
    v[1][l] = k.shear_effective;
    v[2][l] = k.beta;
    v[3][l] = k.friction;
    v[4][l] = k.rolling_friction;
    v[5][l] = k.rolling_damping;
    v[6][l] = k.cohesion_energy_density;
  }
  return {B::load_aligned(v[0].data()), B::load_aligned(v[1].data()), B::load_aligned(v[2].data()),
          B::load_aligned(v[3].data()), B::load_aligned(v[4].data()), B::load_aligned(v[5].data()),
          B::load_aligned(v[6].data())};
}

}  // namespace graindem::detail
