#pragma once
// The particle-pair force loop, vectorised with xsimd and threaded with
// OpenMP, over the same half Verlet list and history as the scalar reference.
//
// Every listed pair is stored in the row of its higher-index particle (see
// verlet_list), so a particle's partners all have lower indices. Each thread
// takes a contiguous range of rows and, a block of list entries at a time
// in row order: picks out the overlapping pairs, evaluates them W at a time
// (W the SIMD width) with the same slot code as the reference loop, and
// adds each contact to its two particles at once. A particle's own row is
// complete before any row that has it as partner, so its sum is formed in
// one order: its own row's
// contacts, then those in which it is the partner, in row order. A partner
// in an earlier thread's range gets the contact after all threads are done,
// in thread order, which is again row order.
//
// The order is the same whatever the thread count, so results are
// bit-identical for any number of threads. Against the reference loop only
// the order of summation differs: the two agree to round-off.
//
// The loop's parts are in contact/detail/: the search (contact_search.hpp),
// the evaluation and the sums (contact_evaluation.hpp), the scratch space
// kept between calls (pair_scratch.hpp) and the threads' shares of the rows
// (thread_shares.hpp). This header holds the workspace and the loop that
// runs them.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <xsimd/xsimd.hpp>

#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/detail/contact_evaluation.hpp>
#include <graindem/contact/detail/contact_search.hpp>
#include <graindem/contact/detail/pair_scratch.hpp>
#include <graindem/contact/detail/thread_shares.hpp>
#include <graindem/contact/pair_forces.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/contact/law_coefficients.hpp>
#include <graindem/neighbor/moved_beyond.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>

namespace graindem {

namespace detail {
struct no_tail {
  void operator()(std::size_t, std::size_t, int, int) const {}
};
}  // namespace detail

class pair_workspace;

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
                                          const law_coefficients<Law>& coefficients, const Law& law, const domain& d,
                                          double dt, bool update_history, pair_workspace& work, int threads = 1,
                                          Tail tail = {});

// What the vectorised loop keeps between calls: its scratch space
// (contact/detail/pair_scratch.hpp), the threads' shares of the rows
// (contact/detail/thread_shares.hpp) and the near pairs. Only the loop
// reads and writes them; a caller sets the near-pair distance and the
// profiling and reads what they measured.
class pair_workspace {
 public:
  // Between rebuilds only the listed pairs within `d` of touching are
  // tested, measured again once a particle has moved d / 2 (0: every listed
  // pair, every step). The forces do not depend on it, only the time.
  void set_near_skin(double d) { scratch_.near_skin = d; }
  double near_skin() const { return scratch_.near_skin; }
  // How far beyond touching the law may act (its largest reach, 0 for most):
  // the search takes every listed pair within it.
  void set_reach(double d) { scratch_.reach = d; }
  double reach() const { return scratch_.reach; }
  // How often the near pairs were measured.
  std::size_t near_measurements() const { return scratch_.near_passes; }

  // Wall time of thread 0 in the loop's phases (search, evaluation,
  // deferred sums and the copy into the particles, the caller's tail),
  // accumulated over calls while profiling is on.
  void set_profiling(bool on) { scratch_.profile = on; }
  bool profiling() const { return scratch_.profile; }
  const std::array<double, 4>& phase_seconds() const { return scratch_.phase_seconds; }

 private:
  template <contact_law_type Law, class B, class Tail>
  friend pair_force_stats compute_pair_forces_simd(particles&, const verlet_list&, pair_history&,
                                                   const law_coefficients<Law>&, const Law&, const domain&, double, bool,
                                                   pair_workspace&, int, Tail);
  detail::pair_scratch scratch_;
  detail::thread_shares shares_;
};

