#pragma once
// Contact history in a form independent of any list or process: one record
// per pair, (lower id, higher id, the values as seen from the lower id), ids
// stored bit for bit as doubles so records travel in double buffers (MPI
// messages, gathered checkpoints).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include <graindem/neighbor/pair_history.hpp>

namespace graindem {

// The records of saved history with H components, appended to `out`.
inline void append_canonical_records(const pair_history::saved& s, std::size_t H, std::vector<double>& out) {
  for (std::size_t r = 0; r + 1 < s.offset.size(); ++r)
    for (std::uint32_t e = s.offset[r]; e < s.offset[r + 1]; ++e) {
      const std::int64_t i = s.ids[r], j = s.partner[e];
      const double sign = i < j ? 1.0 : -1.0;
      out.push_back(std::bit_cast<double>(std::min(i, j)));
      out.push_back(std::bit_cast<double>(std::max(i, j)));
      for (std::size_t q = 0; q < H; ++q) out.push_back(sign * s.values[e * H + q]);
    }
}

// Saved history (rows by the lower id) of the records in `first` and then
// `then`; a pair given more than once keeps its first record.
inline pair_history::saved saved_from_records(std::span<const double> first, std::span<const double> then,
                                              std::size_t H) {
  const std::size_t width = 2 + H;
  auto record = [&](std::size_t k) {
    const std::size_t nf = first.size() / width;
    return k < nf ? first.data() + k * width : then.data() + (k - nf) * width;
  };
  auto key = [&](std::size_t k) {
    const double* r = record(k);
    return std::pair{std::bit_cast<std::int64_t>(r[0]), std::bit_cast<std::int64_t>(r[1])};
  };
  std::vector<std::size_t> order((first.size() + then.size()) / width);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  pair_history::saved s;
  for (std::size_t q = 0; q < order.size(); ++q) {
    if (q > 0 && key(order[q]) == key(order[q - 1])) continue;
    const auto [a, b] = key(order[q]);
    if (s.ids.empty() || s.ids.back() != a) {
      s.ids.push_back(a);
      s.offset.push_back(std::uint32_t(s.partner.size()));
    }
    s.partner.push_back(b);
    const double* v = record(order[q]) + 2;
    s.values.insert(s.values.end(), v, v + H);
  }
  s.offset.push_back(std::uint32_t(s.partner.size()));
  return s;
}

}  // namespace graindem
