#pragma once
// The particle-particle force loop over a half Verlet list (scalar reference
// path). For each listed pair that overlaps (r^2 < (R_i + R_j)^2, strictly;
// for a law acting beyond touching, each pair it acts on),
// it fills a contact, lets the law add its slots' forces, and applies the
// result to both particles; the pair's history record is loaded before and
// stored after. A driven particle (frozen, piston, tapping floor) is
// infinitely massive in its contacts: m* becomes the other particle's mass.
#include <array>

#include <graindem/contact/contact_builder.hpp>
#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/law_coefficients.hpp>
#include <graindem/contact/kinematics.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>

namespace graindem {

struct pair_force_stats {
  std::size_t contacts = 0;  // overlapping pairs this evaluation
};

// Evaluates every overlapping listed pair and calls visit(i, j, k, c) with
// the evaluated contact (k: the list entry). History records are read from
// `history`; with StoreHistory they are written back, a pair touching for
// the first time getting a record (the force loop), otherwise left as they
// were (sensors measuring contact forces between steps).
template <bool StoreHistory, contact_law_type Law, class History, class Visit>
std::size_t visit_pair_contacts(const particles& p, const verlet_list& list, History& history,
                                const law_coefficients<Law>& coefficients, const Law& law, const domain& d,
                                double dt, bool update_history, Visit&& visit) {
  static_assert(!StoreHistory || !std::is_const_v<History>, "storing history needs a mutable pair_history");
  constexpr std::size_t H = Law::history_size;
  const image_shifts shifts(d);
  const double* x = p[field::x];
  const double* y = p[field::y];
  const double* z = p[field::z];
  const double* vx = p[field::vx];
  const double* vy = p[field::vy];
  const double* vz = p[field::vz];
  const double* wx = p[field::wx];
  const double* wy = p[field::wy];
  const double* wz = p[field::wz];
  const double* rad = p[field::radius];
  const double* mass = p[field::mass];
  const int* type = p.type();
  const motion* mo = p.motion_of();
  constexpr bool reset_history = std::is_same_v<typename Law::lifetime, reset_on_separation>;

  std::size_t contacts = 0;
  const std::size_t n = list.rows();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::size_t j = list.partner(k);
      const vec3d& sh = shifts.shift[list.image(k)];
      const double delx = x[i] - (x[j] + sh.x);
      const double dely = y[i] - (y[j] + sh.y);
      const double delz = z[i] - (z[j] + sh.z);
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radsum = rad[i] + rad[j];
      // (a law acting beyond touching is evaluated within its reach, and
      // decides below whether it acts)
      double reach_sq = radsum * radsum;
      if constexpr (Law::beyond_contact) {
        const double reach = radsum + law.reach(coefficients(type[i], type[j]), rad[i] * rad[j] / radsum);
        reach_sq = reach * reach;
      }
      if (!(rsq < reach_sq)) {
        if constexpr (reset_history && StoreHistory) history.close(k);
        continue;
      }
      const double r = std::sqrt(rsq);
      double meff = mass[i] * mass[j] / (mass[i] + mass[j]);
      if (mo[i] == motion::driven) meff = mass[j];
      if (mo[j] == motion::driven) meff = mass[i];
      contact<double, particle_pair> c;
      build_contact(c, vec3d{delx, dely, delz}, r, radsum - r, rad[i], rad[j], mass[i], mass[j], meff,
                    body_motion<double>{vx[i], vy[i], vz[i], wx[i], wy[i], wz[i]},
                    body_motion<double>{vx[j], vy[j], vz[j], wx[j], wy[j], wz[j]}, dt, update_history);

      std::array<double, H == 0 ? 1 : H> h{};
      for (std::size_t q = 0; q < H; ++q) h[q] = history.value(k, q);
      if constexpr (Law::beyond_contact) {
        if (!law.acts(c, coefficients(type[i], type[j]), h.data())) {
          if constexpr (StoreHistory) history.close(k);
          continue;
        }
      }
      law.apply(c, coefficients(type[i], type[j]), h.data());
      if constexpr (StoreHistory) {
        // the pair counts as touched once it has been evaluated in contact
        const std::uint32_t s = history.open(k);
        for (std::size_t q = 0; q < H; ++q) history.slot_values(q)[s] = h[q];
      }
      ++contacts;
      visit(i, j, std::size_t(k), c);
    }
  }
  return contacts;
}

template <contact_law_type Law>
pair_force_stats compute_pair_forces(particles& p, const verlet_list& list, pair_history& history,
                                     const law_coefficients<Law>& coefficients, const Law& law,
                                     const domain& d, double dt, bool update_history) {
  double* fx = p[field::fx];
  double* fy = p[field::fy];
  double* fz = p[field::fz];
  double* tx = p[field::tx];
  double* ty = p[field::ty];
  double* tz = p[field::tz];
  pair_force_stats stats;
  stats.contacts = visit_pair_contacts<true>(
      p, list, history, coefficients, law, d, dt, update_history,
      [&](std::size_t i, std::size_t j, std::size_t, const contact<double, particle_pair>& c) {
        fx[i] += c.force_i.x;
        fy[i] += c.force_i.y;
        fz[i] += c.force_i.z;
        fx[j] -= c.force_i.x;
        fy[j] -= c.force_i.y;
        fz[j] -= c.force_i.z;
        tx[i] += c.torque_i.x;
        ty[i] += c.torque_i.y;
        tz[i] += c.torque_i.z;
        tx[j] += c.torque_j.x;
        ty[j] += c.torque_j.y;
        tz[j] += c.torque_j.z;
      });
  return stats;
}

}  // namespace graindem
