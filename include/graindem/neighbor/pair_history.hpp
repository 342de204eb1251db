#pragma once
// Per-pair contact history for the entries of a verlet_list. A pair that has
// touched since the last rebuild holds a slot; the values are stored by slot,
// one array per history component (structure of arrays). Slots are handed
// out in list-entry order at a rebuild and appended after it, so the history
// of the contacts of one step lies almost contiguously in memory, about a
// third of the space that one record per listed pair would take, and the
// force loops read it nearly sequentially.
//
// History is owned by pairs of particle ids, not by list positions or storage
// indices: before a rebuild it is saved per particle id, and after the rebuild
// (and any reordering or removal of particles in between) it is handed back to
// the pairs that still qualify, whichever of the two particles' rows they are
// now listed in. A pair's record is antisymmetric: seen from
// the partner, every component changes sign (LIGGGHTS' convention for shear
// displacement and rolling torque).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <graindem/core/aligned_vector.hpp>
#include <graindem/core/archive.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/neighbor/verlet_list.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

namespace detail {
// The rebuild's rule for a pair's history: it is kept while the pair
// overlaps (within `reach` beyond touching) at the rebuild's positions.
// One expression, with its fused multiply-adds written out, for a full
// build (restore) and a re-listing (follow) alike, so both keep the same
// records to the last bit.
inline bool keeps_history(const double* x, const double* y, const double* z, const double* rad, std::size_t i,
                          std::size_t j, const vec3d& sh, double reach) {
  const double dx = x[i] - (x[j] + sh.x);
  const double dy = y[i] - (y[j] + sh.y);
  const double dz = z[i] - (z[j] + sh.z);
  const double rsq = std::fma(dz, dz, std::fma(dy, dy, dx * dx));
  const double radsum = rad[i] + rad[j] + reach;
  return rsq < radsum * radsum;
}
}  // namespace detail

class pair_history {
 public:
  static constexpr std::uint32_t no_slot = 0xffffffffu;

  explicit pair_history(std::size_t components = 0) : components_(components), values_(components) {}

  std::size_t components() const { return components_; }
  // Entries of the list this history belongs to.
  std::size_t size() const { return slot_.size(); }
  // True once the pair of entry k has touched since the last rebuild.
  bool touched(std::size_t k) const { return slot_[k] != no_slot; }
  // Component c of the record of entry k (zero if it has none).
  double value(std::size_t k, std::size_t c) const {
    return slot_[k] == no_slot ? 0.0 : values_[c][slot_[k]];
  }
  // The slot of each entry (no_slot if none), and the values by slot. Slot 0
  // is never handed out: vectorised loops may write unused lanes to it.
  std::uint32_t slot(std::size_t k) const { return slot_[k]; }
  std::uint32_t* slots() { return slot_.data(); }
  const std::uint32_t* slots() const { return slot_.data(); }
  double* slot_values(std::size_t c) { return values_[c].data(); }
  const double* slot_values(std::size_t c) const { return values_[c].data(); }
  std::size_t slots_in_use() const { return used_; }

  // The slot of entry k, handing out a zeroed one if it has none (the pair
  // touches for the first time since the rebuild). Grows the value arrays:
  // a loop holding their pointers calls reserve_slots first.
  std::uint32_t open(std::size_t k) {
    if (slot_[k] == no_slot) slot_[k] = take_slots(1);
    return slot_[k];
  }
  // Hands out `count` zeroed slots, first to first + count - 1, for a loop
  // that counted its new contacts before giving them slots (assign).
  std::uint32_t take_slots(std::size_t count) {
    reserve_slots(count);
    const std::size_t first = used_;
    used_ += count;
    for (auto& v : values_) std::fill(v.begin() + std::ptrdiff_t(first), v.begin() + std::ptrdiff_t(used_), 0.0);
    return std::uint32_t(first);
  }
  void assign(std::size_t k, std::uint32_t s) { slot_[k] = s; }
  // The pair of entry k separated and its history is reset (its slot is not
  // reused before the next rebuild).
  void close(std::size_t k) { slot_[k] = no_slot; }

  // No records, for `pairs` entries.
  void resize(std::size_t pairs) {
    slot_.assign(pairs, no_slot);
    used_ = 1;
    reserve_slots(0);
  }

