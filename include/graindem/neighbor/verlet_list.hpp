#pragma once
// Verlet list with the periodic image of each partner. Pairs are listed when
// their surfaces are within `skin` of each other (r <= R_i + R_j + skin), and
// the list is rebuilt once any particle has moved more than skin/2 since the
// last build, the LAMMPS rule (`neigh_modify delay 0 every 1 check yes`).
//  half: each pair once, in the row of its lower index (LIGGGHTS' newton off
//        list; the scalar reference force loop);
//  full: each pair in both rows, so a row holds all of a particle's partners
//        and a force loop over rows writes only to its own particle (the SIMD
//        and threaded force loop).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <graindem/boundary/domain.hpp>
#include <graindem/neighbor/cell_grid.hpp>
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

enum class list_kind { half, full };

class verlet_list {
 public:
  // Builds the list for wrapped positions (inside [lo, hi) on periodic axes).
  void build(const particles& p, const domain& d, double skin, list_kind kind = list_kind::half) {
    const std::size_t n = p.size();
    skin_ = skin;
    kind_ = kind;
    const bool full = kind == list_kind::full;
    const double max_radius = p.max_radius();
    cutoff_ = 2 * max_radius + skin;
    for (int a = 0; a < 3; ++a)
      if (d.periodic(a) && n > 1 && d.length(a) < 2 * cutoff_)
        throw configuration_error(detail::message(
            "periodic axis ", "xyz"[a], " has length ", d.length(a),
            " m, less than twice the neighbour cutoff ", cutoff_,
            " m (largest diameter plus skin): a particle would meet two images of another"));
    grid_.build(p, d, cutoff_);
    const double* x = p[field::x];
    const double* y = p[field::y];
    const double* z = p[field::z];
    const double* rad = p[field::radius];
    const double len[3] = {d.length(0), d.length(1), d.length(2)};
    const bool per[3] = {d.periodic(0), d.periodic(1), d.periodic(2)};

    offset_.assign(n + 1, 0);
    partner_.clear();
    image_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      offset_[i] = static_cast<std::uint32_t>(partner_.size());
      const auto ci = grid_.cell_coordinates(grid_.cell_of(i));
      grid_.for_each_adjacent(ci, [&](std::size_t cell) {
        for (const std::uint32_t* it = grid_.begin(cell); it != grid_.end(cell); ++it) {
          const std::size_t j = *it;
          if (full ? j == i : j <= i) continue;
          int s[3] = {0, 0, 0};
          for (int a = 0; a < 3; ++a)
            if (per[a]) s[a] = detail::minimum_image(a == 0 ? x[i] : a == 1 ? y[i] : z[i],
                                                    a == 0 ? x[j] : a == 1 ? y[j] : z[j], len[a]);
          const double dx = x[i] - (x[j] + s[0] * (per[0] ? len[0] : 0.0));
          const double dy = y[i] - (y[j] + s[1] * (per[1] ? len[1] : 0.0));
          const double dz = z[i] - (z[j] + s[2] * (per[2] ? len[2] : 0.0));
          const double rsq = dx * dx + dy * dy + dz * dz;
          const double reach = rad[i] + rad[j] + skin;
          if (rsq <= reach * reach) {
            partner_.push_back(static_cast<std::uint32_t>(j));
            image_.push_back(periodic_image::code(s[0], s[1], s[2]));
          }
        }
      });
    }
    offset_[n] = static_cast<std::uint32_t>(partner_.size());
    hold_.assign(3 * n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      hold_[3 * i] = x[i];
      hold_[3 * i + 1] = y[i];
      hold_[3 * i + 2] = z[i];
    }
    ++builds_;
  }

  // True once some particle has moved more than skin/2 since the last build.
  bool needs_rebuild(const particles& p) const {
    const std::size_t n = p.size();
    if (n * 3 != hold_.size()) return true;
    const double trigger = 0.25 * skin_ * skin_;
    const double* x = p[field::x];
    const double* y = p[field::y];
    const double* z = p[field::z];
    bool flag = false;
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = x[i] - hold_[3 * i];
      const double dy = y[i] - hold_[3 * i + 1];
      const double dz = z[i] - hold_[3 * i + 2];
      flag |= dx * dx + dy * dy + dz * dz > trigger;
    }
    return flag;
  }

  std::size_t rows() const { return offset_.empty() ? 0 : offset_.size() - 1; }
  list_kind kind() const { return kind_; }
  std::size_t pair_count() const { return partner_.size(); }
  std::uint32_t begin(std::size_t i) const { return offset_[i]; }
  std::uint32_t end(std::size_t i) const { return offset_[i + 1]; }
  std::uint32_t partner(std::size_t k) const { return partner_[k]; }
  std::uint8_t image(std::size_t k) const { return image_[k]; }
  const std::uint32_t* partners() const { return partner_.data(); }
  const std::uint8_t* images() const { return image_.data(); }
  double skin() const { return skin_; }
  double cutoff() const { return cutoff_; }
  std::size_t build_count() const { return builds_; }
  const cell_grid& grid() const { return grid_; }

 private:
  double skin_ = 0, cutoff_ = 0;
  list_kind kind_ = list_kind::half;
  std::vector<std::uint32_t> offset_, partner_;
  std::vector<std::uint8_t> image_;
  std::vector<double> hold_;
  cell_grid grid_;
  std::size_t builds_ = 0;
};

}  // namespace graindem
