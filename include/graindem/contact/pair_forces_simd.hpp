#pragma once
// The particle-pair force loop, vectorised with xsimd and threaded with
// OpenMP, over the same half Verlet list and history as the scalar reference.
//
// Every listed pair is stored in the row of its higher-index particle (see
// verlet_list), so a particle's partners all have lower indices. Each thread
// takes a contiguous range of rows and, row by row: picks out the
// overlapping pairs, evaluates them W at a time (W the SIMD width) with the
// same slot code as the reference loop, and adds each contact to its two
// particles at once. A particle's own row is complete before any row that
// has it as partner, so its sum is formed in one order: its own row's
// contacts, then those in which it is the partner, in row order. A partner
// in an earlier thread's range gets the contact after all threads are done,
// in thread order, which is again row order.
//
// The order is the same whatever the thread count, so results are
// bit-identical for any number of threads. Against the reference loop only
// the order of summation differs: the two agree to round-off.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

#include <xsimd/xsimd.hpp>

#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/kinematics.hpp>
#include <graindem/contact/pair_forces.hpp>
#include <graindem/core/gather.hpp>
#include <graindem/core/lanes.hpp>
#include <graindem/material/coefficient_lanes.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>

namespace graindem {

// Scratch space of the vectorised loop, kept between calls so it is not
// reallocated every step. Its buffers only grow.
class pair_workspace {
 public:
  // One thread's contacts, structure of arrays: list entry, history slot and
  // the two particles, as 64-bit lane indices so a batch of them loads
  // straight into index registers, and the separation x_i - x_j (partner image included)
  // as the search computed it, so the evaluation need not gather positions
  // again. Each array has at least `lanes` entries past the last contact,
  // so the last batch can be padded.
  struct found_contacts {
    aligned_vector<std::int64_t> entry, slot, i, j;
    aligned_vector<double> dx, dy, dz;
    std::size_t count = 0;
    void reserve(std::size_t contacts, std::size_t lanes) {
      const std::size_t n = contacts + lanes;
      if (entry.size() >= n) return;
      for (auto* v : {&entry, &slot, &i, &j}) v->resize(n);
      for (auto* v : {&dx, &dy, &dz}) v->resize(n);
    }
  };

  // What a contact gives a partner owned by an earlier thread, added once
  // every thread is done: the force on it is -force, its torque torque_j.
  struct deferred_contact {
    std::size_t partner;
    double force[3];
    double torque_j[3];
  };

  found_contacts& found(int t) { return found_[std::size_t(t)]; }
  const found_contacts& found(int t) const { return found_[std::size_t(t)]; }
  std::vector<deferred_contact>& deferred(int t) { return deferred_[std::size_t(t)]; }
  const std::vector<deferred_contact>& deferred(int t) const { return deferred_[std::size_t(t)]; }

  aligned_vector<double> sums;              // six per particle: force and torque being summed
  // Wall time of thread 0 in the phases (search, evaluation with the sums
  // of its own rows, the contacts deferred to it and the copy into the
  // particles, the caller's tail), accumulated over calls when `profile` is set.
  bool profile = false;
  std::array<double, 4> phase_seconds{};
  // One thread's contacts that touched for the first time since the
  // rebuild: their list entries and, `components` per contact, the history
  // the evaluation left them. They get slots after every thread is done, in
  // thread order, so in entry order whatever the thread count; the
  // evaluation need not wait for the other threads' counts.
  struct fresh_contacts {
    std::vector<std::uint32_t> entry;
    std::vector<double> values;
    void clear() {
      entry.clear();
      values.clear();
    }
  };
  fresh_contacts& fresh(int t) { return fresh_[std::size_t(t)]; }
  const fresh_contacts& fresh(int t) const { return fresh_[std::size_t(t)]; }

