#pragma once
// Velocity Verlet in the order of LIGGGHTS/LAMMPS `fix nve/sphere`:
//   initial: v += dt/2 f/m;  x += dt v;  w += dt/2 tau/I
//   (forces are then evaluated at x(t+dt) with the half-step velocities)
//   final:   v += dt/2 f/m;  w += dt/2 tau/I
// with I = 0.4 m R^2. Driven particles are skipped: their motion is prescribed.
#include <cmath>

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

struct velocity_verlet {
  void initial_integrate(particles& p, double dt, int threads = 1) {
    const double dtf = 0.5 * dt;
    const motion* mo = p.motion_of();
    const long n = long(p.size());
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static))
    for (long q = 0; q < n; ++q) {
      const std::size_t i = std::size_t(q);
      if (mo[i] == motion::driven) continue;
      detail::half_kick(p, i, dtf);
      detail::drift(p, i, dt);
      detail::half_kick_rotation(p, i, dtf);
    }
  }
  void final_integrate(particles& p, double dt, int threads = 1) {
    const double dtf = 0.5 * dt;
    const motion* mo = p.motion_of();
    const long n = long(p.size());
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(static))
    for (long q = 0; q < n; ++q) {
      const std::size_t i = std::size_t(q);
      if (mo[i] == motion::driven) continue;
      detail::half_kick(p, i, dtf);
      detail::half_kick_rotation(p, i, dtf);
    }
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
      if (mo[i] == motion::driven) continue;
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
      if (mo[i] == motion::driven) continue;
      detail::half_kick(p, i, dtf);
      count += limit(p, i, dt);
      detail::half_kick_rotation(p, i, dtf);
    }
    limited += count;
  }

 private:
  void check(double) const {
    if (!(max_displacement > 0) || !std::isfinite(max_displacement))
      throw configuration_error(detail::message("limited_velocity_verlet: max_displacement ",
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

}  // namespace graindem