  // History saved across a rebuild: for each particle (by storage index at
  // save time), the ids of the partners it touched in its own row and the
  // records as seen from that particle.
  struct saved {
    std::vector<std::int64_t> ids;        // particle id of each row
    std::vector<std::uint32_t> offset;    // CSR rows
    std::vector<std::int64_t> partner;    // partner id of each entry
    std::vector<double> values;           // components() values per entry

    template <archive_writer W>
    void save_state(W& w) const {
      w.tag("saved_history");
      w.put_array(ids);
      w.put_array(offset);
      w.put_array(partner);
      w.put_array(values);
    }
    template <archive_reader R>
    void load_state(R& r, std::size_t components) {
      r.expect_tag("saved_history");
      r.get_array(ids, "saved history rows");
      r.get_array(offset, "saved history offsets");
      r.get_array(partner, "saved history partners");
      r.get_array(values, "saved history values");
      bool ok = offset.size() == ids.size() + 1 && offset.front() == 0 && offset.back() == partner.size() &&
                values.size() == partner.size() * components;
      for (std::size_t i = 0; ok && i < ids.size(); ++i) ok = offset[i] <= offset[i + 1];
      if (!ok) r.fail("saved contact history is inconsistent");
    }
  };

  // The file holds one record per list entry (zero for a pair that has not
  // touched) and a touch flag per entry, plus a zero spare record, so it
  // depends only on the state, not on the slots.
  template <archive_writer W>
  void save_state(W& w) const {
    w.tag("pair_history");
    w.put(std::uint64_t(components_));
    const std::size_t pairs = slot_.size();
    for (std::size_t c = 0; c < components_; ++c) {
      std::vector<double> per_entry(pairs == 0 ? 0 : pairs + 1, 0.0);
      for (std::size_t k = 0; k < pairs; ++k) per_entry[k] = value(k, c);
      w.put_array(per_entry);
    }
    std::vector<std::uint8_t> flags(pairs);
    for (std::size_t k = 0; k < pairs; ++k) flags[k] = touched(k) ? 1 : 0;
    w.put_array(flags);
  }
  template <archive_reader R>
  void load_state(R& r, std::size_t pair_count) {
    r.expect_tag("pair_history");
    const auto c = r.template get<std::uint64_t>("history components");
    if (c != components_)
      r.fail(detail::concat("the file's contact law keeps ", c, " history values per pair, this one ", components_));
    std::vector<std::vector<double>> per_entry(components_);
    for (auto& v : per_entry) {
      r.get_array(v, "pair history values");
      if (v.size() != pair_count + 1 && !(v.empty() && pair_count == 0)) r.fail("pair history does not match the neighbour list");
    }
    std::vector<std::uint8_t> flags;
    r.get_array(flags, "pair touch flags");
    if (flags.size() != pair_count) r.fail("pair touch flags do not match the neighbour list");
    resize(pair_count);
    for (std::size_t k = 0; k < pair_count; ++k) {
      if (flags[k] > 1) r.fail(detail::concat("pair touch flag ", int(flags[k]), " of entry ", k, " is not 0 or 1"));
      if (!flags[k]) {
        for (std::size_t q = 0; q < components_; ++q)
          if (per_entry[q][k] != 0.0)
            r.fail(detail::concat("entry ", k, " has history value ", per_entry[q][k],
                                  " but its pair has not touched since the rebuild"));
        continue;
      }
      const std::uint32_t s = open(k);
      for (std::size_t q = 0; q < components_; ++q) values_[q][s] = per_entry[q][k];
    }
  }

  // Follows the entries of a rearranged list (verlet_list::reorient): a
  // record seen from the other particle changes sign, as in restore().
  void rearrange(const std::vector<verlet_list::entry_move>& moves) {
    const std::vector<std::uint32_t> old = slot_;
    for (std::size_t k = 0; k < moves.size(); ++k) {
      slot_[k] = old[moves[k].from];
      if (moves[k].flipped && slot_[k] != no_slot)
        for (auto& v : values_) v[slot_[k]] = -v[slot_[k]];
    }
  }