  // The near pairs: listed pairs within `near_skin` of touching when they
  // were last measured, each thread's in entry order. Between two
  // measurements only these are tested. A pair left out was at least
  // near_skin apart, and until some particle has moved near_skin / 2 since
  // the measurement it cannot touch, so the same contacts are found in the
  // same order: the forces do not depend on near_skin, only the time does.
  // near_skin = 0 tests every listed pair every step.
  double near_skin = 0.0;
  aligned_vector<double> near_at;              // positions at the measurement, 3 per row
  std::size_t near_passes = 0;                 // measurements so far
  std::vector<std::uint32_t>& near(int t) { return near_[std::size_t(t)].entry; }
  std::pair<std::size_t, std::size_t>& near_rows(int t) { return near_[std::size_t(t)].rows; }
  std::uint8_t& near_moved(int t) { return near_[std::size_t(t)].moved; }
  bool any_near_moved(int threads) const {
    for (int t = 0; t < threads; ++t)
      if (near_[std::size_t(t)].moved) return true;
    return false;
  }

  // Derived once per neighbour list (verlet_list::version): whether radius
  // and mass are uniform, and the estimated cost of the rows up to each row
  // (listed pairs to test, pairs with history to evaluate). A bed under
  // gravity has more contacts per particle at depth, so equal row counts
  // leave one thread waiting.
  std::uint64_t derived_for = ~std::uint64_t(0);
  bool uniform = false;
  std::vector<double> cost_before;  // rows + 1 entries
  // Where each thread's rows start: each thread gets its share of the
  // estimated cost. The shares follow the threads' measured speed (busy
  // seconds in the search and evaluation per unit of estimated cost), since
  // neither the estimate nor the cores of a shared machine are exact. Any
  // split gives the same results, so the shares change the time only.
  std::vector<std::size_t> row_start;
  std::vector<double> share;  // sums to 1
  std::vector<double> busy;   // per thread, since the shares were last set
  int calls_since_shares = 0;
  static constexpr int calls_per_share_update = 32;

  void prepare(std::size_t rows, int threads) {
    if (sums.size() < 6 * rows) sums.resize(6 * rows, 0.0);
    found_.resize(std::size_t(threads));
    deferred_.resize(std::size_t(threads));
    fresh_.resize(std::size_t(threads));
    near_.resize(std::size_t(threads));
  }

