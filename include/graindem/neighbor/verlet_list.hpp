#pragma once
// Half Verlet list: each pair once, with the periodic image of the partner.
// Pairs are listed when their surfaces are within `skin` of each other
// (r <= R_i + R_j + skin), and the list is rebuilt once any particle has moved
// more than skin/2 since the last build, the LAMMPS rule
// (`neigh_modify delay 0 every 1 check yes`).
//
// Each row is sorted by partner, so the entries that touch come in one order
// whichever way the list was made: a rebuild that re-lists only the
// particles that moved (relist) gives the forces of a full build bit for bit.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <graindem/core/domain.hpp>
#include <graindem/core/archive.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/neighbor/cell_grid.hpp>
#include <graindem/neighbor/moved_beyond.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

// Periodic image of a partner: the shift, in box lengths along each axis, to
// add to the partner's position. Coded as (sx+1) + 3(sy+1) + 9(sz+1).
struct periodic_image {
  static constexpr std::uint8_t none = 13;
  static constexpr std::uint8_t code(int sx, int sy, int sz) {
    return std::uint8_t((sx + 1) + 3 * (sy + 1) + 9 * (sz + 1));
  }
  static constexpr int shift(std::uint8_t code, int axis) {
    return axis == 0 ? code % 3 - 1 : (axis == 1 ? (code / 3) % 3 - 1 : code / 9 - 1);
  }
};

// Shift vectors of the 27 image codes for a given box; the force loop adds
// shift[code] to the partner position, as LAMMPS does for a ghost atom.
struct image_shifts {
  std::array<vec3d, 27> shift{};
  explicit image_shifts(const domain& d) {
    for (std::uint8_t c = 0; c < 27; ++c)
      shift[c] = {periodic_image::shift(c, 0) * (d.periodic(0) ? d.length(0) : 0.0),
                  periodic_image::shift(c, 1) * (d.periodic(1) ? d.length(1) : 0.0),
                  periodic_image::shift(c, 2) * (d.periodic(2) ? d.length(2) : 0.0)};
  }
};

namespace detail {
// Sign of the minimum-image shift of j relative to i along one periodic axis:
// the ghost of j that LAMMPS would place next to i.
inline int minimum_image(double xi, double xj, double length) {
  const double d = xi - xj;
  if (d > 0.5 * length) return 1;
  if (d < -0.5 * length) return -1;
  return 0;
}
}  // namespace detail

