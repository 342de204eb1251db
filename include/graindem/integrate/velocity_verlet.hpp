#pragma once
// Velocity Verlet in the order of LIGGGHTS/LAMMPS `fix nve/sphere`:
//   initial: v += dt/2 f/m;  x += dt v;  w += dt/2 tau/I
//   (forces are then evaluated at x(t+dt) with the half-step velocities)
//   final:   v += dt/2 f/m;  w += dt/2 tau/I
// with I = 0.4 m R^2. Driven particles are skipped (their motion is
// prescribed), and so are held ones (left out of the integration).
#include <cmath>

#include <xsimd/xsimd.hpp>

#include <graindem/core/parallel.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

namespace detail {
// One half kick of v and w for particle i, evaluated as nve/sphere does.
inline void half_kick(particles& p, std::size_t i, double dtf) {
  const double dtfm = dtf / p[field::mass][i];
  p[field::vx][i] += dtfm * p[field::fx][i];
  p[field::vy][i] += dtfm * p[field::fy][i];
  p[field::vz][i] += dtfm * p[field::fz][i];
}
inline void half_kick_rotation(particles& p, std::size_t i, double dtf) {
  const double dtfrotate = dtf / 0.4;
  const double r = p[field::radius][i];
  const double dtirotate = dtfrotate / (r * r * p[field::mass][i]);
  p[field::wx][i] += dtirotate * p[field::tx][i];
  p[field::wy][i] += dtirotate * p[field::ty][i];
  p[field::wz][i] += dtirotate * p[field::tz][i];
}
inline void drift(particles& p, std::size_t i, double dt) {
  p[field::x][i] += dt * p[field::vx][i];
  p[field::y][i] += dt * p[field::vy][i];
  p[field::z][i] += dt * p[field::vz][i];
}
}  // namespace detail

namespace detail {

// One half kick (and, in the first half, the drift) for the particles
// [begin, end), a SIMD batch at a time: the same operations in the same order
// as the scalar helpers above, so results are identical; driven and held
// particles keep their values.
template <bool Drift>
void verlet_batch(particles& p, std::size_t begin, std::size_t end, double dt) {
  using B = xsimd::batch<double>;
  constexpr std::size_t W = B::size;
  const double dtf = 0.5 * dt;
  const double dtfrotate = dtf / 0.4;
  double* v[3] = {p[field::vx], p[field::vy], p[field::vz]};
  double* w[3] = {p[field::wx], p[field::wy], p[field::wz]};
  double* x[3] = {p[field::x], p[field::y], p[field::z]};
  const double* f[3] = {p[field::fx], p[field::fy], p[field::fz]};
  const double* t[3] = {p[field::tx], p[field::ty], p[field::tz]};
  const double* m = p[field::mass];
  const double* r = p[field::radius];
  const motion* mo = p.motion_of();
  alignas(storage_alignment) double keep[W];
  for (std::size_t i = begin; i < end; i += W) {
    for (std::size_t l = 0; l < W; ++l) keep[l] = mo[i + l] != motion::integrated ? 1.0 : 0.0;
    const auto skip = B::load_aligned(keep) != B(0.0);  // driven or held
    const B mass = B::load_aligned(m + i), rad = B::load_aligned(r + i);
    const B dtfm = B(dtf) / mass;
    const B dtirotate = B(dtfrotate) / (rad * rad * mass);
    for (int a = 0; a < 3; ++a) {
      const B v0 = B::load_aligned(v[a] + i);
      const B v1 = xsimd::select(skip, v0, v0 + dtfm * B::load_aligned(f[a] + i));
      v1.store_aligned(v[a] + i);
      if constexpr (Drift) {
        const B x0 = B::load_aligned(x[a] + i);
        xsimd::select(skip, x0, x0 + B(dt) * v1).store_aligned(x[a] + i);
      }
    }
    for (int a = 0; a < 3; ++a) {
      const B w0 = B::load_aligned(w[a] + i);
      xsimd::select(skip, w0, w0 + dtirotate * B::load_aligned(t[a] + i)).store_aligned(w[a] + i);
    }
  }
}

// Splits the padded particle range into SIMD-aligned chunks, one per thread.
template <bool Drift>
void verlet_all(particles& p, double dt, int threads) {
  constexpr std::size_t W = xsimd::batch<double>::size;
  static_assert(particles::pad % W == 0, "[graindem] particle padding must be a multiple of the SIMD width");
  const std::size_t blocks = p.padded_size() / W;
  const int nt = thread_count(threads);
  GRAINDEM_OMP(parallel num_threads(nt))
  {
    const auto [t, n] = this_thread();
    const std::size_t b0 = blocks * std::size_t(t) / std::size_t(n), b1 = blocks * std::size_t(t + 1) / std::size_t(n);
    verlet_batch<Drift>(p, b0 * W, b1 * W, dt);
  }
}

}  // namespace detail