  // Saves the records of all pairs flagged as touched.
  saved save(const verlet_list& list, const particles& p, int threads = 1) const {
    saved s;
    save(list, p, s, threads);
    return s;
  }
  // The same into `s`, reusing its buffers (a rebuild saves every few tens
  // of steps; fresh megabytes each time would be paid in page faults).
  void save(const verlet_list& list, const particles& p, saved& s, int threads = 1) const {
    const std::size_t n = list.rows();
    const long rows = long(n);
    s.ids.assign(p.id(), p.id() + n);
    s.offset.assign(n + 1, 0);
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static))
    for (long r = 0; r < rows; ++r) {
      const std::size_t i = std::size_t(r);
      std::uint32_t c = 0;
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) c += touched(k);
      s.offset[i + 1] = c;
    }
    for (std::size_t i = 0; i < n; ++i) s.offset[i + 1] += s.offset[i];
    s.partner.resize(s.offset[n]);
    s.values.resize(std::size_t(s.offset[n]) * components_);
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static))
    for (long r = 0; r < rows; ++r) {
      const std::size_t i = std::size_t(r);
      std::uint32_t a = s.offset[i];
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        if (!touched(k)) continue;
        s.partner[a] = p.id()[list.partner(k)];
        for (std::size_t c = 0; c < components_; ++c) s.values[a * components_ + c] = values_[c][slot_[k]];
        ++a;
      }
    }
  }

  // Gives saved records back to the pairs of a freshly built list. A pair
  // keeps its record when it touched before the rebuild and overlaps now
  // (rsq < (R_i + R_j)^2 at the rebuild positions), the rule of LIGGGHTS with
  // contact_distance_factor 1; every other pair starts from zero. A law
  // acting beyond touching (`reach`, contact_law::reach) keeps the records of
  // pairs within its reach, as LAMMPS does for JKR.
  // Threads find the records row by row; slots are then handed out in entry
  // order, so the result is the same for any thread count.
  void restore(const verlet_list& list, const particles& p, const domain& d, const saved& s, int threads = 1,
               double reach = 0.0) {
    resize(list.pair_count());
    // room for every saved record at once (slots are handed out below in entry order)
    reserve_slots(s.partner.size());
    if (s.partner.empty() || components_ == 0) {
      // Nothing to restore, but overlapping pairs still count as touched
      // only once they are evaluated.
      return;
    }
    const std::size_t n = list.rows();
    // Map current storage rows to saved rows; identity unless particles were
    // reordered, removed or added in between.
    std::vector<std::ptrdiff_t>& row = row_;
    row.assign(n, -1);
    bool identity = s.ids.size() == n;
    for (std::size_t i = 0; identity && i < n; ++i) identity = s.ids[i] == p.id()[i];
    if (identity) {
      for (std::size_t i = 0; i < n; ++i) row[i] = std::ptrdiff_t(i);
    } else {
      // ids are usually dense: a table beats a hash map by far
      std::int64_t top = 0;
      for (const std::int64_t id : s.ids) top = std::max(top, id);
      if (top < std::int64_t(8 * (s.ids.size() + n) + 1024)) {
        std::vector<std::ptrdiff_t> by_id(std::size_t(top) + 1, -1);
        for (std::size_t r = 0; r < s.ids.size(); ++r) by_id[std::size_t(s.ids[r])] = std::ptrdiff_t(r);
        for (std::size_t i = 0; i < n; ++i) {
          const std::int64_t id = p.id()[i];
          if (id <= top) row[i] = by_id[std::size_t(id)];
        }
      } else {
        std::unordered_map<std::int64_t, std::size_t> by_id;
        by_id.reserve(s.ids.size());
        for (std::size_t r = 0; r < s.ids.size(); ++r) by_id.emplace(s.ids[r], r);
        for (std::size_t i = 0; i < n; ++i) {
          auto it = by_id.find(p.id()[i]);
          if (it != by_id.end()) row[i] = std::ptrdiff_t(it->second);
        }
      }
    }
    const image_shifts shifts(d);
    const double* x = p[field::x];
    const double* y = p[field::y];
    const double* z = p[field::z];
    const double* rad = p[field::radius];
    // The saved record of each entry, 2 e + 1 if seen from the other
    // particle, or -1: the record of (i, j) was saved in the old row of
    // either particle.
    match_.assign(list.pair_count(), -1);
    auto find = [&](std::size_t from, std::int64_t other, std::size_t k, std::int64_t flipped) {
      if (row[from] < 0) return false;
      const std::uint32_t first = s.offset[std::size_t(row[from])], last = s.offset[std::size_t(row[from]) + 1];
      for (std::uint32_t e = first; e < last; ++e)
        if (s.partner[e] == other) {
          match_[k] = 2 * std::int64_t(e) + flipped;
          return true;
        }
      return false;
    };
    const long rows = long(n);
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static))
    for (long r = 0; r < rows; ++r) {
      const std::size_t i = std::size_t(r);
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::size_t j = list.partner(k);
        if (!detail::keeps_history(x, y, z, rad, i, j, shifts.shift[list.image(k)], reach)) continue;
        if (!find(i, p.id()[j], k, 0)) find(j, p.id()[i], k, 1);
      }
    }
    const std::size_t pairs = list.pair_count();
    for (std::size_t k = 0; k < pairs; ++k)
      if (match_[k] >= 0) slot_[k] = std::uint32_t(used_++);
    const long entries = long(pairs);
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static))
    for (long q = 0; q < entries; ++q) {
      const std::size_t k = std::size_t(q);
      if (match_[k] < 0) continue;
      const std::size_t e = std::size_t(match_[k] / 2);
      const double sign = match_[k] % 2 ? -1.0 : 1.0;
      for (std::size_t c = 0; c < components_; ++c) values_[c][slot_[k]] = sign * s.values[e * components_ + c];
    }
  }

  // Follows a re-listed list (verlet_list::relist): each entry takes the
  // record of the entry it was (`from`), and, as at a full build, a record
  // is kept only while its pair overlaps now (keeps_history), so a
  // re-listing and a full build leave the same records. Slots stay where
  // they are (records are not copied) until more than half are out of use;
  // then they are handed out again in entry order, as restore() does.
  void follow(const verlet_list& list, const particles& p, const domain& d, const std::vector<std::uint32_t>& from,
              int threads = 1, double reach = 0.0) {
    const std::size_t pairs = list.pair_count();
    const image_shifts shifts(d);
    const double* x = p[field::x];
    const double* y = p[field::y];
    const double* z = p[field::z];
    const double* rad = p[field::radius];
    follow_.resize(pairs);
    const std::uint32_t* owners = list.owners();
    const std::uint32_t* partners = list.partners();
    const std::uint8_t* images = list.images();
    const long entries = long(pairs);
    std::size_t live = 0;
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static) reduction(+ : live))
    for (long q = 0; q < entries; ++q) {
      const std::size_t k = std::size_t(q);
      std::uint32_t s = from[k] == verlet_list::no_entry ? no_slot : slot_[from[k]];
      if (s != no_slot && !detail::keeps_history(x, y, z, rad, owners[k], partners[k], shifts.shift[images[k]], reach))
        s = no_slot;
      follow_[k] = s;
      live += s != no_slot;
    }
    slot_.swap(follow_);
    if (used_ > 2 * live + 256) compact();
  }

 private:
  // Room for `extra` slots past those in use, growing by half so that slots
  // handed out one at a time cost amortised constant time.
  void reserve_slots(std::size_t extra) {
    const std::size_t need = used_ + extra;
    if (!values_.empty() && values_[0].size() >= need) return;
    const std::size_t have = values_.empty() ? 0 : values_[0].size();
    const std::size_t grown = std::max(need, have + have / 2 + 64);
    for (auto& v : values_) v.resize(grown, 0.0);
  }

  std::size_t components_;
  std::vector<std::uint32_t> slot_;              // per list entry
  std::vector<aligned_vector<double>> values_;   // per slot
  std::size_t used_ = 1;                         // slots handed out, with the spare slot 0
  std::vector<std::int64_t> match_;              // scratch of restore()
  std::vector<std::ptrdiff_t> row_;              // scratch of restore()
  std::vector<std::uint32_t> follow_;            // scratch of follow()

  // Slots handed out again in entry order, the records moved with them.
  void compact() {
    std::size_t next = 1;
    for (auto& v : values_) {
      std::vector<double>& keep = compact_;
      keep.assign(v.begin(), v.begin() + std::ptrdiff_t(used_));
      std::size_t q = 1;
      for (const std::uint32_t s : slot_)
        if (s != no_slot) v[q++] = keep[s];
      next = q;
    }
    if (values_.empty())
      for (const std::uint32_t s : slot_) next += s != no_slot;
    std::size_t q = 1;
    for (std::uint32_t& s : slot_)
      if (s != no_slot) s = std::uint32_t(q++);
    used_ = next;
  }
  std::vector<double> compact_;                  // scratch of compact()
};

}  // namespace graindem
