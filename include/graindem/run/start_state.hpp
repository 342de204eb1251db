#pragma once
// Whether a start state is fit to run: the largest overlap between two
// particles, as a fraction of the smaller radius.
//
// A state read from elsewhere (a dump, a data file) can hold pairs that no
// settled bed has: two spheres inserted into one another, a frame written
// mid-collision by another code, coordinates in the wrong units. Hertz
// contact turns an overlap of a large fraction of a radius into a force
// that throws both apart with many times the bed's energy, and the run goes
// on without a word; so the state is measured before the first step, the
// largest overlap reported, and a state beyond a stated fraction refused
// unless the caller allows it.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <graindem/core/domain.hpp>
#include <graindem/core/error.hpp>
#include <graindem/neighbor/kd_tree.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

struct start_overlap {
  double overlap = 0;   // [m] the largest r_i + r_j - |x_i - x_j| (0 when none touch)
  double fraction = 0;  // that overlap over the smaller radius of its pair
  std::int64_t id_i = -1, id_j = -1;  // its pair (-1 when none touch)
  std::size_t overlapping_pairs = 0;  // pairs with any overlap
};

// The pair with the largest overlap fraction; periodic axes by the nearest image.
inline start_overlap largest_start_overlap(const particles& p, const domain& d) {
  start_overlap worst;
  if (p.size() < 2) return worst;
  const sphere_index index(p, d);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const vec3d xi = p.position(i);
    for (std::size_t j : index.overlapping(xi, p.radius(i))) {
      if (j <= i) continue;
      const vec3d xj = p.position(j);
      double del[3] = {xi.x - xj.x, xi.y - xj.y, xi.z - xj.z};
      for (int a = 0; a < 3; ++a)
        if (d.periodic(a)) del[a] -= d.length(a) * std::round(del[a] / d.length(a));
      const double dist = std::sqrt(del[0] * del[0] + del[1] * del[1] + del[2] * del[2]);
      const double overlap = p.radius(i) + p.radius(j) - dist;
      if (!(overlap > 0)) continue;
      ++worst.overlapping_pairs;
      const double fraction = overlap / std::min(p.radius(i), p.radius(j));
      if (fraction > worst.fraction) {
        worst.overlap = overlap;
        worst.fraction = fraction;
        worst.id_i = p.id()[i];
        worst.id_j = p.id()[j];
      }
    }
  }
  return worst;
}

// The report's line: "largest overlap 1.2e-05 m (0.96 % of the smaller
// radius), particles 12 and 40; 3,210 pairs overlap".
inline std::string describe(const start_overlap& s) {
  if (s.id_i < 0) return "no two particles overlap";
  return graindem::message("largest overlap ", s.overlap, " m (", 100 * s.fraction,
                                   " % of the smaller radius), particles ", s.id_i, " and ", s.id_j, "; ",
                                   s.overlapping_pairs, " pairs overlap");
}

// Refuses a state whose largest overlap exceeds `max_fraction` of the
// smaller radius (allow: measure and return only). `how_to_allow` tells
// the user what lets it run anyway (a program's option, say).
inline start_overlap check_start_overlap(const particles& p, const domain& d, double max_fraction, bool allow,
                                         const std::string& how_to_allow = "") {
  if (!(max_fraction >= 0) || !std::isfinite(max_fraction))
    throw configuration_error(graindem::message("start state: the largest overlap allowed, ", max_fraction,
                                                        " of a radius, must be finite and not negative"));
  const start_overlap s = largest_start_overlap(p, d);
  if (!allow && s.fraction > max_fraction)
    throw configuration_error(graindem::message(
        "start state: particles ", s.id_i, " and ", s.id_j, " overlap by ", s.overlap, " m, ", 100 * s.fraction,
        " % of the smaller radius, beyond the ", 100 * max_fraction, " % allowed (", s.overlapping_pairs,
        " pairs overlap); such a state is thrown apart by its first contact forces",
        how_to_allow.empty() ? std::string() : "; " + how_to_allow));
  return s;
}

}  // namespace graindem