 private:
  struct near_pairs {
    std::vector<std::uint32_t> entry;
    std::pair<std::size_t, std::size_t> rows{0, 0};  // the thread's rows when measured
    std::uint8_t moved = 0;                         // this step: measure again
  };
  std::vector<near_pairs> near_;
  std::vector<found_contacts> found_;
  std::vector<std::vector<deferred_contact>> deferred_;
  std::vector<fresh_contacts> fresh_;
};

namespace detail {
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

// The estimated cost of rows [0, i) for every i: 1 per listed pair tested
// and 4 more per pair with history (nearly all of them touching) evaluated,
// as measured on the paper's bed.
inline void row_costs(const verlet_list& list, const std::uint32_t* slot, std::vector<double>& before) {
  const std::size_t rows = list.rows();
  before.assign(rows + 1, 0.0);
  for (std::size_t i = 0; i < rows; ++i) {
    double c = 0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) c += slot[k] != 0 ? 5.0 : 1.0;
    before[i + 1] = before[i] + c;
  }
}

// Where each thread's rows start (and, last, the row count): thread t gets
// share[t] of the estimated cost; starts at multiples of particles::pad, so
// the caller's per-row work can go a SIMD batch at a time.
inline void split_rows(const std::vector<double>& before, const std::vector<double>& share,
                       std::vector<std::size_t>& start) {
  const std::size_t rows = before.size() - 1, threads = share.size();
  start.assign(threads + 1, rows);
  start[0] = 0;
  double target = 0;
  std::size_t i = 0;
  for (std::size_t t = 1; t < threads; ++t) {
    target += share[t - 1] * before[rows];
    while (i < rows && before[i + 1] <= target) ++i;
    start[t] = std::max(start[t - 1], i / particles::pad * particles::pad);
  }
}

// Every few calls, moves each thread's share towards its measured speed
// (half way, so one noisy interval does not swing the split) and splits the
// rows again.
inline void update_shares(pair_workspace& work) {
  const std::size_t threads = work.share.size();
  if (threads < 2 || ++work.calls_since_shares < pair_workspace::calls_per_share_update) return;
  std::vector<double> speed(threads, 0.0);
  double total = 0;
  for (std::size_t t = 0; t < threads; ++t) {
    const double cost = work.cost_before[work.row_start[t + 1]] - work.cost_before[work.row_start[t]];
    if (!(work.busy[t] > 0) || !(cost > 0)) return;  // a thread without work: keep the split
    speed[t] = cost / work.busy[t];
    total += speed[t];
  }
  for (std::size_t t = 0; t < threads; ++t) work.share[t] = 0.5 * (work.share[t] + speed[t] / total);
  split_rows(work.cost_before, work.share, work.row_start);
  work.busy.assign(threads, 0.0);
  work.calls_since_shares = 0;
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

// The overlapping pairs of rows [r0, r1), in row order, into `found`, whose
// buffers keep `lanes` entries past the last contact for the padded last
// batch; a pair without a history slot keeps pair_history::no_slot. With
// reset_history, a pair found apart loses its history (a pair left out of
// the near pairs was found apart when they were measured). The loop runs
// over list entries, not rows, so it has no branch on the row lengths; and
// it is a function of its own, so the compiler has every register for it.
template <bool reset_history, std::size_t lanes, bool uniform, search_scope scope>
[[gnu::noinline]] std::size_t find_contacts(std::size_t r0, std::size_t r1, const verlet_list& list,
                                            const double* __restrict x, const double* __restrict y,
                                            const double* __restrict z, const double* __restrict rad,
                                            const double* __restrict shift, double near_skin,
                                            std::vector<std::uint32_t>& near,
                                            pair_workspace::found_contacts& found,
                                            std::uint32_t* __restrict slots) {
  if (r1 <= r0) return 0;
  constexpr bool measure = scope == search_scope::every_pair_and_near;
  // uniform: every radius is rad[0], so the contact distance is one number
  const double contact_sq = uniform ? 4 * rad[0] * rad[0] : 0.0;
  const double near_sq = uniform ? (2 * rad[0] + near_skin) * (2 * rad[0] + near_skin) : 0.0;
  const std::uint32_t* __restrict owner = list.owners();
  const std::uint32_t* __restrict partner = list.partners();
  const std::uint8_t* __restrict image = list.images();
  const std::uint32_t first = list.begin(r0);
  const std::uint32_t count =
      scope == search_scope::near_pairs ? std::uint32_t(near.size()) : list.begin(r1) - first;
  const std::uint32_t* __restrict selected = near.data();
  std::size_t m = 0, n = 0;
  // Entries are taken in blocks, and the buffers grown before each block to
  // hold it whole, so they stay near the number of contacts (a third of the
  // listed pairs) instead of the number of listed pairs.
  constexpr std::uint32_t block = 4096;
  for (std::uint32_t q0 = 0; q0 < count; q0 += block) {
    const std::uint32_t q1 = std::min(count, q0 + block);
    found.reserve(m + (q1 - q0) + (m + (q1 - q0)) / 4, lanes);
    // (the near pairs grow block by block too)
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
        const double radsum = rad[i] + rad[j];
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
        n += d2 < near_reach_sq;
      }
      // a pair found apart loses its record (its slot is not reused before the rebuild)
      if constexpr (reset_history) slots[k] = hit ? slot : pair_history::no_slot;
    }
  }
  if constexpr (measure) near.resize(n);
  return m;
}

// The index batch and the history rule every stage of the loop works with.
template <class Law, class B>
struct loop_shape {
  using index = xsimd::batch<std::int64_t, typename B::arch_type>;
  static constexpr bool reset_history = std::is_same_v<typename Law::lifetime, reset_on_separation>;
};

