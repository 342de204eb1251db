#pragma once
// The particle-pair force loop over a full Verlet list, vectorised with xsimd
// and threaded with OpenMP.
//
// Each row (one particle i and all its partners) is handled on its own: the
// overlapping partners are picked out, then evaluated W at a time (W the
// width of the SIMD batch) by the same slot code as the scalar reference loop,
// and the forces and torques on i are summed in registers and added to i
// alone. No particle is written by two rows, so rows run on any number of
// threads without atomics and each particle's sum is formed in the same order
// whatever the thread count: results are bit-identical for any number of
// threads. Every pair is evaluated from both sides. Both sides see exactly
// negated inputs, so their history records stay exact negatives of each other,
// except for round-off where a pair crosses a periodic boundary (each side
// adds the box length to the other's coordinate, as LIGGGHTS' two ghost copies
// do) and in the rolling inertia of unequal spheres.
//
// Compared with the scalar half-list loop (the LIGGGHTS-exact reference) only
// the order of summation differs, so the two agree to round-off.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <xsimd/xsimd.hpp>

#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/kinematics.hpp>
#include <graindem/contact/pair_forces.hpp>
#include <graindem/core/lanes.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>

namespace graindem {

namespace detail {

// Loads lane values v[idx[l]] into a batch (a software gather: portable, and
// as fast as hardware gathers for this access pattern).
template <class B, class Get>
B gather(const std::uint32_t* idx, Get get) {
  alignas(storage_alignment) std::array<double, B::size> tmp;
  for (std::size_t l = 0; l < B::size; ++l) tmp[l] = get(idx[l]);
  return B::load_aligned(tmp.data());
}

template <class B>
double lane_sum(const B& b) {
  return xsimd::hadd(b);
}

}  // namespace detail

template <contact_law_type Law, class B = xsimd::batch<double>>
pair_force_stats compute_pair_forces_rows(particles& p, const verlet_list& list, pair_history& history,
                                          const material_table& materials, const Law& law, const domain& d,
                                          double dt, bool update_history, int threads = 1) {
  if (list.kind() != list_kind::full)
    throw configuration_error(detail::message("compute_pair_forces_rows needs a full neighbour list"));
  constexpr std::size_t W = B::size;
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
  double* fx = p[field::fx];
  double* fy = p[field::fy];
  double* fz = p[field::fz];
  double* tx = p[field::tx];
  double* ty = p[field::ty];
  double* tz = p[field::tz];
  const int* type = p.type();
  const motion* mo = p.motion_of();
  std::array<double*, H == 0 ? 1 : H> hist{};
  for (std::size_t c = 0; c < H; ++c) hist[c] = history.component(c);
  std::uint8_t* touched = history.touched();
  const std::uint32_t* partner = list.partners();
  const std::uint8_t* image = list.images();
  const bool one_type = materials.type_count() == 1;
  const pair_coefficients<>& k11 = materials.coefficients(1, 1);
  const pair_coefficients<B> broadcast{B(k11.youngs_effective), B(k11.shear_effective), B(k11.beta),
                                       B(k11.friction), B(k11.rolling_friction), B(k11.rolling_damping),
                                       B(k11.cohesion_energy_density)};
  std::size_t longest = 0;
  for (std::size_t i = 0; i < list.rows(); ++i) longest = std::max<std::size_t>(longest, list.end(i) - list.begin(i));

  const long n = long(list.rows());
  std::size_t contacts = 0;
  GRAINDEM_OMP(parallel num_threads(thread_count(threads)) reduction(+ : contacts))
  {
    std::vector<std::uint32_t> entries(longest + W);  // list entries of the row's contacts
    std::vector<std::uint32_t> js(longest + W);       // and their partners
    GRAINDEM_OMP(for schedule(static))
    for (long ii = 0; ii < n; ++ii) {
      const std::size_t i = std::size_t(ii);
      // the overlapping partners of i
      std::size_t m = 0;
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::size_t j = partner[k];
        const vec3d& sh = shifts.shift[image[k]];
        const double dx = x[i] - (x[j] + sh.x), dy = y[i] - (y[j] + sh.y), dz = z[i] - (z[j] + sh.z);
        const double radsum = rad[i] + rad[j];
        if (dx * dx + dy * dy + dz * dz < radsum * radsum) {
          entries[m] = k;
          js[m] = std::uint32_t(j);
          ++m;
        } else if constexpr (std::is_same_v<typename Law::lifetime, reset_on_separation>) {
          if (touched[k]) {
            for (std::size_t c = 0; c < H; ++c) hist[c][k] = 0.0;
            touched[k] = 0;
          }
        }
      }
      if (m == 0) continue;
      contacts += m;
      // pad the last batch with copies of the first contact, masked out below
      for (std::size_t q = m; q < (m + W - 1) / W * W; ++q) {
        entries[q] = entries[0];
        js[q] = js[0];
      }
      const B xi(x[i]), yi(y[i]), zi(z[i]);
      const vec3<B> vi{B(vx[i]), B(vy[i]), B(vz[i])};
      const vec3<B> omega_i{B(wx[i]), B(wy[i]), B(wz[i])};
      const B ri(rad[i]), mi(mass[i]);
      const bool driven_i = mo[i] == motion::driven;
      vec3<B> force{}, torque{};
      for (std::size_t b = 0; b < m; b += W) {
        const std::uint32_t* e = entries.data() + b;
        const std::uint32_t* jl = js.data() + b;
        alignas(storage_alignment) std::array<double, W> valid_lanes;
        for (std::size_t l = 0; l < W; ++l) valid_lanes[l] = b + l < m ? 1.0 : 0.0;
        const auto valid = B::load_aligned(valid_lanes.data()) != B(0.0);

        contact<B, particle_pair> c;
        c.dt = dt;
        c.update_history = update_history;
        const B sx = detail::gather<B>(e, [&](std::uint32_t k) { return shifts.shift[image[k]].x; });
        const B sy = detail::gather<B>(e, [&](std::uint32_t k) { return shifts.shift[image[k]].y; });
        const B sz = detail::gather<B>(e, [&](std::uint32_t k) { return shifts.shift[image[k]].z; });
        const B xj = detail::gather<B>(jl, [&](std::uint32_t j) { return x[j]; });
        const B yj = detail::gather<B>(jl, [&](std::uint32_t j) { return y[j]; });
        const B zj = detail::gather<B>(jl, [&](std::uint32_t j) { return z[j]; });
        const B rj = detail::gather<B>(jl, [&](std::uint32_t j) { return rad[j]; });
        const B mj = detail::gather<B>(jl, [&](std::uint32_t j) { return mass[j]; });
        c.delta = {xi - (xj + sx), yi - (yj + sy), zi - (zj + sz)};
        const B rsq = c.delta.x * c.delta.x + c.delta.y * c.delta.y + c.delta.z * c.delta.z;
        const B radsum = ri + rj;
        c.r = lanes::sqrt(rsq);
        c.rinv = B(1.0) / c.r;
        c.en = {c.delta.x * c.rinv, c.delta.y * c.rinv, c.delta.z * c.rinv};
        c.deltan = radsum - c.r;
        c.radi = ri;
        c.radj = rj;
        c.reff = ri * rj / (ri + rj);
        c.mi = mi;
        c.mj = mj;
        B meff = mi * mj / (mi + mj);
        if (driven_i) meff = mj;
        const B driven_j = detail::gather<B>(jl, [&](std::uint32_t j) { return mo[j] == motion::driven ? 1.0 : 0.0; });
        c.meff = lanes::select(driven_j != B(0.0), mi, meff);
        c.omega_i = omega_i;
        c.omega_j = {detail::gather<B>(jl, [&](std::uint32_t j) { return wx[j]; }),
                     detail::gather<B>(jl, [&](std::uint32_t j) { return wy[j]; }),
                     detail::gather<B>(jl, [&](std::uint32_t j) { return wz[j]; })};
        const vec3<B> vj{detail::gather<B>(jl, [&](std::uint32_t j) { return vx[j]; }),
                         detail::gather<B>(jl, [&](std::uint32_t j) { return vy[j]; }),
                         detail::gather<B>(jl, [&](std::uint32_t j) { return vz[j]; })};
        contact_kinematics(c, vi, vj);

        std::array<B, H == 0 ? 1 : H> h{};
        for (std::size_t q = 0; q < H; ++q) h[q] = detail::gather<B>(e, [&](std::uint32_t k) { return hist[q][k]; });
        if (one_type) {
          law.apply(c, broadcast, h.data());
        } else {
          auto coef = [&](auto member) {
            return detail::gather<B>(jl, [&](std::uint32_t j) { return materials.coefficients(type[i], type[j]).*member; });
          };
          const pair_coefficients<B> k{coef(&pair_coefficients<>::youngs_effective),
                                       coef(&pair_coefficients<>::shear_effective), coef(&pair_coefficients<>::beta),
                                       coef(&pair_coefficients<>::friction),
                                       coef(&pair_coefficients<>::rolling_friction),
                                       coef(&pair_coefficients<>::rolling_damping),
                                       coef(&pair_coefficients<>::cohesion_energy_density)};
          law.apply(c, k, h.data());
        }
        const B zero(0.0);
        force += vec3<B>{lanes::select(valid, c.force_i.x, zero), lanes::select(valid, c.force_i.y, zero),
                         lanes::select(valid, c.force_i.z, zero)};
        torque += vec3<B>{lanes::select(valid, c.torque_i.x, zero), lanes::select(valid, c.torque_i.y, zero),
                          lanes::select(valid, c.torque_i.z, zero)};
        if constexpr (H > 0) {
          alignas(storage_alignment) std::array<double, W> out;
          for (std::size_t q = 0; q < H; ++q) {
            h[q].store_aligned(out.data());
            for (std::size_t l = 0; l < W && b + l < m; ++l) hist[q][e[l]] = out[l];
          }
        }
        for (std::size_t l = 0; l < W && b + l < m; ++l) touched[e[l]] = 1;
      }
      fx[i] += detail::lane_sum(force.x);
      fy[i] += detail::lane_sum(force.y);
      fz[i] += detail::lane_sum(force.z);
      tx[i] += detail::lane_sum(torque.x);
      ty[i] += detail::lane_sum(torque.y);
      tz[i] += detail::lane_sum(torque.z);
    }
  }
  return {contacts / 2};
}

}  // namespace graindem
