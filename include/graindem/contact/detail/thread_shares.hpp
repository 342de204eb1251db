#pragma once
// How the vectorised pair loop (contact/pair_forces_simd.hpp) splits the
// rows of the neighbour list among its threads: each thread gets its share
// of the estimated cost of the rows (listed pairs to test, pairs with
// history to evaluate), since a bed under gravity has more contacts per
// particle at depth and equal row counts would leave one thread waiting.
// The shares follow the threads' measured speed (busy seconds in the search
// and evaluation per unit of estimated cost), since neither the estimate
// nor the cores of a shared machine are exact. Any split gives the same
// results, so the shares change the time only.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <graindem/neighbor/verlet_list.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::detail {

struct thread_shares {
  std::vector<double> cost_before;  // the estimated cost of rows [0, i), rows + 1 entries
  std::vector<std::size_t> row_start;  // where each thread's rows start, then the row count
  std::vector<double> share;  // sums to 1
  std::vector<double> busy;   // per thread, since the shares were last set
  int calls_since_shares = 0;
  static constexpr int calls_per_share_update = 32;

  // Equal shares for `threads` threads.
  void reset(int threads) {
    share.assign(std::size_t(threads), 1.0 / threads);
    busy.assign(std::size_t(threads), 0.0);
    calls_since_shares = 0;
  }
};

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
inline void update_shares(thread_shares& work) {
  const std::size_t threads = work.share.size();
  if (threads < 2 || ++work.calls_since_shares < thread_shares::calls_per_share_update) return;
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

}  // namespace graindem::detail
