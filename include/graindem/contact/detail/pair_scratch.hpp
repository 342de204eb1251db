#pragma once
// The vectorised pair loop's scratch space (contact/pair_forces_simd.hpp),
// kept between calls so it is not reallocated every step; its buffers only
// grow. Per thread: the contacts its search found, the contacts it defers
// to a partner of an earlier thread, the contacts new since the rebuild,
// and the near pairs; for the loop: the per-particle sums and what was
// derived from the current neighbour list.
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <graindem/core/aligned_vector.hpp>

namespace graindem::detail {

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
// The near pairs of one thread, in entry order (see pair_scratch::near_skin).
struct near_pairs {
  std::vector<std::uint32_t> entry;
  std::pair<std::size_t, std::size_t> rows{0, 0};  // the thread's rows when measured
  std::uint8_t moved = 0;                         // this step: measure again
};

struct pair_scratch {
  found_contacts& found(int t) { return found_[std::size_t(t)]; }
  const found_contacts& found(int t) const { return found_[std::size_t(t)]; }
  std::vector<deferred_contact>& deferred(int t) { return deferred_[std::size_t(t)]; }
  const std::vector<deferred_contact>& deferred(int t) const { return deferred_[std::size_t(t)]; }
  fresh_contacts& fresh(int t) { return fresh_[std::size_t(t)]; }
  const fresh_contacts& fresh(int t) const { return fresh_[std::size_t(t)]; }

  aligned_vector<double> sums;  // six per particle: force and torque being summed
  // Wall time of thread 0 in the phases (search, evaluation with the sums
  // of its own rows, the contacts deferred to it and the copy into the
  // particles, the caller's tail), accumulated over calls when `profile` is set.
  bool profile = false;
  std::array<double, 4> phase_seconds{};

  // The near pairs: listed pairs within `near_skin` of touching when they
  // were last measured, each thread's in entry order. Between two
  // measurements only these are tested. A pair left out was at least
  // near_skin apart, and until some particle has moved near_skin / 2 since
  // the measurement it cannot touch, so the same contacts are found in the
  // same order: the forces do not depend on near_skin, only the time does.
  // near_skin = 0 tests every listed pair every step.
  double near_skin = 0.0;
  // How far beyond touching the law may act (contact_law::reach, its
  // largest over the bed; 0 for a law acting only in contact).
  double reach = 0.0;
  aligned_vector<double> near_at;  // positions at the measurement, 3 per row
  // Rows fast at the measurement (moving near_skin / 2 in 16 steps: a
  // driven sheet, the grains it pushes): their pairs are all near pairs,
  // and their moving does not call for a measurement, so a few fast grains
  // do not make every step test every listed pair.
  std::vector<std::uint8_t> near_fast;
  std::size_t near_passes = 0;     // measurements so far
  std::vector<std::uint32_t>& near(int t) { return near_[std::size_t(t)].entry; }
  std::pair<std::size_t, std::size_t>& near_rows(int t) { return near_[std::size_t(t)].rows; }
  std::uint8_t& near_moved(int t) { return near_[std::size_t(t)].moved; }
  bool any_near_moved(int threads) const {
    for (int t = 0; t < threads; ++t)
      if (near_[std::size_t(t)].moved) return true;
    return false;
  }

  // Derived once per neighbour list (verlet_list::version): whether radius
  // and mass are uniform.
  std::uint64_t derived_for = ~std::uint64_t(0);
  bool uniform = false;

  void prepare(std::size_t rows, int threads) {
    if (sums.size() < 6 * rows) sums.resize(6 * rows, 0.0);
    found_.resize(std::size_t(threads));
    deferred_.resize(std::size_t(threads));
    fresh_.resize(std::size_t(threads));
    near_.resize(std::size_t(threads));
  }

 private:
  std::vector<near_pairs> near_;
  std::vector<found_contacts> found_;
  std::vector<std::vector<deferred_contact>> deferred_;
  std::vector<fresh_contacts> fresh_;
};

}  // namespace graindem::detail
