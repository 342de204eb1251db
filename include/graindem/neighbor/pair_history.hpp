#pragma once
// Per-pair contact history, aligned with the entries of a verlet_list: one
// array per history component (structure of arrays) plus a flag recording
// whether the pair has touched since the last rebuild.
//
// History is owned by pairs of particle ids, not by list positions or storage
// indices: before a rebuild it is saved per particle id, and after the rebuild
// (and any reordering or removal of particles in between) it is handed back to
// the pairs that still qualify, whichever of the two particles' rows they are
// now listed in. A pair's record is antisymmetric: seen from
// the partner, every component changes sign (LIGGGHTS' convention for shear
// displacement and rolling torque).
#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <graindem/core/aligned_vector.hpp>
#include <graindem/io/binary_archive.hpp>
#include <graindem/neighbor/verlet_list.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

class pair_history {
 public:
  explicit pair_history(std::size_t components = 0) : components_(components), values_(components) {}

  std::size_t components() const { return components_; }
  std::size_t size() const { return touched_.size(); }
  double* component(std::size_t c) { return values_[c].data(); }
  const double* component(std::size_t c) const { return values_[c].data(); }
  std::uint8_t* touched() { return touched_.data(); }
  const std::uint8_t* touched() const { return touched_.data(); }

  // Zeroed records for `pairs` entries, plus one spare slot per component
  // that vectorised loops may write unused lanes to.
  void resize(std::size_t pairs) {
    for (auto& v : values_) v.assign(pairs + 1, 0.0);
    touched_.assign(pairs, 0);
  }

  // History saved across a rebuild: for each particle (by storage index at
  // save time), the ids of the partners it touched in its own row and the
  // records as seen from that particle.
  struct saved {
    std::vector<std::int64_t> ids;        // particle id of each row
    std::vector<std::uint32_t> offset;    // CSR rows
    std::vector<std::int64_t> partner;    // partner id of each entry
    std::vector<double> values;           // components() values per entry

    void save_state(io::binary_writer& w) const {
      w.tag("saved_history");
      w.put_array(ids);
      w.put_array(offset);
      w.put_array(partner);
      w.put_array(values);
    }
    void load_state(io::binary_reader& r, std::size_t components) {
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

  void save_state(io::binary_writer& w) const {
    w.tag("pair_history");
    w.put(std::uint64_t(components_));
    // The spare slot holds whatever the padding lanes of the vectorised loop
    // left there, which depends on the thread count; it is written as zero so
    // the file depends only on the state.
    for (const auto& v : values_) {
      if (v.empty()) {
        w.put_array(v);
        continue;
      }
      aligned_vector<double> copy(v);
      copy.back() = 0.0;
      w.put_array(copy);
    }
    w.put_array(touched_);
  }
  void load_state(io::binary_reader& r, std::size_t pair_count) {
    r.expect_tag("pair_history");
    const auto c = r.get<std::uint64_t>("history components");
    if (c != components_)
      r.fail(detail::concat("the file's contact law keeps ", c, " history values per pair, this one ", components_));
    for (auto& v : values_) {
      r.get_array(v, "pair history values");
      if (v.size() != pair_count + 1 && !(v.empty() && pair_count == 0)) r.fail("pair history does not match the neighbour list");
    }
    r.get_array(touched_, "pair touch flags");
    if (touched_.size() != pair_count) r.fail("pair touch flags do not match the neighbour list");
  }

  // Follows the entries of a rearranged list (verlet_list::reorient): a
  // record seen from the other particle changes sign, as in restore().
  void rearrange(const std::vector<verlet_list::entry_move>& moves) {
    std::vector<double> old;
    for (auto& v : values_) {
      old.assign(v.begin(), v.end());
      for (std::size_t k = 0; k < moves.size(); ++k) v[k] = (moves[k].flipped ? -1.0 : 1.0) * old[moves[k].from];
    }
    const std::vector<std::uint8_t> touched = touched_;
    for (std::size_t k = 0; k < moves.size(); ++k) touched_[k] = touched[moves[k].from];
  }

  // Saves the records of all pairs flagged as touched.
  saved save(const verlet_list& list, const particles& p) const {
    saved s;
    const std::size_t n = list.rows();
    s.ids.assign(p.id(), p.id() + n);
    s.offset.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t c = 0;
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) c += touched_[k];
      s.offset[i + 1] = s.offset[i] + c;
    }
    s.partner.resize(s.offset[n]);
    s.values.resize(std::size_t(s.offset[n]) * components_);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t a = s.offset[i];
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        if (!touched_[k]) continue;
        s.partner[a] = p.id()[list.partner(k)];
        for (std::size_t c = 0; c < components_; ++c) s.values[a * components_ + c] = values_[c][k];
        ++a;
      }
    }
    return s;
  }

  // Gives saved records back to the pairs of a freshly built list. A pair
  // keeps its record when it touched before the rebuild and overlaps now
  // (rsq < (R_i + R_j)^2 at the rebuild positions), the rule of LIGGGHTS with
  // contact_distance_factor 1; every other pair starts from zero.
  void restore(const verlet_list& list, const particles& p, const domain& d, const saved& s) {
    resize(list.pair_count());
    if (s.partner.empty() || components_ == 0) {
      // Nothing to restore, but overlapping pairs still count as touched
      // only once they are evaluated.
      return;
    }
    const std::size_t n = list.rows();
    // Map current storage rows to saved rows; identity unless particles were
    // reordered, removed or added in between.
    std::vector<std::ptrdiff_t> row(n, -1);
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
    // the record of (i, j) was saved in the old row of either particle
    auto find = [&](std::size_t from, std::int64_t other, std::size_t k, double sign) {
      if (row[from] < 0) return false;
      const std::uint32_t first = s.offset[std::size_t(row[from])], last = s.offset[std::size_t(row[from]) + 1];
      for (std::uint32_t e = first; e < last; ++e)
        if (s.partner[e] == other) {
          for (std::size_t c = 0; c < components_; ++c) values_[c][k] = sign * s.values[e * components_ + c];
          touched_[k] = 1;
          return true;
        }
      return false;
    };
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::size_t j = list.partner(k);
        const vec3d& sh = shifts.shift[list.image(k)];
        const double dx = x[i] - (x[j] + sh.x);
        const double dy = y[i] - (y[j] + sh.y);
        const double dz = z[i] - (z[j] + sh.z);
        const double rsq = dx * dx + dy * dy + dz * dz;
        const double radsum = rad[i] + rad[j];
        if (!(rsq < radsum * radsum)) continue;
        if (!find(i, p.id()[j], k, 1.0)) find(j, p.id()[i], k, -1.0);
      }
    }
  }

 private:
  std::size_t components_;
  std::vector<aligned_vector<double>> values_;
  std::vector<std::uint8_t> touched_;
};

}  // namespace graindem
