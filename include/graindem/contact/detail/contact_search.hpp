#pragma once
// The search of the vectorised pair loop (contact/pair_forces_simd.hpp):
// which listed pairs of a thread's rows overlap, found without a branch on
// the row lengths, and the facts about the bed that choose its variant.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <graindem/contact/detail/pair_scratch.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::detail {

// True if every particle has the same radius and the same mass, so the loop
// may broadcast them instead of gathering.
inline bool uniform_radius_and_mass(const particles& p) {
  const std::size_t n = p.size();
  if (n == 0) return true;
  const double* r = p[field::radius];
  const double* m = p[field::mass];
  const double r0 = r[0], m0 = m[0];
  bool same = true;
  for (std::size_t i = 0; i < n; ++i) same &= (r[i] == r0) & (m[i] == m0);
  return same;
}

inline bool any_driven(const particles& p) {
  const motion* mo = p.motion_of();
  bool any = false;
  for (std::size_t i = 0; i < p.size(); ++i) any |= mo[i] == motion::driven;
  return any;
}

// Which listed pairs a search tests, and whether it measures the near pairs.
enum class search_scope {
  every_pair,         // all listed pairs of the rows
  every_pair_and_near,  // all of them, and the near pairs into `near`
  near_pairs          // only `near`, as last measured
};

// Entries a search takes at a time before their contacts are evaluated:
// the block's contacts (56 bytes each) stay in the core's cache.
inline constexpr std::uint32_t search_block = 2048;

// The list entries a search of rows [r0, r1) goes through, in order:
// every entry of the rows, or (near_pairs) the near pairs as last measured.
inline std::uint32_t search_length(search_scope scope, std::size_t r0, std::size_t r1, const verlet_list& list,
                                   const std::vector<std::uint32_t>& near) {
  if (r1 <= r0) return 0;
  return scope == search_scope::near_pairs ? std::uint32_t(near.size()) : list.begin(r1) - list.begin(r0);
}

// The overlapping pairs (within `reach` of touching) among the entries
// [q0, q1) of the search of rows from r0 (see search_length), in entry
// order, into `found` from its start; returns how many. `found` keeps
// `lanes` entries past the last contact for the padded last batch; a pair
// without a history slot keeps pair_history::no_slot. With reset_history,
// a pair found apart loses its history (a pair left out of the near pairs
// was found apart when they were measured). When measuring, the near pairs
// go on from near[n] (n counts them). The loop runs over list entries, not
// rows, so it has no branch on the row lengths; and it is a function of
// its own, so the compiler has every register for it. Every pair of a
// particle flagged in `fast` is a near pair (pair_scratch::near_fast).
//
// The caller takes the entries a block at a time and evaluates each
// block's contacts at once, while they are in cache: at the paper's scale
// a thread finds half a million contacts a step, 28 MB of them, which
// written whole and read back would stream through memory twice.
template <bool reset_history, std::size_t lanes, bool uniform, search_scope scope>
[[gnu::noinline]] std::size_t find_contacts(std::size_t r0, std::uint32_t q0, std::uint32_t q1, const verlet_list& list,
                                            const double* __restrict x, const double* __restrict y,
                                            const double* __restrict z, const double* __restrict rad,
                                            const double* __restrict shift, double near_skin, double reach,
                                            std::vector<std::uint32_t>& near, std::size_t& n,
                                            found_contacts& found,
                                            std::uint32_t* __restrict slots,
                                            const std::uint8_t* __restrict fast) {
  if (q1 <= q0) return 0;
  constexpr bool measure = scope == search_scope::every_pair_and_near;
  // uniform: every radius is rad[0], so the contact distance is one number
  // (reach: how far beyond touching the law may act, 0 for most)
  const double contact_sq = uniform ? (reach > 0 ? (2 * rad[0] + reach) * (2 * rad[0] + reach) : 4 * rad[0] * rad[0])
                                    : 0.0;
  const double near_sq =
      uniform ? (2 * rad[0] + reach + near_skin) * (2 * rad[0] + reach + near_skin) : 0.0;
  const std::uint32_t* __restrict owner = list.owners();
  const std::uint32_t* __restrict partner = list.partners();
  const std::uint8_t* __restrict image = list.images();
  const std::uint32_t first = list.begin(r0);
  const std::uint32_t* __restrict selected = near.data();
  std::size_t m = 0;
  found.reserve(q1 - q0, lanes);
  // (the near pairs grow block by block too, so they stay near their number)
  if constexpr (measure)
    if (near.size() < n + (q1 - q0)) near.resize(n + (q1 - q0));
  std::uint32_t* __restrict near_out = near.data();
  std::int64_t* __restrict fe = found.entry.data();
  std::int64_t* __restrict fs = found.slot.data();
  std::int64_t* __restrict fi = found.i.data();
  std::int64_t* __restrict fj = found.j.data();
  double* __restrict fx = found.dx.data();
  double* __restrict fy = found.dy.data();
  double* __restrict fz = found.dz.data();
  for (std::uint32_t q = q0; q < q1; ++q) {
    const std::uint32_t k = scope == search_scope::near_pairs ? selected[q] : first + q;
    const std::uint32_t i = owner[k], j = partner[k];
    const std::uint8_t code = image[k];
    const double* sh = shift + 4 * code;
    const double dx = x[i] - (x[j] + sh[0]), dy = y[i] - (y[j] + sh[1]), dz = z[i] - (z[j] + sh[2]);
    double reach_sq = contact_sq, near_reach_sq = near_sq;
    if constexpr (!uniform) {
      const double radsum = rad[i] + rad[j] + reach;
      reach_sq = radsum * radsum;
      near_reach_sq = (radsum + near_skin) * (radsum + near_skin);
    }
    const double d2 = dx * dx + dy * dy + dz * dz;
    const bool hit = d2 < reach_sq;
    // written whether or not it is a contact, so the loop has no branch
    const std::uint32_t slot = slots[k];
    fe[m] = k;
    fs[m] = slot;
    fi[m] = i;
    fj[m] = j;
    fx[m] = dx;
    fy[m] = dy;
    fz[m] = dz;
    m += hit;
    if constexpr (measure) {
      near_out[n] = k;
      n += (d2 < near_reach_sq) | (fast[i] != 0) | (fast[j] != 0);
    }
    // a pair found apart loses its record (its slot is not reused before the rebuild)
    if constexpr (reset_history) slots[k] = hit ? slot : pair_history::no_slot;
  }
  return m;
}

}  // namespace graindem::detail
