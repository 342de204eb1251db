#pragma once
// The evaluation of the vectorised pair loop (contact/pair_forces_simd.hpp):
// the contacts a search found, W at a time with the same slot code as the
// reference loop, summed per particle in one order whatever the thread
// count.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include <xsimd/xsimd.hpp>

#include <graindem/contact/contact_builder.hpp>
#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/detail/pair_scratch.hpp>
#include <graindem/contact/law_coefficients.hpp>
#include <graindem/contact/kinematics.hpp>
#include <graindem/core/gather.hpp>
#include <graindem/core/lanes.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::detail {

// The index batch and the history rule every stage of the loop works with.
template <class Law, class B>
struct loop_shape {
  using index = xsimd::batch<std::int64_t, typename B::arch_type>;
  static constexpr bool reset_history = std::is_same_v<typename Law::lifetime, reset_on_separation>;
};

// What the evaluation of contacts reads and writes, as raw pointers.
template <class Law, class B>
struct pair_loop_view {
  const double *vx, *vy, *vz, *wx, *wy, *wz, *rad, *mass;
  const int* type;
  const motion* mo;
  double* const* hist;
  const law_coefficients<Law>* coefficients;
  typename Law::template coefficients<B> broadcast;  // the coefficients when there is one type
  bool one_type, uniform, driven;
  double dt;
  bool update_history;
};

// Evaluates contacts [0, m) of `found` (rows of [r0, ...)), W at a time,
// updating the history, and adds each to its particles' sums in `acc` (six
// per particle, zero for every row not yet reached): to the own row's and,
// for a partner in [r0, ...), to the partner's; a partner before r0 goes to
// `deferred`. With `uniform`, every radius and mass is rad[0] and mass[0],
// so what depends on them alone is computed once. A function of its own, so
// the compiler has every register for this loop.
template <bool uniform, contact_law_type Law, class B>
[[gnu::noinline]] void evaluate_contacts(const pair_loop_view<Law, B>& v, const Law& law,
                                         const found_contacts& found, std::size_t m,
                                         std::size_t r0, double* __restrict acc,
                                         std::vector<deferred_contact>& deferred,
                                         fresh_contacts& fresh) {
  using shape = loop_shape<Law, B>;
  using I = typename shape::index;
  constexpr std::size_t W = B::size, H = Law::history_size;
  const I offsets = lane_offsets<I>();
  constexpr std::size_t prefetch_distance = 8 * W;
  const B r_all(uniform ? v.rad[0] : 0.0), m_all(uniform ? v.mass[0] : 0.0);
  const B meff_all = m_all * m_all / (m_all + m_all);
  // Contacts go a block at a time: first every batch of the block is
  // evaluated, then the block is summed lane by lane. Two short loops, so
  // the evaluation of one batch overlaps the next instead of waiting on the
  // sums.
  constexpr std::size_t R = 9, block = 8 * W;
  alignas(storage_alignment) std::array<std::array<double, block>, R> out;
  for (std::size_t b0 = 0; b0 < m; b0 += block) {
    const std::size_t b1 = std::min(m, b0 + block);
    for (std::size_t c0 = b0; c0 < b1; c0 += W) {
      const I slot = I::load_aligned(found.slot.data() + c0), ii = I::load_aligned(found.i.data() + c0),
              jj = I::load_aligned(found.j.data() + c0);
      auto gi = [&](const double* a) { return gather<B>(a, ii); };
      auto gj = [&](const double* a) { return gather<B>(a, jj); };
      const vec3<B> delta{B::load_aligned(found.dx.data() + c0), B::load_aligned(found.dy.data() + c0),
                          B::load_aligned(found.dz.data() + c0)};
      const B rsq = delta.x * delta.x + delta.y * delta.y + delta.z * delta.z;
      B ri = r_all, rj = r_all, mi = m_all, mj = m_all;
      if constexpr (!uniform) {
        ri = gi(v.rad);
        rj = gj(v.rad);
        mi = gi(v.mass);
        mj = gj(v.mass);
      }
      const B r = lanes::sqrt(rsq);
      B meff = uniform ? meff_all : mi * mj / (mi + mj);
      if (v.driven) {
        alignas(storage_alignment) std::array<double, W> di{}, dj{};
        for (std::size_t l = 0; l < W; ++l) {
          di[l] = v.mo[found.i[c0 + l]] == motion::driven ? 1.0 : 0.0;
          dj[l] = v.mo[found.j[c0 + l]] == motion::driven ? 1.0 : 0.0;
        }
        meff = lanes::select(B::load_aligned(dj.data()) != B(0.0), mi,
                             lanes::select(B::load_aligned(di.data()) != B(0.0), mj, meff));
      }
      const std::array<const double*, 6> motion_fields{v.vx, v.vy, v.vz, v.wx, v.wy, v.wz};
      const std::array<B, 6> ui = gather_fields<B>(motion_fields, found.i.data() + c0);
      const std::array<B, 6> uj = gather_fields<B>(motion_fields, found.j.data() + c0);
      contact<B, particle_pair> c;
      build_contact(c, delta, r, (ri + rj) - r, ri, rj, mi, mj, meff, ui, uj, v.dt, v.update_history);
      std::array<B, H == 0 ? 1 : H> h{};
      // A contact new since the rebuild has no slot yet: it starts from zero
      // history, reads and writes the spare slot, and its history is kept in
      // `fresh` until it gets one.
      const auto is_fresh = slot == I(std::int64_t(pair_history::no_slot));
      const bool any_fresh = xsimd::any(is_fresh);
      const I e = any_fresh ? xsimd::select(is_fresh, I(0), slot) : slot;
      // Slots are handed out in entry order at a rebuild, so a batch's records
      // are mostly side by side: then one load, not W.
      const bool side_by_side = !any_fresh && xsimd::all(e == I(found.slot[c0]) + offsets);
      // the records of a batch some way ahead, which the hardware does not
      // see coming among the other streams of this loop
      if (c0 + prefetch_distance < m)
        for (std::size_t q = 0; q < H; ++q) __builtin_prefetch(v.hist[q] + found.slot[c0 + prefetch_distance], 1);
      for (std::size_t q = 0; q < H; ++q)
        h[q] = side_by_side ? B::load_unaligned(v.hist[q] + found.slot[c0]) : gather<B>(v.hist[q], e);
      if (any_fresh && H > 0) {
        alignas(storage_alignment) std::array<double, W> keep;
        for (std::size_t l = 0; l < W; ++l)
          keep[l] = found.slot[c0 + l] == std::int64_t(pair_history::no_slot) ? 0.0 : 1.0;
        const B kept = B::load_aligned(keep.data());
        for (std::size_t q = 0; q < H; ++q) h[q] = xsimd::select(kept != B(0.0), h[q], B(0.0));
      }
      if (v.one_type) {
        law.apply(c, v.broadcast, h.data());
      } else {
        const auto kb = gather_coefficients<Law, B>([&](std::size_t l) -> const auto& {
          return (*v.coefficients)(v.type[found.i[c0 + l]], v.type[found.j[c0 + l]]);
        });
        law.apply(c, kb, h.data());
      }
      for (std::size_t q = 0; q < H; ++q) {
        if (side_by_side)
          h[q].store_unaligned(v.hist[q] + found.slot[c0]);
        else
          scatter(h[q], v.hist[q], e);
      }
      if (any_fresh) {
        alignas(storage_alignment) std::array<std::array<double, W>, H == 0 ? 1 : H> kept;
        for (std::size_t q = 0; q < H; ++q) h[q].store_aligned(kept[q].data());
        // the padding lanes past m are copies of contact m - 1, not contacts
        const std::size_t real = std::min(W, m - c0);
        for (std::size_t l = 0; l < real; ++l) {
          if (found.slot[c0 + l] != std::int64_t(pair_history::no_slot)) continue;
          fresh.entry.push_back(std::uint32_t(found.entry[c0 + l]));
          for (std::size_t q = 0; q < H; ++q) fresh.values.push_back(kept[q][l]);
        }
      }
      const B* values[R] = {&c.force_i.x, &c.force_i.y, &c.force_i.z, &c.torque_i.x, &c.torque_i.y,
                            &c.torque_i.z, &c.torque_j.x, &c.torque_j.y, &c.torque_j.z};
      for (std::size_t q = 0; q < R; ++q) values[q]->store_aligned(out[q].data() + (c0 - b0));
    }
    // contact by contact, in contact order (the lanes past m are padding)
    for (std::size_t c = b0; c < b1; ++c) {
      const std::size_t l = c - b0;
      const std::size_t i = std::size_t(found.i[c]), j = std::size_t(found.j[c]);
      // the own row's sums: no contact in which i is the partner has been
      // reached yet, so they start from zero
      double* own = acc + 6 * i;
      for (std::size_t a = 0; a < 6; ++a) own[a] += out[a][l];
      if (j >= r0) {
        double* s = acc + 6 * j;
        s[0] -= out[0][l];
        s[1] -= out[1][l];
        s[2] -= out[2][l];
        s[3] += out[6][l];
        s[4] += out[7][l];
        s[5] += out[8][l];
      } else {
        deferred.push_back({j, {out[0][l], out[1][l], out[2][l]}, {out[6][l], out[7][l], out[8][l]}});
      }
    }
  }
}

