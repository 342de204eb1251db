#pragma once
// The particle-pair force loop, vectorised with xsimd and threaded with
// OpenMP, over the same half Verlet list and history as the scalar reference.
//
// Each thread takes a contiguous range of list rows (and so of particles).
// Phase 1: it picks out the overlapping pairs of its rows and evaluates them
// W at a time (W the SIMD width) with the same slot code as the reference
// loop, storing each contact's force and its torques on both particles side
// by side, in row order.
// Phase 2: it adds to each of its particles first the contacts of the
// particle's own row, then, scanning all contacts in row order, those in
// which the particle is the partner.
//
// Each particle's sum is formed in the same order whatever the thread count,
// so results are bit-identical for any number of threads. Against the
// reference loop only the order of summation differs: the two agree to
// round-off.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <xsimd/xsimd.hpp>

#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/kinematics.hpp>
#include <graindem/contact/pair_forces.hpp>
#include <graindem/core/gather.hpp>
#include <graindem/core/lanes.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>

namespace graindem {

// Scratch space of the vectorised loop, kept between calls so it is not
// reallocated every step.
class pair_workspace {
 public:
  // A contact: its list entry, its two particles, the partner's image code.
  struct contact_ref {
    std::uint32_t entry, i, j, image;
  };
  static constexpr std::size_t record = 9;  // force on i, torque on i, torque on j

  // Thread t's contacts: found(t)[0 .. count(t)). The buffer only grows, so
  // it is not cleared or re-initialised every step.
  std::vector<contact_ref>& found(int t) { return found_[std::size_t(t)]; }
  const std::vector<contact_ref>& found(int t) const { return found_[std::size_t(t)]; }
  std::size_t& count(int t) { return count_[std::size_t(t)]; }
  std::size_t count(int t) const { return count_[std::size_t(t)]; }
  std::vector<std::uint32_t> row_contacts;  // per row: its number of contacts
  std::vector<std::size_t> offset;       // first contact of each thread
  aligned_vector<double> results;        // `record` values per contact, side by side

  void prepare(std::size_t rows, int threads) {
    row_contacts.resize(rows);
    found_.resize(std::size_t(threads));
    count_.resize(std::size_t(threads));
    offset.resize(std::size_t(threads) + 1);
  }