class verlet_list {
 public:
  // Builds the list for wrapped positions (inside [lo, hi) on periodic axes).
  // Cells are visited in grid order, each with itself and its 13 "forward"
  // neighbours (a half stencil, taken as five rows of cells along x, which lie
  // side by side in memory), so every pair of particles is examined once; a
  // pair is stored in the row of its higher-index particle.
  // Positions are copied in cell order first, so the distance checks read
  // memory contiguously.
  //
  // With `owned` < size, the particles from `owned` on are ghosts (copies of
  // another process's particles): pairs of two ghosts are left out.
  //
  // `reach` (a law acting beyond touching, contact_law::reach) lists pairs
  // up to R_i + R_j + reach + skin; the rebuild rule keeps skin/2.
  //
  // `relist_margin` > 0 readies the list for relist(): pairs are listed that
  // much further out, so particles may wander that much beyond skin/2 from
  // where they were listed before they must be listed again.
  void build(const particles& p, const domain& d, double skin, int threads = 1,
             std::size_t owned = std::size_t(-1), double reach = 0.0, double relist_margin = 0.0) {
    const std::size_t n = p.size();
    owned_ = std::uint32_t(std::min<std::size_t>(owned, n));
    skin_ = skin;
    // (a periodic axis too short for the margin: listed without it, and not
    // re-listed, as a list without the margin would be built)
    for (int a = 0; a < 3; ++a)
      if (d.periodic(a) && n > 1 && d.length(a) < 2 * (2 * p.max_radius() + skin + relist_margin + reach))
        relist_margin = 0.0;
    relist_margin_ = relist_margin;
    const double list_skin = skin + relist_margin + reach;
    cutoff_ = 2 * p.max_radius() + list_skin;
    for (int a = 0; a < 3; ++a)
      if (d.periodic(a) && n > 1 && d.length(a) < 2 * cutoff_)
        throw configuration_error(message(
            "periodic axis ", "xyz"[a], " has length ", d.length(a),
            " m, less than twice the neighbour cutoff ", cutoff_,
            " m (largest diameter plus skin): a particle would meet two images of another"));
    grid_.build(p, d, cutoff_);

    // positions and radii in cell order
    const std::uint32_t* order = grid_.begin(0);
    xs_.resize(n);
    ys_.resize(n);
    zs_.resize(n);
    rs_.resize(n);
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t i = order[q];
      xs_[q] = p[field::x][i];
      ys_[q] = p[field::y][i];
      zs_[q] = p[field::z][i];
      rs_[q] = p[field::radius][i];
    }
    const auto counts = grid_.counts();
    const double len[3] = {d.length(0), d.length(1), d.length(2)};
    const bool per[3] = {d.periodic(0), d.periodic(1), d.periodic(2)};
    // Threads take layers of cells along z holding equal numbers of
    // particles; their pairs, taken in thread order, are in the order a
    // single thread finds them, so the list is the same for any thread count.
    const long nz = counts[2];
    const int nt = int(std::min<long>(thread_count(threads), std::max<long>(1, nz)));
    parts_.resize(std::size_t(nt));
    std::vector<long> layer(std::size_t(nt) + 1, nz);
    layer[0] = 0;
    for (int t = 1; t < nt; ++t) {
      const std::size_t target = n * std::size_t(t) / std::size_t(nt);
      long cz = layer[std::size_t(t) - 1];
      while (cz < nz && grid_.first(grid_.cell_index({0, 0, cz})) < target) ++cz;
      layer[std::size_t(t)] = cz;
    }
    GRAINDEM_OMP(parallel for num_threads(nt) schedule(static, 1))
    for (int t = 0; t < nt; ++t)
      find_pairs(layer[std::size_t(t)], layer[std::size_t(t) + 1], order, len, per, list_skin, parts_[std::size_t(t)]);