template <contact_law_type Law, class B, class Tail>
pair_force_stats compute_pair_forces_simd(particles& p, const verlet_list& list, pair_history& history,
                                          const law_coefficients<Law>& coefficients, const Law& law, const domain& d,
                                          double dt, bool update_history, pair_workspace& workspace, int threads,
                                          Tail tail) {
  detail::pair_scratch& work = workspace.scratch_;
  detail::thread_shares& shares = workspace.shares_;
  using shape = detail::loop_shape<Law, B>;
  using I = typename shape::index;
  constexpr std::size_t W = B::size, H = Law::history_size;
  constexpr bool reset_history = shape::reset_history;
  static_assert(I::size == W, "[graindem] index and value batches must have the same width");
  const std::size_t rows = list.rows();
  const int nthreads = thread_count(threads);
  if (shares.share.size() != std::size_t(nthreads)) {
    shares.reset(nthreads);
    work.derived_for = ~std::uint64_t(0);
  }
  // (a new list, or new rows: the near pairs are measured again too)
  const bool new_list = work.derived_for != list.version() || shares.row_start.empty() || shares.row_start.back() != rows;
  if (new_list) {
    work.uniform = detail::uniform_radius_and_mass(p);
    detail::row_costs(list, history.slots(), shares.cost_before);
    detail::split_rows(shares.cost_before, shares.share, shares.row_start);
    work.derived_for = list.version();
  } else {
    detail::update_shares(shares);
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
  detail::pair_loop_view<Law, B> view{
      p[field::vx], p[field::vy], p[field::vz], p[field::wx], p[field::wy], p[field::wz], p[field::radius],
      p[field::mass], p.type(), p.motion_of(), hist.data(), &coefficients,
      detail::broadcast_coefficients<Law, B>(coefficients(1, 1)),
      coefficients.type_count() == 1,
      // Monodisperse beds (the paper's) broadcast radius and mass; beds
      // without driven particles skip the effective-mass selection.
      p.size() > 0 && work.uniform, detail::any_driven(p), dt, update_history};
  double* f[6] = {p[field::fx], p[field::fy], p[field::fz], p[field::tx], p[field::ty], p[field::tz]};
  work.prepare(rows, nthreads);
  for (std::size_t c = 0; c < H; ++c) hist[c] = history.slot_values(c);
  const bool near = work.near_skin > 0;
  if (near && work.near_at.size() < 3 * rows) work.near_at.resize(3 * rows);
  if (near && work.near_fast.size() < p.size()) work.near_fast.resize(p.size(), 0);
  // a row this fast moves near_skin / 2 in sixteen steps
  const double fast_sq = near ? (work.near_skin / (32 * dt)) * (work.near_skin / (32 * dt)) : 0.0;

  GRAINDEM_OMP(parallel num_threads(nthreads))
  {
    // (named variables, not a structured binding: the lambdas below use
    // them, which Clang before 16 refuses for bindings)
    const team_place place = this_thread();
    const int t = place.thread, nt = place.threads;
    // (a team smaller than asked for splits the rows evenly)
    const auto row_start = [&](int q) {
      if (nt == nthreads) return shares.row_start[std::size_t(q)];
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
    detail::found_contacts& found = work.found(t);
    const double* x = p[field::x];
    const double* y = p[field::y];
    const double* z = p[field::z];
    // Measure the near pairs again when the list or the rows are new, or
    // once any particle has moved near_skin / 2 since they were measured.
    auto scope = detail::search_scope::every_pair;
    if (near) {
      const bool same_rows = !new_list && work.near_rows(t) == std::pair{r0, r1};
      work.near_moved(t) =
          !same_rows || detail::moved_beyond(p, work.near_at.data(), 0.5 * work.near_skin, r0, r1, work.near_fast.data());
      GRAINDEM_OMP(barrier)
      scope = work.any_near_moved(nt) ? detail::search_scope::every_pair_and_near : detail::search_scope::near_pairs;
      // (every thread has read every flag before any thread writes its own next step)
      if (scope == detail::search_scope::every_pair_and_near) {
        // which rows are fast now, every thread's before any thread's search reads them
        std::uint8_t* fast = work.near_fast.data();
        for (std::size_t i = r0; i < r1; ++i) {
          const double v2 = view.vx[i] * view.vx[i] + view.vy[i] * view.vy[i] + view.vz[i] * view.vz[i];
          fast[i] = std::uint8_t(!(v2 <= fast_sq));
        }
        if (t == nt - 1)
          for (std::size_t i = rows; i < p.size(); ++i) fast[i] = 0;  // a distributed run's ghosts
        GRAINDEM_OMP(barrier)
      }
    }
    // this thread's busy time for its share: from here to the end of the evaluation
    const clock::time_point started = clock::now();
    std::vector<detail::deferred_contact>& deferred = work.deferred(t);
    deferred.clear();
    detail::fresh_contacts& fresh = work.fresh(t);
    fresh.clear();
    std::vector<std::uint32_t>& near_list = work.near(t);
    const std::uint32_t entries = detail::search_length(scope, r0, r1, list, near_list);
    std::size_t m = 0, near_found = 0;
    // the overlapping pairs among entries [q0, q1) of the search, into `found`
    const auto search = [&]<bool uniform, detail::search_scope s>(std::uint32_t q0, std::uint32_t q1) {
      return detail::find_contacts<reset_history, W, uniform, s>(r0, q0, q1, list, x, y, z, p[field::radius],
                                                                 shift.data(), work.near_skin, work.reach, near_list,
                                                                 near_found, found, history.slots(),
                                                                 work.near_fast.data());
    };
    const auto search_in = [&]<detail::search_scope s>(std::uint32_t q0, std::uint32_t q1) {
      return view.uniform ? search.template operator()<true, s>(q0, q1) : search.template operator()<false, s>(q0, q1);
    };
    // ---- phases 1a and 1b, a block of entries at a time: the block's
    // overlapping pairs, then their evaluation and sums while they are in cache ----
    for (std::uint32_t q0 = 0; q0 < entries; q0 += detail::search_block) {
      const std::uint32_t q1 = std::min(entries, q0 + detail::search_block);
      std::size_t b = 0;
      if (scope == detail::search_scope::every_pair)
        b = search_in.template operator()<detail::search_scope::every_pair>(q0, q1);
      else if (scope == detail::search_scope::near_pairs)
        b = search_in.template operator()<detail::search_scope::near_pairs>(q0, q1);
      else
        b = search_in.template operator()<detail::search_scope::every_pair_and_near>(q0, q1);
      lap(0);
      if (b == 0) continue;
      // pad the last batch with copies of the last contact that store to the spare slot
      for (std::size_t l = b; l < b + W; ++l) {
        found.slot[l] = 0;
        found.i[l] = found.i[b - 1];
        found.j[l] = found.j[b - 1];
        found.dx[l] = found.dx[b - 1];
        found.dy[l] = found.dy[b - 1];
        found.dz[l] = found.dz[b - 1];
      }
      if (view.uniform)
        detail::evaluate_contacts<true>(view, law, found, b, r0, work.sums.data(), deferred, fresh);
      else
        detail::evaluate_contacts<false>(view, law, found, b, r0, work.sums.data(), deferred, fresh);
      m += b;
      lap(1);
    }
    found.count = m;
    if (scope == detail::search_scope::every_pair_and_near) {
      near_list.resize(near_found);
      double* at = work.near_at.data();
      for (std::size_t i = r0; i < r1; ++i) {
        at[3 * i] = x[i];
        at[3 * i + 1] = y[i];
        at[3 * i + 2] = z[i];
      }
      work.near_rows(t) = {r0, r1};
      if (t == 0) ++work.near_passes;
    }
    if (nt == nthreads) shares.busy[std::size_t(t)] += std::chrono::duration<double>(clock::now() - started).count();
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
      const detail::fresh_contacts& fresh = work.fresh(q);
      for (std::size_t c = 0; c < fresh.entry.size(); ++c, ++next) {
        history.assign(fresh.entry[c], next);
        for (std::size_t k = 0; k < H; ++k) history.slot_values(k)[next] = fresh.values[H * c + k];
      }
    }
    // A bed's first step without a history makes every contact fresh
    // (52 bytes each); later steps make a few: the buffers are not kept at
    // the first step's size.
    for (int q = 0; q < nthreads; ++q) {
      detail::fresh_contacts& fresh = work.fresh(q);
      if (fresh.entry.size() > 65536) {
        decltype(fresh.entry)().swap(fresh.entry);
        decltype(fresh.values)().swap(fresh.values);
      }
    }
  }
  std::size_t contacts = 0;
  for (int q = 0; q < nthreads; ++q) contacts += work.found(q).count;
  return {contacts};
}

}  // namespace graindem
