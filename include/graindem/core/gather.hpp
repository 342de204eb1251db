#pragma once
// Gather and scatter of doubles through 64-bit lane indices, element by
// element: on the cores measured (AMD Zen 4) this is faster than the AVX-512
// gather and scatter instructions, which are microcoded there.
#include <array>
#include <cstdint>

#include <graindem/core/aligned_vector.hpp>

namespace graindem::detail {

template <class B, class I>
B gather(const double* base, const I& index) {
  alignas(storage_alignment) std::array<std::int64_t, B::size> k;
  alignas(storage_alignment) std::array<double, B::size> v;
  index.store_aligned(k.data());
  for (std::size_t l = 0; l < B::size; ++l) v[l] = base[k[l]];
  return B::load_aligned(v.data());
}

template <class B, class I>
void scatter(const B& value, double* base, const I& index) {
  alignas(storage_alignment) std::array<std::int64_t, B::size> k;
  alignas(storage_alignment) std::array<double, B::size> v;
  index.store_aligned(k.data());
  value.store_aligned(v.data());
  for (std::size_t l = 0; l < B::size; ++l) base[k[l]] = v[l];
}

// Gathers several fields at the same indices, read straight from an index
// array: each index is loaded once for all the fields.
template <class B, std::size_t N>
std::array<B, N> gather_fields(const std::array<const double*, N>& base, const std::int64_t* index) {
  alignas(storage_alignment) std::array<std::array<double, B::size>, N> v;
  for (std::size_t l = 0; l < B::size; ++l) {
    const std::int64_t k = index[l];
    for (std::size_t f = 0; f < N; ++f) v[f][l] = base[f][k];
  }
  std::array<B, N> out;
  for (std::size_t f = 0; f < N; ++f) out[f] = B::load_aligned(v[f].data());
  return out;
}

// The batch 0, 1, ..., W - 1: an index batch equals first + lane_offsets()
// when its lanes are consecutive.
template <class I>
I lane_offsets() {
  alignas(storage_alignment) std::array<typename I::value_type, I::size> v;
  for (std::size_t l = 0; l < I::size; ++l) v[l] = typename I::value_type(l);
  return I::load_aligned(v.data());
}

}  // namespace graindem::detail