    if (nt > 1) arrange_rows_in_threads(n);
    else arrange_rows(n);
    sort_rows(threads);
    hold_positions(p);
    ++builds_;
    ++full_builds_;
    ++version_;
    list_skin_ = list_skin;
    // the grid serves relist() while it holds every particle where it was listed
    grid_valid_ = relist_margin > 0 && owned_ == n;
    grid_made_ = grid_valid_;
    stale_.clear();
    if (grid_valid_) {
      listed_ = hold_;
      is_stale_.assign(n, 0);
    } else {
      listed_.clear();
      is_stale_.clear();
    }
  }

  // True if every partner has a lower index than its row, as build() makes
  // it; a list restored from a file written by an earlier version may not be.
  bool oriented() const {
    for (std::size_t k = 0; k < partner_.size(); ++k)
      if (partner_[k] >= owner_[k]) return false;
    return true;
  }
  // Where an entry came from when the list was rearranged, and whether its
  // pair now sees the other particle as partner.
  struct entry_move {
    std::uint32_t from;
    bool flipped;
  };
  // Stores every pair in the row of its higher-index particle, as build()
  // does, keeping the positions of the build. The entries move: the caller
  // moves the history with them (pair_history::rearrange).
  std::vector<entry_move> reorient() {
    ++version_;
    parts_.resize(1);
    pair_part& all = parts_[0];
    if (all.pairs.size() < partner_.size()) all.pairs.resize(partner_.size());
    all.count = partner_.size();
    for (std::size_t k = 0; k < partner_.size(); ++k) all.pairs[k] = {owner_[k], partner_[k], image_[k]};
    std::vector<entry_move> moves;
    arrange_rows(rows(), &moves);
    sort_rows(1, &moves);
    grid_valid_ = false;
    return moves;
  }

  // True once some particle has moved more than skin/2 since the last build
  // (or has a non-finite position).
  bool needs_rebuild(const particles& p, int threads = 1) const {
    if (!built_for(p)) return true;
    const std::size_t n = p.size();
    std::vector<std::uint8_t> moved(std::size_t(thread_count(threads)), 0);
    split_among_threads(threads, n, [&](std::size_t b, std::size_t e, int t) { moved[std::size_t(t)] = moved_too_far(p, b, e); });
    return std::find(moved.begin(), moved.end(), 1) != moved.end();
  }
  // Whether the list was built for this many particles (needs_rebuild's
  // first test; moved_too_far assumes it).
  bool built_for(const particles& p) const { return p.size() * 3 == hold_.size(); }
  // Whether a particle of [begin, end) has moved more than skin/2 since the
  // build (or has a non-finite position): the part of needs_rebuild a step
  // can do for its own range of particles right after moving them.
  bool moved_too_far(const particles& p, std::size_t begin, std::size_t end) const {
    // (a non-finite position also asks for a rebuild, whose check of the
    // state then stops the run naming the particle)
    return detail::moved_beyond(p, hold_.data(), 0.5 * skin_, begin, end);
  }

  // ---- re-listing only the particles that moved ----
  //
  // A rebuild where few particles have moved far (a driven sheet, the grains
  // it pushes, a shock front) need not list every pair again. The rebuilds
  // come when they would anyway (once a particle has moved skin/2 since the
  // last one); what changes is what each does. A list built with a
  // `relist_margin` m lists pairs out to skin + m beyond touching, from where
  // each particle was when it was last listed; relist() lists again only the
  // particles more than m/2 from there (the movers), around where they are
  // now, and keeps every other pair. A particle not listed again has moved
  // at most m/2 from where it was listed and at most skin/2 more before the
  // next rebuild, so every pair that can touch by then is listed. The pairs
  // that touch are those of a full build, in the same order (rows sorted by
  // partner): the forces are the same bits.
  //
  // The movers' pairs are found in a cell grid of where the particles were
  // listed, made at the full build, and one by one among the few listed
  // again since it was made (stale in it); once those are many, the grid is
  // made again (of where every particle was listed: O(n), far less than a
  // full build). The stale ones are at most n/256 (64 at least): each mover
  // meets each of them.

  // Whether relist() can serve now: a list built for it over these
  // particles, without ghosts.
  bool can_relist(const particles& p) const {
    return grid_valid_ && built_for(p) && listed_.size() == hold_.size();
  }
  // Particles listed again since the grid was made.
  std::size_t stale_count() const { return stale_.size(); }
  // Where each particle was when its pairs were last listed (3 doubles a
  // particle; relist() only), and how far it may be from there unlisted.
  const double* listed_positions() const { return listed_.data(); }
  double relist_distance() const { return 0.5 * relist_margin_; }

  // Re-lists `movers` (ascending, at their current positions, which the
  // caller has wrapped into the box on periodic axes) and keeps every other
  // pair. `from[k]` is the entry that new entry k was before, or no_entry for
  // a pair listed now for the first time, so the pairs' history follows
  // (pair_history::follow).
  static constexpr std::uint32_t no_entry = 0xffffffffu;
  void relist(const particles& p, const domain& d, const std::vector<std::uint32_t>& movers,
              std::vector<std::uint32_t>& from) {
    const std::size_t n = p.size();
    const double* x = p[field::x];
    const double* y = p[field::y];
    const double* z = p[field::z];
    const double* rad = p[field::radius];
    // (is_mover_ is all 0 between re-listings: only the movers are set, and cleared at the end)
    if (is_mover_.size() != n) is_mover_.assign(n, 0);
    for (const std::uint32_t m : movers) {
      is_mover_[m] = 1;
      listed_[3 * m] = x[m];
      listed_[3 * m + 1] = y[m];
      listed_[3 * m + 2] = z[m];
    }
    if (!grid_made_ || stale_.size() + movers.size() > std::max<std::size_t>(64, n / 256)) {
      grid_.build(listed_.data(), listed_.data() + 1, listed_.data() + 2, 3, n, d, cutoff_);
      is_stale_.assign(n, 0);
      stale_.clear();
      grid_made_ = true;
      ++regrids_;
    } else {
      for (const std::uint32_t m : movers)
        if (!is_stale_[m]) {
          is_stale_[m] = 1;
          stale_.push_back(m);
        }
    }
    // the movers' pairs at their new holds
    const double len[3] = {d.length(0), d.length(1), d.length(2)};
    const bool per[3] = {d.periodic(0), d.periodic(1), d.periodic(2)};
    added_.clear();
    const auto consider = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint32_t row = std::max(a, b), partner = std::min(a, b);
      const double* hr = listed_.data() + 3 * row;
      const double* hp = listed_.data() + 3 * partner;
      int s[3] = {0, 0, 0};
      double dd[3];
      for (int k = 0; k < 3; ++k) {
        if (per[k]) s[k] = detail::minimum_image(hr[k], hp[k], len[k]);
        dd[k] = hr[k] - (hp[k] + s[k] * len[k]);
      }
      const double reach = rad[row] + list_skin_ + rad[partner];
      if (dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2] <= reach * reach)
        added_.push_back({row, partner, periodic_image::code(s[0], s[1], s[2])});
    };
    for (const std::uint32_t m : movers) {
      const double* h = listed_.data() + 3 * m;
      grid_.for_each_adjacent(grid_.coordinates(h[0], h[1], h[2]), [&](std::size_t c) {
        for (const std::uint32_t* q = grid_.begin(c); q != grid_.end(c); ++q)
          if (!is_stale_[*q] && !(is_mover_[*q] && *q >= m)) consider(m, *q);
      });
      // the stale ones (each mover pair once, from its higher mover)
      for (const std::uint32_t q : stale_)
        if (q != m && !(is_mover_[q] && q > m)) consider(m, q);
    }
    std::sort(added_.begin(), added_.end(), [](const found_pair& a, const found_pair& b) {
      return a.i != b.i ? a.i < b.i : a.j < b.j;
    });
    // The rows again: a mover's row is its new pairs; any other row keeps
    // its entries without a mover partner and takes the new pairs it holds,
    // merged by partner. An entry that was listed before keeps its place in
    // `from` (a mover's pair found again is matched in the old row).
    const std::size_t old_count = partner_.size();
    new_partner_.resize(old_count + added_.size());
    new_image_.resize(old_count + added_.size());
    new_owner_.resize(old_count + added_.size());
    from.resize(old_count + added_.size());
    new_offset_.resize(n + 1);
    new_offset_[0] = 0;
    std::size_t out = 0, next = 0;
    const auto old_entry = [&](std::uint32_t row, std::uint32_t partner) {
      for (std::uint32_t k = offset_[row]; k < offset_[row + 1]; ++k)
        if (partner_[k] == partner) return k;
      return no_entry;
    };
    for (std::size_t r = 0; r < n; ++r) {
      const std::uint32_t k0 = offset_[r], k1 = offset_[r + 1];
      const bool row_moved = is_mover_[r] != 0;
      std::size_t a0 = next;
      while (next < added_.size() && added_[next].i == r) ++next;
      const std::size_t a1 = next;
      if (a0 == a1 && !row_moved) {
        // the common row: copied, less any entry with a mover
        for (std::uint32_t k = k0; k < k1; ++k) {
          if (is_mover_[partner_[k]]) continue;
          new_partner_[out] = partner_[k];
          new_image_[out] = image_[k];
          from[out++] = k;
        }
      } else {
        std::uint32_t k = row_moved ? k1 : k0;
        while (true) {
          while (k < k1 && is_mover_[partner_[k]]) ++k;
          const bool take_old = k < k1 && (a0 == a1 || partner_[k] < added_[a0].j);
          if (take_old) {
            new_partner_[out] = partner_[k];
            new_image_[out] = image_[k];
            from[out++] = k++;
          } else if (a0 < a1) {
            const found_pair& e = added_[a0++];
            new_partner_[out] = e.j;
            new_image_[out] = e.image;
            from[out++] = old_entry(e.i, e.j);
          } else {
            break;
          }
        }
      }
      std::fill(new_owner_.begin() + new_offset_[r], new_owner_.begin() + std::ptrdiff_t(out), std::uint32_t(r));
      new_offset_[r + 1] = std::uint32_t(out);
    }
    new_partner_.resize(out);
    new_image_.resize(out);
    from.resize(out);
    partner_.swap(new_partner_);
    image_.swap(new_image_);
    offset_.swap(new_offset_);
    new_owner_.resize(out);
    owner_.swap(new_owner_);
    for (const std::uint32_t m : movers) is_mover_[m] = 0;
    // the next rebuild is due once a particle has moved skin/2 from here
    hold_positions(p);
    ++builds_;
    ++version_;
  }

  std::size_t rows() const { return offset_.empty() ? 0 : offset_.size() - 1; }
  std::size_t pair_count() const { return partner_.size(); }
  std::uint32_t begin(std::size_t i) const { return offset_[i]; }
  std::uint32_t end(std::size_t i) const { return offset_[i + 1]; }
  std::uint32_t partner(std::size_t k) const { return partner_[k]; }
  std::uint8_t image(std::size_t k) const { return image_[k]; }
  const std::uint32_t* partners() const { return partner_.data(); }
  // The row of each entry, so loops can run over entries without a loop per row.
  const std::uint32_t* owners() const { return owner_.data(); }
  const std::uint8_t* images() const { return image_.data(); }
  double skin() const { return skin_; }
  double cutoff() const { return cutoff_; }
  // Rebuilds of either kind (full builds and re-listings of what moved).
  std::size_t build_count() const { return builds_; }
  std::size_t full_build_count() const { return full_builds_; }
  std::size_t relist_count() const { return builds_ - full_builds_; }
  // Times relist() made its cell grid again.
  std::size_t regrid_count() const { return regrids_; }
  // Changes whenever the list does (build, reorient, load), so a loop can
  // keep what it derived from the list and its particles until then.
  std::uint64_t version() const { return version_; }
  const cell_grid& grid() const { return grid_; }

  // The list itself and the positions it was built from, so a restored
  // simulation continues with exactly the list (and the rebuild schedule) it
  // had; the cell grid is scratch space of the build and is not kept. A list
  // ready for relist() keeps where each particle was listed too (another
  // block tag: files of lists without it are as before), so a restored run
  // re-lists as the unbroken one does and writes the same files.
  template <archive_writer W>
  void save_state(W& w) const {
    const bool relisting = grid_valid_;
    w.tag(relisting ? "verlet_list_relisting" : "verlet_list");
    w.put(skin_);
    w.put(cutoff_);
    w.put(std::uint64_t(builds_));
    w.put_array(offset_);
    w.put_array(partner_);
    w.put_array(image_);
    w.put_array(hold_);
    if (relisting) {
      w.put(relist_margin_);
      w.put(list_skin_);
      w.put_array(listed_);
    }
  }
  // (The list may describe more or fewer particles than there are now, if
  // particles were added or removed since the build; the owner checks.)
  template <archive_reader R>
  void load_state(R& r) {
    const std::string tag = r.get_string("block tag");
    const bool relisting = tag == "verlet_list_relisting";
    if (!relisting && tag != "verlet_list")
      r.fail(detail::concat("expected block 'verlet_list', found '", tag.substr(0, 40), "'"));
    skin_ = r.template get<double>("neighbour skin");
    cutoff_ = r.template get<double>("neighbour cutoff");
    builds_ = std::size_t(r.template get<std::uint64_t>("build count"));
    ++version_;
    r.get_array(offset_, "list offsets");
    r.get_array(partner_, "list partners");
    r.get_array(image_, "list images");
    r.get_array(hold_, "positions at the last build");
    grid_valid_ = grid_made_ = false;
    listed_.clear();
    if (relisting) {
      relist_margin_ = r.template get<double>("re-listing margin");
      list_skin_ = r.template get<double>("listed reach beyond touching");
      r.get_array(listed_, "positions where the particles were listed");
      if (listed_.size() != hold_.size() || !(relist_margin_ > 0) || !(list_skin_ >= relist_margin_))
        r.fail("the re-listing data do not match the neighbour list");
      // the grid is made again from listed_ at the first re-listing
      grid_valid_ = true;
    }
    full_builds_ = builds_;
    if (offset_.empty()) {
      if (!partner_.empty() || !image_.empty()) r.fail("a neighbour list without rows has entries");
      return;
    }
    bool ok = offset_.front() == 0 && offset_.back() == partner_.size() && image_.size() == partner_.size() &&
              hold_.size() == 3 * (offset_.size() - 1);
    for (std::size_t i = 0; ok && i + 1 < offset_.size(); ++i) ok = offset_[i] <= offset_[i + 1];
    for (std::size_t k = 0; ok && k < partner_.size(); ++k) ok = partner_[k] < offset_.size() - 1 && image_[k] < 27;
    if (!ok) r.fail("the neighbour list is inconsistent with itself or with the particles");
    owner_.resize(partner_.size());
    for (std::size_t i = 0; i + 1 < offset_.size(); ++i)
      for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) owner_[k] = std::uint32_t(i);
  }

 private:
  std::uint32_t owned_ = std::uint32_t(-1);  // particles from here on are ghosts (see build)
  struct found_pair {
    std::uint32_t i, j;
    std::uint8_t image;
  };
  // The pairs one thread found: the first `count` of `pairs`.
  struct pair_part {
    std::vector<found_pair> pairs;
    std::size_t count = 0;
  };

  // The pairs of the cells in layers [cz0, cz1) along z with their half
  // stencils, in cell order, into `out`.
  void find_pairs(long cz0, long cz1, const std::uint32_t* order, const double len[3], const bool per[3],
                  double skin, pair_part& out) const {
    const auto counts = grid_.counts();
    std::vector<found_pair>& found = out.pairs;
    std::size_t m = 0;
    // Appends the pairs of particle a (in cell order) with the particles
    // [b0, b1) shifted by (sx, sy, sz); the buffer keeps its size between
    // builds (so it is not cleared again each time) and only grows, and a pair is
    // written before it is known to qualify, so the loop has no branch. It
    // grows by a few thousand entries at a time: the vector doubles its
    // capacity, but only the entries made are touched (and resident).
    auto pairs_with = [&](std::uint32_t a, std::uint32_t b0, std::uint32_t b1, double sx, double sy, double sz,
                          std::uint8_t code) {
      if (found.size() < m + (b1 - b0)) found.resize(m + (b1 - b0) + 4096);
      const double xa = xs_[a] - sx, ya = ys_[a] - sy, za = zs_[a] - sz, ra = rs_[a] + skin;
      const std::uint32_t ia = order[a];
      found_pair* pairs = found.data();
      const std::uint32_t owned = owned_;
      const bool a_ghost = ia >= owned;
      for (std::uint32_t b = b0; b < b1; ++b) {
        const double dx = xa - xs_[b], dy = ya - ys_[b], dz = za - zs_[b];
        const double reach = ra + rs_[b];
        pairs[m] = {ia, order[b], code};
        m += (dx * dx + dy * dy + dz * dz <= reach * reach) & !(a_ghost & (order[b] >= owned));
      }
    };
    const long nx = counts[0], ny = counts[1], nz = counts[2];
    // neighbour index along an axis and the image shift that wrapping implies; false if outside
    auto wrap = [&](int a, long k, long n, long& out, int& shift) {
      shift = 0;
      if (k < 0 || k >= n) {
        if (!per[a]) return false;
        shift = k < 0 ? -1 : 1;
        k = k < 0 ? k + n : k - n;
      }
      out = k;
      return true;
    };
    for (long cz = cz0; cz < cz1; ++cz)
      for (long cy = 0; cy < ny; ++cy)
        for (long cx = 0; cx < nx; ++cx) {
          const std::size_t c = grid_.cell_index({cx, cy, cz});
          const std::uint32_t a0 = grid_.first(c), a1 = grid_.first(c + 1);
          if (a0 == a1) continue;
          // the cell with itself
          for (std::uint32_t a = a0; a < a1; ++a) pairs_with(a, a + 1, a1, 0, 0, 0, periodic_image::none);
          // the half stencil as rows of cells along x: (dy, dz, first dx, last dx)
          static constexpr long rows[5][4] = {{0, 0, 1, 1}, {1, 0, -1, 1}, {-1, 1, -1, 1}, {0, 1, -1, 1}, {1, 1, -1, 1}};
          for (const auto& row : rows) {
            long y2, z2;
            int sy, sz;
            if (!wrap(1, cy + row[0], ny, y2, sy) || !wrap(2, cz + row[1], nz, z2, sz)) continue;
            // the cells of the row, in up to three runs that are contiguous in memory
            long x_lo = cx + row[2], x_hi = cx + row[3];
            struct run { long lo, hi; int sx; };
            run runs[3];
            int nr = 0;
            if (x_lo < 0) {
              if (per[0] && nx > 1) runs[nr++] = {x_lo + nx, nx - 1, -1};
              x_lo = 0;
            }
            long over = 0;
            if (x_hi >= nx) {
              over = x_hi - nx + 1;
              x_hi = nx - 1;
            }
            if (x_lo <= x_hi) runs[nr++] = {x_lo, x_hi, 0};
            if (over > 0 && per[0] && nx > 1) runs[nr++] = {0, over - 1, 1};
            for (int q = 0; q < nr; ++q) {
              const run& rr = runs[q];
              const std::uint32_t b0 = grid_.first(grid_.cell_index({rr.lo, y2, z2}));
              const std::uint32_t b1 = grid_.first(grid_.cell_index({rr.hi, y2, z2}) + 1);
              if (b0 == b1) continue;
              const double sx = rr.sx * len[0], syv = sy * len[1], szv = sz * len[2];
              const std::uint8_t code = periodic_image::code(rr.sx, sy, sz);
              for (std::uint32_t a = a0; a < a1; ++a) pairs_with(a, b0, b1, sx, syv, szv, code);
            }
          }
        }
    out.count = m;
  }

  // Sorts the pairs found (in part order) into rows: each pair goes into the row of its higher-index
  // particle, so every partner has a lower index than its row (the
  // vectorised force loop relies on it to finish a particle's own row before
  // any contact that has it as partner). The image of the partner seen from
  // the other side is the opposite shift, code 26 - c. A stable counting
  // sort, so the build is deterministic.
  // With `moves`, also records where each new entry came from (its place among the pairs found).
  // arrange_rows with one thread per part (as many as found the pairs):
  // each counts its pairs per row and stores them from where the parts
  // before it end in that row, so the rows come out exactly as arrange_rows
  // makes them.
  void arrange_rows_in_threads(std::size_t n) {
    const std::size_t parts = parts_.size();
    std::size_t total = 0;
    for (const pair_part& part : parts_) total += part.count;
    std::vector<std::vector<std::uint32_t>> row_counts(parts);
    GRAINDEM_OMP(parallel for num_threads(int(parts)) schedule(static, 1))
    for (long t = 0; t < long(parts); ++t) {
      pair_part& part = parts_[std::size_t(t)];
      std::vector<std::uint32_t>& count = row_counts[std::size_t(t)];
      count.assign(n, 0);
      for (std::size_t r = 0; r < part.count; ++r) {
        found_pair& e = part.pairs[r];
        if (e.j > e.i) {
          std::swap(e.i, e.j);
          e.image = std::uint8_t(26 - e.image);
        }
        ++count[e.i];
      }
    }
    // each part's start in each row, and the row offsets
    offset_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t at = offset_[i];
      for (std::size_t t = 0; t < parts; ++t) {
        const std::uint32_t c = row_counts[t][i];
        row_counts[t][i] = at;
        at += c;
      }
      offset_[i + 1] = at;
    }
    partner_.resize(total);
    owner_.resize(total);
    image_.resize(total);
    GRAINDEM_OMP(parallel for num_threads(int(parts)) schedule(static, 1))
    for (long t = 0; t < long(parts); ++t) {
      const pair_part& part = parts_[std::size_t(t)];
      std::vector<std::uint32_t>& fill = row_counts[std::size_t(t)];
      for (std::size_t r = 0; r < part.count; ++r) {
        const found_pair& e = part.pairs[r];
        const std::uint32_t k = fill[e.i]++;
        partner_[k] = e.j;
        owner_[k] = e.i;
        image_[k] = e.image;
      }
    }
  }

  void arrange_rows(std::size_t n, std::vector<entry_move>* moves = nullptr) {
    std::size_t total = 0;
    for (const pair_part& part : parts_) total += part.count;
    std::vector<std::uint8_t> flipped(moves ? total : 0);
    {
      std::size_t q = 0;
      for (pair_part& part : parts_)
        for (std::size_t r = 0; r < part.count; ++r, ++q) {
          found_pair& e = part.pairs[r];
          if (e.j > e.i) {
            std::swap(e.i, e.j);
            e.image = std::uint8_t(26 - e.image);
            if (moves) flipped[q] = 1;
          }
        }
    }
    offset_.assign(n + 1, 0);
    for (const pair_part& part : parts_)
      for (std::size_t r = 0; r < part.count; ++r) ++offset_[part.pairs[r].i + 1];
    for (std::size_t i = 0; i < n; ++i) offset_[i + 1] += offset_[i];
    partner_.resize(total);
    owner_.resize(total);
    image_.resize(total);
    std::vector<std::uint32_t> fill(offset_.begin(), offset_.end() - 1);
    if (moves) moves->resize(total);
    std::size_t q = 0;
    for (const pair_part& part : parts_)
      for (std::size_t r = 0; r < part.count; ++r, ++q) {
        const found_pair& e = part.pairs[r];
        const std::uint32_t k = fill[e.i]++;
        partner_[k] = e.j;
        owner_[k] = e.i;
        image_[k] = e.image;
        if (moves) (*moves)[k] = {std::uint32_t(q), flipped[q] != 0};
      }
  }

  // Sorts each row by partner (entry_move records follow, if given), so the
  // order of a row's entries depends on the pairs alone, not on the cells
  // they were found in.
  void sort_rows(int threads, std::vector<entry_move>* moves = nullptr) {
    const long n = long(rows());
    GRAINDEM_OMP(parallel for num_threads(moves ? 1 : thread_count(threads)) schedule(static, 4096))
    for (long r = 0; r < n; ++r) {
      const std::uint32_t k0 = offset_[std::size_t(r)], k1 = offset_[std::size_t(r) + 1];
      // rows are short: insertion sort
      for (std::uint32_t k = k0 + 1; k < k1; ++k) {
        const std::uint32_t pk = partner_[k];
        const std::uint8_t ik = image_[k];
        const entry_move mk = moves ? (*moves)[k] : entry_move{};
        std::uint32_t q = k;
        for (; q > k0 && partner_[q - 1] > pk; --q) {
          partner_[q] = partner_[q - 1];
          image_[q] = image_[q - 1];
          if (moves) (*moves)[q] = (*moves)[q - 1];
        }
        partner_[q] = pk;
        image_[q] = ik;
        if (moves) (*moves)[q] = mk;
      }
    }
  }

  double skin_ = 0, cutoff_ = 0;
  std::vector<std::uint32_t> offset_, partner_, owner_;
  std::vector<pair_part> parts_;  // the pairs of the last build, by thread
  std::vector<double> xs_, ys_, zs_, rs_;
  std::vector<std::uint8_t> image_;
  std::vector<double> hold_;
  cell_grid grid_;
  std::size_t builds_ = 0, full_builds_ = 0, regrids_ = 0;
  std::uint64_t version_ = 0;
  // re-listing (relist): the list's reach beyond touching, whether grid_
  // holds every particle at its hold, the particles re-listed since
  double list_skin_ = 0, relist_margin_ = 0;
  bool grid_valid_ = false;  // listed_ holds where every particle was listed: relist() can serve
  bool grid_made_ = false;   // grid_ holds them there, but for the stale ones
  std::vector<double> listed_;
  std::vector<std::uint32_t> stale_;
  std::vector<std::uint8_t> is_stale_, is_mover_;
  std::vector<found_pair> added_;
  std::vector<std::uint32_t> new_offset_, new_partner_, new_owner_;
  std::vector<std::uint8_t> new_image_;

  // where the next rebuild's trigger measures from
  void hold_positions(const particles& p) {
    const std::size_t n = p.size();
    const double* x = p[field::x];
    const double* y = p[field::y];
    const double* z = p[field::z];
    hold_.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      hold_[3 * i] = x[i];
      hold_[3 * i + 1] = y[i];
      hold_[3 * i + 2] = z[i];
    }
  }
};

}  // namespace graindem
