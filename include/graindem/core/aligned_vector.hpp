#pragma once
// Storage for structure-of-arrays fields: 64-byte aligned (one cache line, the
// widest AVX-512 register), so a vector load at any multiple of the SIMD width
// is an aligned load.
#include <cstddef>
#include <new>
#include <vector>

namespace graindem {

inline constexpr std::size_t storage_alignment = 64;

template <class T>
struct aligned_allocator {
  using value_type = T;
  aligned_allocator() noexcept = default;
  template <class U> aligned_allocator(const aligned_allocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{storage_alignment}));
  }
  void deallocate(T* p, std::size_t) noexcept {
    ::operator delete(p, std::align_val_t{storage_alignment});
  }
  template <class U> bool operator==(const aligned_allocator<U>&) const noexcept { return true; }
};

template <class T> using aligned_vector = std::vector<T, aligned_allocator<T>>;

}  // namespace graindem