// Completes the sums of particles [r0, r1), the rows of thread t, with the
// contacts later threads deferred to them (in thread order, which is row
// order), and sets their force and torque from the sums, leaving `acc` zero.
[[gnu::noinline]] inline void finish_sums(std::size_t r0, std::size_t r1, int t, const pair_scratch& work,
                                          int threads, double* __restrict acc, double* const* f) {
  for (int q = t + 1; q < threads; ++q)
    for (const deferred_contact& d : work.deferred(q)) {
      if (d.partner < r0 || d.partner >= r1) continue;
      double* s = acc + 6 * d.partner;
      s[0] -= d.force[0];
      s[1] -= d.force[1];
      s[2] -= d.force[2];
      s[3] += d.torque_j[0];
      s[4] += d.torque_j[1];
      s[5] += d.torque_j[2];
    }
  // the force and torque are set, so they need no clearing beforehand
  double* __restrict f0 = f[0];
  double* __restrict f1 = f[1];
  double* __restrict f2 = f[2];
  double* __restrict f3 = f[3];
  double* __restrict f4 = f[4];
  double* __restrict f5 = f[5];
  for (std::size_t i = r0; i < r1; ++i) {
    double* s = acc + 6 * i;
    f0[i] = s[0];
    f1[i] = s[1];
    f2[i] = s[2];
    f3[i] = s[3];
    f4[i] = s[4];
    f5[i] = s[5];
    for (std::size_t a = 0; a < 6; ++a) s[a] = 0.0;
  }
}

}  // namespace graindem::detail
