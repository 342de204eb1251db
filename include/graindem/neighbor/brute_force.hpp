#pragma once
// All pairs within reach, by checking every pair: the reference the Verlet
// list is tested against. O(N^2); for tests and tiny systems only.
#include <algorithm>
#include <cstdint>
#include <vector>

#include <graindem/neighbor/verlet_list.hpp>

namespace graindem {

struct listed_pair {
  std::uint32_t i, j;  // i < j, storage indices
  std::uint8_t image;  // periodic image of j
  friend bool operator==(const listed_pair&, const listed_pair&) = default;
  friend auto operator<=>(const listed_pair&, const listed_pair&) = default;
};

inline std::vector<listed_pair> brute_force_pairs(const particles& p, const domain& d, double skin) {
  std::vector<listed_pair> out;
  const double len[3] = {d.length(0), d.length(1), d.length(2)};
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const vec3d xi = p.position(i), xj = p.position(j);
      int s[3] = {0, 0, 0};
      double del[3] = {xi.x - xj.x, xi.y - xj.y, xi.z - xj.z};
      for (int a = 0; a < 3; ++a)
        if (d.periodic(a)) {
          s[a] = detail::minimum_image(component(xi, a), component(xj, a), len[a]);
          del[a] = component(xi, a) - (component(xj, a) + s[a] * len[a]);
        }
      const double reach = p.radius(i) + p.radius(j) + skin;
      if (del[0] * del[0] + del[1] * del[1] + del[2] * del[2] <= reach * reach)
        out.push_back({std::uint32_t(i), std::uint32_t(j), periodic_image::code(s[0], s[1], s[2])});
    }
  std::sort(out.begin(), out.end());
  return out;
}

// The pairs of a Verlet list in the same form (lower index first, with the
// image of the other), sorted.
inline std::vector<listed_pair> listed_pairs(const verlet_list& list) {
  std::vector<listed_pair> out;
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.partner(k);
      const std::uint8_t c = list.image(k);
      if (i < j) {
        out.push_back({std::uint32_t(i), j, c});
      } else {
        out.push_back({j, std::uint32_t(i),
                       periodic_image::code(-periodic_image::shift(c, 0), -periodic_image::shift(c, 1),
                                            -periodic_image::shift(c, 2))});
      }
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace graindem