// What the evaluation of contacts reads and writes, as raw pointers.
template <class B>
struct pair_loop_view {
  const double *vx, *vy, *vz, *wx, *wy, *wz, *rad, *mass;
  const int* type;
  const motion* mo;
  double* const* hist;
  const material_table* materials;
  pair_coefficients<B> broadcast;  // the coefficients when there is one type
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
[[gnu::noinline]] void evaluate_contacts(const pair_loop_view<B>& v, const Law& law,
                                         const pair_workspace::found_contacts& found, std::size_t m,
                                         std::size_t r0, double* __restrict acc,
                                         std::vector<pair_workspace::deferred_contact>& deferred,
                                         pair_workspace::fresh_contacts& fresh) {
  using shape = detail::loop_shape<Law, B>;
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
      contact<B, particle_pair> c;
      c.dt = v.dt;
      c.update_history = v.update_history;
      c.delta = {B::load_aligned(found.dx.data() + c0), B::load_aligned(found.dy.data() + c0),
                 B::load_aligned(found.dz.data() + c0)};
      const B rsq = c.delta.x * c.delta.x + c.delta.y * c.delta.y + c.delta.z * c.delta.z;
      B ri = r_all, rj = r_all, mi = m_all, mj = m_all;
      if constexpr (!uniform) {
        ri = gi(v.rad);
        rj = gj(v.rad);
        mi = gi(v.mass);
        mj = gj(v.mass);
      }
      c.r = lanes::sqrt(rsq);
      c.rinv = B(1.0) / c.r;
      c.en = {c.delta.x * c.rinv, c.delta.y * c.rinv, c.delta.z * c.rinv};
      c.deltan = (ri + rj) - c.r;
      c.radi = ri;
      c.radj = rj;
      c.reff = ri * rj / (ri + rj);
      c.mi = mi;
      c.mj = mj;
      const B meff = uniform ? meff_all : mi * mj / (mi + mj);
      if (v.driven) {
        alignas(storage_alignment) std::array<double, W> di{}, dj{};
        for (std::size_t l = 0; l < W; ++l) {
          di[l] = v.mo[found.i[c0 + l]] == motion::driven ? 1.0 : 0.0;
          dj[l] = v.mo[found.j[c0 + l]] == motion::driven ? 1.0 : 0.0;
        }
        c.meff = lanes::select(B::load_aligned(dj.data()) != B(0.0), mi,
                               lanes::select(B::load_aligned(di.data()) != B(0.0), mj, meff));
      } else {
        c.meff = meff;
      }
      const std::array<const double*, 6> motion_fields{v.vx, v.vy, v.vz, v.wx, v.wy, v.wz};
      const std::array<B, 6> ui = gather_fields<B>(motion_fields, found.i.data() + c0);
      const std::array<B, 6> uj = gather_fields<B>(motion_fields, found.j.data() + c0);
      c.omega_i = {ui[3], ui[4], ui[5]};
      c.omega_j = {uj[3], uj[4], uj[5]};
      contact_kinematics(c, vec3<B>{ui[0], ui[1], ui[2]}, vec3<B>{uj[0], uj[1], uj[2]});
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
        const pair_coefficients<B> kb = gather_coefficients<B>([&](std::size_t l) -> const pair_coefficients<>& {
          return v.materials->coefficients(v.type[found.i[c0 + l]], v.type[found.j[c0 + l]]);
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
[[gnu::noinline]] inline void finish_sums(std::size_t r0, std::size_t r1, int t, const pair_workspace& work,
                                          int threads, double* __restrict acc, double* const* f) {
  for (int q = t + 1; q < threads; ++q)
    for (const pair_workspace::deferred_contact& d : work.deferred(q)) {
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

}  // namespace detail

namespace detail {
struct no_tail {
  void operator()(std::size_t, std::size_t, int, int) const {}
};
}  // namespace detail

// Sets every particle's force and torque to the sum of its pair contacts
// (unlike compute_pair_forces, which adds to them).
//
// Each thread owns a contiguous range of rows (starting at a multiple of
// particles::pad) and, once their sums are set, calls tail(begin, end,
// thread, threads) for them, without waiting for the other threads: the
// caller's per-particle work on the finished forces (external forces, the
// second half kick) runs in the same pass. The ranges cover the list's rows;
// the last one ends at list.rows().
template <contact_law_type Law, class B = xsimd::batch<double>, class Tail = detail::no_tail>
pair_force_stats compute_pair_forces_simd(particles& p, const verlet_list& list, pair_history& history,
                                          const material_table& materials, const Law& law, const domain& d,
                                          double dt, bool update_history, pair_workspace& work, int threads = 1,
                                          Tail tail = {}) {
  using shape = detail::loop_shape<Law, B>;
  using I = typename shape::index;
  constexpr std::size_t W = B::size, H = Law::history_size;
  constexpr bool reset_history = shape::reset_history;
  static_assert(I::size == W, "[graindem] index and value batches must have the same width");
  const std::size_t rows = list.rows();
  const int nthreads = thread_count(threads);
  if (work.share.size() != std::size_t(nthreads)) {
    work.share.assign(std::size_t(nthreads), 1.0 / nthreads);
    work.busy.assign(std::size_t(nthreads), 0.0);
    work.calls_since_shares = 0;
    work.derived_for = ~std::uint64_t(0);
  }
  // (a new list, or new rows: the near pairs are measured again too)
  const bool new_list = work.derived_for != list.version() || work.row_start.empty() || work.row_start.back() != rows;
  if (new_list) {
    work.uniform = detail::uniform_radius_and_mass(p);
    detail::row_costs(list, history.slots(), work.cost_before);
    detail::split_rows(work.cost_before, work.share, work.row_start);
    work.derived_for = list.version();
  } else {
    detail::update_shares(work);
  }

  // the image shifts side by side, four doubles a code, so one cache line serves a lookup
  const image_shifts shifts(d);
  alignas(storage_alignment) std::array<double, 4 * 27> shift{};
  for (std::size_t c = 0; c < 27; ++c) {
    shift[4 * c] = shifts.shift[c].x;
    shift[4 * c + 1] = shifts.shift[c].y;
    shift[4 * c + 2] = shifts.shift[c].z;
  }
  std::array<double*, H == 0 ? 1 : H> hist{};
  detail::pair_loop_view<B> view{
      p[field::vx], p[field::vy], p[field::vz], p[field::wx], p[field::wy], p[field::wz], p[field::radius],
      p[field::mass], p.type(), p.motion_of(), hist.data(), &materials,
      detail::broadcast_coefficients<B>(materials.coefficients(1, 1)),
      materials.type_count() == 1,
      // Monodisperse beds (the paper's) broadcast radius and mass; beds
      // without driven particles skip the effective-mass selection.
      p.size() > 0 && work.uniform, detail::any_driven(p), dt, update_history};
  double* f[6] = {p[field::fx], p[field::fy], p[field::fz], p[field::tx], p[field::ty], p[field::tz]};
  work.prepare(rows, nthreads);
  for (std::size_t c = 0; c < H; ++c) hist[c] = history.slot_values(c);
  const bool near = work.near_skin > 0;
  if (near && work.near_at.size() < 3 * rows) work.near_at.resize(3 * rows);

  GRAINDEM_OMP(parallel num_threads(nthreads))
  {
    const auto [t, nt] = this_thread();
    // (a team smaller than asked for splits the rows evenly)
    const auto row_start = [&](int q) {
      if (nt == nthreads) return work.row_start[std::size_t(q)];
      return q >= nt ? rows : rows * std::size_t(q) / std::size_t(nt) / particles::pad * particles::pad;
    };
    const std::size_t r0 = row_start(t), r1 = row_start(t + 1);

    using clock = std::chrono::steady_clock;
    const bool timing = work.profile && t == 0;
    clock::time_point mark = timing ? clock::now() : clock::time_point{};
    auto lap = [&](std::size_t phase) {
      if (!timing) return;
      const clock::time_point now = clock::now();
      work.phase_seconds[phase] += std::chrono::duration<double>(now - mark).count();
      mark = now;
    };
    // ---- phase 1a: the overlapping pairs of this thread's rows, in row order ----
    pair_workspace::found_contacts& found = work.found(t);
    const double* x = p[field::x];
    const double* y = p[field::y];
    const double* z = p[field::z];
    // Measure the near pairs again when the list or the rows are new, or
    // once any particle has moved near_skin / 2 since they were measured.
    auto scope = detail::search_scope::every_pair;
    if (near) {
      const bool same_rows = !new_list && work.near_rows(t) == std::pair{r0, r1};
      work.near_moved(t) = !same_rows || detail::moved_beyond(p, work.near_at.data(), 0.5 * work.near_skin, r0, r1);
      GRAINDEM_OMP(barrier)
      scope = work.any_near_moved(nt) ? detail::search_scope::every_pair_and_near : detail::search_scope::near_pairs;
      // (every thread has read every flag before any thread writes its own next step)
    }
    // this thread's busy time for its share: from here to the end of the evaluation
    const clock::time_point started = clock::now();
    const auto search = [&]<bool uniform, detail::search_scope s>() {
      return detail::find_contacts<reset_history, W, uniform, s>(r0, r1, list, x, y, z, p[field::radius],
                                                                 shift.data(), work.near_skin, work.near(t), found,
                                                                 history.slots());
    };
    const auto search_in = [&]<detail::search_scope s>() {
      return view.uniform ? search.template operator()<true, s>() : search.template operator()<false, s>();
    };
    std::size_t m = 0;
    if (scope == detail::search_scope::every_pair)
      m = search_in.template operator()<detail::search_scope::every_pair>();
    else if (scope == detail::search_scope::near_pairs)
      m = search_in.template operator()<detail::search_scope::near_pairs>();
    else {
      m = search_in.template operator()<detail::search_scope::every_pair_and_near>();
      double* at = work.near_at.data();
      for (std::size_t i = r0; i < r1; ++i) {
        at[3 * i] = x[i];
        at[3 * i + 1] = y[i];
        at[3 * i + 2] = z[i];
      }
      work.near_rows(t) = {r0, r1};
      if (t == 0) ++work.near_passes;
    }
    // pad the last batch with copies of the last contact that store to the spare slot
    found.reserve(m, W);
    if (m > 0)
      for (std::size_t l = m; l < m + W; ++l) {
        found.slot[l] = 0;
        found.i[l] = found.i[m - 1];
        found.j[l] = found.j[m - 1];
        found.dx[l] = found.dx[m - 1];
        found.dy[l] = found.dy[m - 1];
        found.dz[l] = found.dz[m - 1];
      }
    found.count = m;
    lap(0);
    // ---- phase 1b: evaluate them, W at a time, and sum them ----
    std::vector<pair_workspace::deferred_contact>& deferred = work.deferred(t);
    deferred.clear();
    pair_workspace::fresh_contacts& fresh = work.fresh(t);
    fresh.clear();
    if (view.uniform)
      detail::evaluate_contacts<true>(view, law, found, m, r0, work.sums.data(), deferred, fresh);
    else
      detail::evaluate_contacts<false>(view, law, found, m, r0, work.sums.data(), deferred, fresh);
    lap(1);
    if (nt == nthreads) work.busy[std::size_t(t)] += std::chrono::duration<double>(clock::now() - started).count();
    GRAINDEM_OMP(barrier)
    // ---- phase 2: the contacts deferred to this thread's particles ----
    detail::finish_sums(r0, r1, t, work, nt, work.sums.data(), f);
    lap(2);
    tail(r0, r1, t, nt);
    lap(3);
  }
  // slots for the contacts new since the rebuild, in thread order, which is entry order
  std::size_t total = 0;
  for (int q = 0; q < nthreads; ++q) total += work.fresh(q).entry.size();
  if (total > 0) {
    std::uint32_t next = history.take_slots(total);
    for (int q = 0; q < nthreads; ++q) {
      const pair_workspace::fresh_contacts& fresh = work.fresh(q);
      for (std::size_t c = 0; c < fresh.entry.size(); ++c, ++next) {
        history.assign(fresh.entry[c], next);
        for (std::size_t k = 0; k < H; ++k) history.slot_values(k)[next] = fresh.values[H * c + k];
      }
    }
  }
  std::size_t contacts = 0;
  for (int q = 0; q < nthreads; ++q) contacts += work.found(q).count;
  return {contacts};
}

}  // namespace graindem
