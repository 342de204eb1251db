#pragma once
// A uniform grid of cells no smaller than the interaction cutoff, filled by a
// counting sort, so every partner of a particle lies in its own or one of the
// adjacent cells. Periodic axes span the box; other axes span the particles'
// current extent (an open top needs no bound).
//
// A few particles far from the rest (grains thrown high above a bed, a
// driven body that has left it) would stretch that extent until the grid
// has far more cells than particles. The grid then spans, along such an
// axis, only the range holding all but the outermost ~1 % on each side and
// puts the others in its edge cells: clamping a coordinate into [0, count)
// moves two particles within one cell's size of each other at most one cell
// apart, so every partner is still in an adjacent cell, and the few clamped
// particles share the edge cells, spread over the other two axes. Only if
// that is not enough are the cells made coarser.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <vector>

#include <graindem/core/domain.hpp>
#include <graindem/core/rounding.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

class cell_grid {
 public:
  // Bins the first n particles; cutoff is the largest centre distance at
  // which two particles can be partners.
  void build(const particles& p, const domain& d, double cutoff) {
    build(p[field::x], p[field::y], p[field::z], 1, p.size(), d, cutoff);
  }
  // The same for n points whose coordinates are x[k * stride], y[k * stride], z[k * stride].
  void build(const double* x, const double* y, const double* z, std::size_t stride, std::size_t n, const domain& d,
             double cutoff) {
    if (stride != 1) {
      strided_.resize(3 * n);
      for (std::size_t k = 0; k < n; ++k) {
        strided_[k] = x[k * stride];
        strided_[n + k] = y[k * stride];
        strided_[2 * n + k] = z[k * stride];
      }
      x = strided_.data();
      y = x + n;
      z = y + n;
    }
    const double* xs[3] = {x, y, z};
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      periodic_[a] = d.periodic(a);
      if (periodic_[a]) {
        lo[a] = d.axes[std::size_t(a)].lo;
        hi[a] = d.axes[std::size_t(a)].hi;
      } else {
        lo[a] = n ? *std::min_element(xs[a], xs[a] + n) : 0.0;
        hi[a] = n ? *std::max_element(xs[a], xs[a] + n) : 0.0;
      }
    }
    // at most ~2 cells per particle: a scattered configuration must not
    // allocate a huge empty grid
    const std::size_t cap = std::max<std::size_t>(64, 2 * n);
    std::size_t total = lay_out(lo, hi, cutoff);
    if (total > cap) {
      // the outliers into the edge cells, along the axes where that shrinks the grid
      for (int a = 0; a < 3; ++a) {
        if (periodic_[a]) continue;
        // (a non-finite coordinate has no place in an order; it is clamped like the others)
        scratch_.clear();
        std::copy_if(xs[a], xs[a] + n, std::back_inserter(scratch_), [](double v) { return std::isfinite(v); });
        const std::size_t m = scratch_.size(), k = m / 100;
        if (k == 0) continue;
        std::nth_element(scratch_.begin(), scratch_.begin() + std::ptrdiff_t(k), scratch_.end());
        const double inner_lo = scratch_[k];
        std::nth_element(scratch_.begin(), scratch_.begin() + std::ptrdiff_t(m - 1 - k), scratch_.end());
        const double inner_hi = scratch_[m - 1 - k];
        if (inner_hi - inner_lo < 0.5 * (hi[a] - lo[a])) {
          lo[a] = inner_lo;
          hi[a] = inner_hi;
        }
      }
      total = lay_out(lo, hi, cutoff);
    }
    while (total > cap) {
      total = 1;
      for (int a = 0; a < 3; ++a) {
        if (count_[a] > 1) {
          count_[a] = (count_[a] + 1) / 2;
          size_[a] = size_[a] * 2;
        }
        total *= std::size_t(count_[a]);
      }
    }
    cell_of_.resize(n);
    start_.assign(total + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t c = cell_index(coordinates(xs[0][i], xs[1][i], xs[2][i]));
      cell_of_[i] = static_cast<std::uint32_t>(c);
      ++start_[c + 1];
    }
    for (std::size_t c = 0; c < total; ++c) start_[c + 1] += start_[c];
    items_.resize(n);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  std::array<long, 3> coordinates(double x, double y, double z) const {
    const double v[3] = {x, y, z};
    std::array<long, 3> c{};
    for (int a = 0; a < 3; ++a) {
      c[std::size_t(a)] = graindem::detail::clamped_floor((v[a] - lo_[a]) / size_[a], 0L, count_[a] - 1);
    }
    return c;
  }
  std::size_t cell_index(const std::array<long, 3>& c) const {
    return std::size_t((c[2] * count_[1] + c[1]) * count_[0] + c[0]);
  }
  std::array<long, 3> cell_coordinates(std::size_t cell) const {
    const long c = long(cell);
    return {c % count_[0], (c / count_[0]) % count_[1], c / (count_[0] * count_[1])};
  }

  // Calls f(cell) once for each distinct cell adjacent to (or equal to) c.
  template <class F>
  void for_each_adjacent(const std::array<long, 3>& c, F&& f) const {
    long cand[3][3];
    int nc[3];
    for (int a = 0; a < 3; ++a) {
      nc[a] = 0;
      for (long d = -1; d <= 1; ++d) {
        long k = c[std::size_t(a)] + d;
        if (periodic_[a]) k = (k % count_[a] + count_[a]) % count_[a];
        else if (k < 0 || k >= count_[a]) continue;
        bool seen = false;
        for (int q = 0; q < nc[a]; ++q) seen = seen || cand[a][q] == k;
        if (!seen) cand[a][nc[a]++] = k;
      }
    }
    for (int iz = 0; iz < nc[2]; ++iz)
      for (int iy = 0; iy < nc[1]; ++iy)
        for (int ix = 0; ix < nc[0]; ++ix)
          f(cell_index({cand[0][ix], cand[1][iy], cand[2][iz]}));
  }

  std::size_t cell_count() const { return start_.size() - 1; }
  std::array<long, 3> counts() const { return {count_[0], count_[1], count_[2]}; }
  // Position in cell order of the first particle of `cell` (cell_count() gives the end).
  std::uint32_t first(std::size_t cell) const { return std::uint32_t(start_[cell]); }
  std::uint32_t cell_of(std::size_t i) const { return cell_of_[i]; }
  // Particles of a cell, in increasing index order.
  const std::uint32_t* begin(std::size_t cell) const { return items_.data() + start_[cell]; }
  // (begin(0) lists all particles in cell order)
  const std::uint32_t* end(std::size_t cell) const { return items_.data() + start_[cell + 1]; }

 private:
  // Cells of at least `cutoff` over [lo, hi) on each axis; returns their number.
  std::size_t lay_out(const double lo[3], const double hi[3], double cutoff) {
    std::size_t total = 1;
    for (int a = 0; a < 3; ++a) {
      const double extent = std::max(hi[a] - lo[a], 0.0);
      const long count = graindem::detail::clamped_floor(cutoff > 0 ? extent / cutoff : 1.0, 1L, 1L << 20);
      lo_[a] = lo[a];
      count_[a] = count;
      size_[a] = extent > 0 ? extent / double(count) : 1.0;
      total *= std::size_t(count);
    }
    return total;
  }

  std::vector<double> scratch_;  // coordinates, for the outliers' range
  std::vector<double> strided_;  // strided coordinates made contiguous
  double lo_[3]{}, size_[3]{1, 1, 1};
  long count_[3]{1, 1, 1};
  bool periodic_[3]{};
  std::vector<std::uint32_t> cell_of_, items_;
  std::vector<std::size_t> start_;
};

}  // namespace graindem