 private:
  std::vector<std::vector<contact_ref>> found_;
  std::vector<std::size_t> count_;
};


// Sets every particle's force and torque to the sum of its pair contacts
// (unlike compute_pair_forces, which adds to them).
template <contact_law_type Law, class B = xsimd::batch<double>>
pair_force_stats compute_pair_forces_simd(particles& p, const verlet_list& list, pair_history& history,
                                          const material_table& materials, const Law& law, const domain& d,
                                          double dt, bool update_history, pair_workspace& work, int threads = 1) {
  using A = typename B::arch_type;
  using I = xsimd::batch<std::int64_t, A>;
  constexpr std::size_t W = B::size;
  constexpr std::size_t H = Law::history_size;
  constexpr std::size_t R = pair_workspace::record;
  static_assert(I::size == W, "[graindem] index and value batches must have the same width");

  const image_shifts shifts(d);
  alignas(storage_alignment) std::array<double, 27> shift_x{}, shift_y{}, shift_z{};
  for (std::size_t c = 0; c < 27; ++c) {
    shift_x[c] = shifts.shift[c].x;
    shift_y[c] = shifts.shift[c].y;
    shift_z[c] = shifts.shift[c].z;
  }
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
  double* f[6] = {p[field::fx], p[field::fy], p[field::fz], p[field::tx], p[field::ty], p[field::tz]};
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
  // pair_history keeps one spare slot past the last entry, for unused lanes
  const std::int64_t spare = std::int64_t(list.pair_count());
  const std::size_t rows = list.rows();
  const int nthreads = thread_count(threads);
  work.prepare(rows, nthreads);
  std::uint32_t* row_contacts = work.row_contacts.data();

  GRAINDEM_OMP(parallel num_threads(nthreads))
  {
    int t = 0, nt = 1;
#if defined(_OPENMP)
    t = omp_get_thread_num();
    nt = omp_get_num_threads();
#endif
    const std::size_t r0 = rows * std::size_t(t) / std::size_t(nt), r1 = rows * std::size_t(t + 1) / std::size_t(nt);

    // ---- phase 1a: the overlapping pairs of this thread's rows, in row order ----
    std::vector<pair_workspace::contact_ref>& found = work.found(t);
    const std::size_t capacity = r1 > r0 ? list.begin(r1) - list.begin(r0) : 0;
    if (found.size() < capacity) found.resize(capacity);
    std::size_t m = 0;
    for (std::size_t i = r0; i < r1; ++i) {
      const std::size_t m0 = m;
      const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = partner[k];
        const std::uint8_t code = image[k];
        const double dx = xi - (x[j] + shift_x[code]), dy = yi - (y[j] + shift_y[code]),
                     dz = zi - (z[j] + shift_z[code]);
        const double radsum = ri + rad[j];
        const bool hit = dx * dx + dy * dy + dz * dz < radsum * radsum;
        found[m] = {k, std::uint32_t(i), j, code};  // kept only if it is a contact
        m += hit;
        if constexpr (std::is_same_v<typename Law::lifetime, reset_on_separation>) {
          if (!hit && touched[k]) {
            for (std::size_t c = 0; c < H; ++c) hist[c][k] = 0.0;
          }
          touched[k] = hit;
        } else {
          touched[k] |= std::uint8_t(hit);
        }
      }
      row_contacts[i] = std::uint32_t(m - m0);
    }
    work.count(t) = m;
    GRAINDEM_OMP(barrier)
    GRAINDEM_OMP(single)
    {
      work.offset[0] = 0;
      for (int q = 0; q < nt; ++q) work.offset[std::size_t(q) + 1] = work.offset[std::size_t(q)] + work.count(q);
      work.results.resize(work.offset[std::size_t(nt)] * R);
    }
    // ---- phase 1b: evaluate them, W at a time ----
    const std::size_t base = work.offset[std::size_t(t)];
    double* results = work.results.data();
    {
      alignas(storage_alignment) std::array<std::int64_t, W> ke{}, ki{}, kj{}, kc{}, ks{};
      alignas(storage_alignment) std::array<double, W> di{}, dj{};
      alignas(storage_alignment) std::array<std::array<double, W>, R> out{};
      for (std::size_t c0 = 0; c0 < m; c0 += W) {
        const std::size_t used = std::min(W, m - c0);
        for (std::size_t l = 0; l < W; ++l) {
          // unused lanes repeat the last contact and store its history to the spare slot
          const pair_workspace::contact_ref& fr = found[c0 + std::min(l, used - 1)];
          ke[l] = fr.entry;
          ks[l] = l < used ? std::int64_t(fr.entry) : spare;
          ki[l] = fr.i;
          kj[l] = fr.j;
          kc[l] = fr.image;
          di[l] = mo[fr.i] == motion::driven ? 1.0 : 0.0;
          dj[l] = mo[fr.j] == motion::driven ? 1.0 : 0.0;
        }
        const I e = I::load_aligned(ke.data()), ii = I::load_aligned(ki.data()), jj = I::load_aligned(kj.data());
        const I code = I::load_aligned(kc.data()), store = I::load_aligned(ks.data());
        auto gi = [&](const double* a) { return detail::gather<B>(a, ii); };
        auto gj = [&](const double* a) { return detail::gather<B>(a, jj); };
        contact<B, particle_pair> c;
        c.dt = dt;
        c.update_history = update_history;
        c.delta = {gi(x) - (gj(x) + detail::gather<B>(shift_x.data(), code)),
                   gi(y) - (gj(y) + detail::gather<B>(shift_y.data(), code)),
                   gi(z) - (gj(z) + detail::gather<B>(shift_z.data(), code))};
        const B rsq = c.delta.x * c.delta.x + c.delta.y * c.delta.y + c.delta.z * c.delta.z;
        const B ri = gi(rad), rj = gj(rad), mi = gi(mass), mj = gj(mass);
        c.r = lanes::sqrt(rsq);
        c.rinv = B(1.0) / c.r;
        c.en = {c.delta.x * c.rinv, c.delta.y * c.rinv, c.delta.z * c.rinv};
        c.deltan = (ri + rj) - c.r;
        c.radi = ri;
        c.radj = rj;
        c.reff = ri * rj / (ri + rj);
        c.mi = mi;
        c.mj = mj;
        const B meff = mi * mj / (mi + mj);
        c.meff = lanes::select(B::load_aligned(dj.data()) != B(0.0), mi,
                               lanes::select(B::load_aligned(di.data()) != B(0.0), mj, meff));
        c.omega_i = {gi(wx), gi(wy), gi(wz)};
        c.omega_j = {gj(wx), gj(wy), gj(wz)};
        contact_kinematics(c, vec3<B>{gi(vx), gi(vy), gi(vz)}, vec3<B>{gj(vx), gj(vy), gj(vz)});
        std::array<B, H == 0 ? 1 : H> h{};
        for (std::size_t q = 0; q < H; ++q) h[q] = detail::gather<B>(hist[q], e);
        if (one_type) {
          law.apply(c, broadcast, h.data());
        } else {
          alignas(storage_alignment) std::array<std::array<double, W>, 7> v;
          for (std::size_t l = 0; l < W; ++l) {
            const pair_coefficients<>& k = materials.coefficients(type[ki[l]], type[kj[l]]);
            v[0][l] = k.youngs_effective;
            v[1][l] = k.shear_effective;
            v[2][l] = k.beta;
            v[3][l] = k.friction;
            v[4][l] = k.rolling_friction;
            v[5][l] = k.rolling_damping;
            v[6][l] = k.cohesion_energy_density;
          }
          const pair_coefficients<B> k{B::load_aligned(v[0].data()), B::load_aligned(v[1].data()),
                                       B::load_aligned(v[2].data()), B::load_aligned(v[3].data()),
                                       B::load_aligned(v[4].data()), B::load_aligned(v[5].data()),
                                       B::load_aligned(v[6].data())};
          law.apply(c, k, h.data());
        }
        for (std::size_t q = 0; q < H; ++q) detail::scatter(h[q], hist[q], store);
        const B* values[R] = {&c.force_i.x, &c.force_i.y, &c.force_i.z, &c.torque_i.x, &c.torque_i.y,
                              &c.torque_i.z, &c.torque_j.x, &c.torque_j.y, &c.torque_j.z};
        for (std::size_t q = 0; q < R; ++q) values[q]->store_aligned(out[q].data());
        for (std::size_t l = 0; l < used; ++l)
          for (std::size_t q = 0; q < R; ++q) results[(base + c0 + l) * R + q] = out[q][l];
      }
    }
    GRAINDEM_OMP(barrier)

    // ---- phase 2a: each particle of this thread, the contacts of its own row ----
    // (this sets the force and torque, so they need no clearing beforehand)
    for (std::size_t i = r0, c = base; i < r1; ++i) {
      double s[6] = {0, 0, 0, 0, 0, 0};
      for (const std::size_t end = c + row_contacts[i]; c < end; ++c)
        for (int a = 0; a < 6; ++a) s[a] += results[c * R + std::size_t(a)];
      for (int a = 0; a < 6; ++a) f[a][i] = s[a];
    }
    // ---- phase 2b: then, in row order, the contacts in which it is the partner ----
    for (int q = 0; q < nt; ++q) {
      const std::vector<pair_workspace::contact_ref>& all = work.found(q);
      const std::size_t b = work.offset[std::size_t(q)], total = work.count(q);
      for (std::size_t c = 0; c < total; ++c) {
        const std::size_t j = all[c].j;
        if (j < r0 || j >= r1) continue;
        const double* r = results + (b + c) * R;
        f[0][j] -= r[0];
        f[1][j] -= r[1];
        f[2][j] -= r[2];
        f[3][j] += r[6];
        f[4][j] += r[7];
        f[5][j] += r[8];
      }
    }
  }
  return {work.offset[std::size_t(nthreads)]};
}

}  // namespace graindem