struct velocity_verlet {
  void initial_integrate(particles& p, double dt, int threads = 1) { detail::verlet_all<true>(p, dt, threads); }
  void final_integrate(particles& p, double dt, int threads = 1) { detail::verlet_all<false>(p, dt, threads); }
  // The same for the particles [begin, end), both multiples of particles::pad
  // (end may be padded_size()): see range_integrator.
  void initial_integrate_range(particles& p, double dt, std::size_t begin, std::size_t end) const {
    detail::verlet_batch<true>(p, begin, end, dt);
  }
  void final_integrate_range(particles& p, double dt, std::size_t begin, std::size_t end) const {
    detail::verlet_batch<false>(p, begin, end, dt);
  }
};

// Velocity Verlet that caps each particle's displacement per step, for bed
// preparation (as LAMMPS `fix nve/limit`): after each half kick a speed above
// max_displacement/dt is scaled down to it. Freshly inserted or overlapping
// packings then relax instead of exploding. The number of cappings is counted.
struct limited_velocity_verlet {
  double max_displacement = 0.0;  // [m] per step
  std::size_t limited = 0;        // cappings since construction

  void initial_integrate(particles& p, double dt, int threads = 1) {
    check(dt);
    const double dtf = 0.5 * dt;
    const motion* mo = p.motion_of();
    const long n = long(p.size());
    std::size_t count = 0;
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static) reduction(+ : count))
    for (long q = 0; q < n; ++q) {
      const std::size_t i = std::size_t(q);
      if (mo[i] != motion::integrated) continue;
      detail::half_kick(p, i, dtf);
      count += limit(p, i, dt);
      detail::drift(p, i, dt);
      detail::half_kick_rotation(p, i, dtf);
    }
    limited += count;
  }
  void final_integrate(particles& p, double dt, int threads = 1) {
    const double dtf = 0.5 * dt;
    const motion* mo = p.motion_of();
    const long n = long(p.size());
    std::size_t count = 0;
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static) reduction(+ : count))
    for (long q = 0; q < n; ++q) {
      const std::size_t i = std::size_t(q);
      if (mo[i] != motion::integrated) continue;
      detail::half_kick(p, i, dtf);
      count += limit(p, i, dt);
      detail::half_kick_rotation(p, i, dtf);
    }
    limited += count;
  }

 private:
  void check(double) const {
    if (!(max_displacement > 0) || !std::isfinite(max_displacement))
      throw configuration_error(message("limited_velocity_verlet: max_displacement ",
                                                max_displacement, " m must be positive and finite"));
  }
  // Caps particle i's speed; returns 1 if it had to.
  std::size_t limit(particles& p, std::size_t i, double dt) const {
    const double vlimit = max_displacement / dt;
    const double vsq = p[field::vx][i] * p[field::vx][i] + p[field::vy][i] * p[field::vy][i] +
                       p[field::vz][i] * p[field::vz][i];
    if (!(vsq > vlimit * vlimit)) return 0;
    const double scale = std::sqrt(vlimit * vlimit / vsq);
    p[field::vx][i] *= scale;
    p[field::vy][i] *= scale;
    p[field::vz][i] *= scale;
    return 1;
  }
};

template <class I>
concept integrator = requires(I i, particles& p, double dt) {
  i.initial_integrate(p, dt);
  i.final_integrate(p, dt);
};

// An integrator whose two halves are particle by particle and can be done a
// range of particles at a time, ranges aligned to particles::pad, with the
// same result as the whole: a step then moves each thread's particles in the
// same pass that checks their displacement, and kicks them right after their
// forces are summed, instead of separate parallel loops.
template <class I>
concept range_integrator = integrator<I> && requires(I i, particles& p, double dt, std::size_t b) {
  i.initial_integrate_range(p, dt, b, b);
  i.final_integrate_range(p, dt, b, b);
};

}  // namespace graindem
