#pragma once
// Settling a poured bed (the paper's procedure): run under gravity, setting
// every particle's velocity and spin to zero every `zero_every` seconds,
// until the mean magnitude of the net force per particle (contacts, walls
// and gravity, as LIGGGHTS' f) falls below `threshold`, or `time_limit`
// has passed. Driven and held particles, which cannot move, are left out of
// the criterion; held ones are zeroed with the rest. The criterion is
// sampled at each zeroing and returned, so the approach to rest can be
// inspected and plotted. Under a distributed
// decomposition the criterion is the whole bed's, the same on every process.
#include <cmath>
#include <cstdint>
#include <vector>

#include <graindem/core/error.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

struct settle_params {
  double zero_every = 0.025;  // [s] velocities set to zero this often
  double threshold = 1e-11;   // [N] mean |f| per particle that counts as settled
  double time_limit = 5.0;    // [s] of simulated time at most
  std::uint32_t ignore = 0;   // groups left out of the criterion (e.g. a frozen floor)
};

struct settle_sample {
  double time;              // [s]
  double mean_force;        // [N] mean |f| over the particles considered
  double max_force;         // [N]
  double kinetic_energy;    // [J] removed by this zeroing
};

struct settle_result {
  bool settled = false;     // reached the threshold (else the time limit)
  double elapsed = 0;       // [s] simulated
  std::vector<settle_sample> history;
};

namespace detail {
// Over the particles [0, count) (a distributed run's owned ones); the mean
// is left as a sum, with the count.
inline settle_sample force_sums(const particles& p, std::size_t count, std::uint32_t ignore, double t,
                                std::size_t& n) {
  settle_sample s{t, 0, 0, 0};
  n = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (p.groups()[i] & ignore || !p.integrated(i)) continue;
    const vec3d f = p.force(i);
    const double m = std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
    s.mean_force += m;
    s.max_force = std::max(s.max_force, m);
    const vec3d v = p.velocity(i), w = p.angular_velocity(i);
    s.kinetic_energy += 0.5 * p.mass(i) * (v.x * v.x + v.y * v.y + v.z * v.z) +
                        0.5 * sphere_inertia(p.mass(i), p.radius(i)) * (w.x * w.x + w.y * w.y + w.z * w.z);
    ++n;
  }
  return s;
}
inline settle_sample force_sample(const particles& p, std::uint32_t ignore, double t) {
  std::size_t n = 0;
  settle_sample s = force_sums(p, p.size(), ignore, t, n);
  if (n) s.mean_force /= double(n);
  return s;
}
// The criterion over the whole bed: under a distributed decomposition the
// sums, counts and largest force of every process.
template <class Sim>
settle_sample force_sample(const Sim& sim, std::uint32_t ignore) {
  std::size_t n = 0;
  settle_sample s = force_sums(sim.state(), sim.share_count(), ignore, sim.time(), n);
  std::vector<double> sums{s.mean_force, s.kinetic_energy, double(n)};
  sim.decomposition().sum_in_place(sums);
  s.mean_force = sums[2] > 0 ? sums[0] / sums[2] : 0.0;
  s.kinetic_energy = sums[1];
  s.max_force = sim.decomposition().max(s.max_force);
  return s;
}
}  // namespace detail

// How settled the bed is now, by the settling criterion: the mean and
// largest net force per integrated particle (groups in `ignore` left out)
// and its kinetic energy; the whole bed's under a distributed decomposition.
template <class Sim>
settle_sample rest_level(const Sim& sim, std::uint32_t ignore = 0) {
  return detail::force_sample(sim, ignore);
}

// Runs the settling; on_sample(sim, sample) is called at each zeroing (for
// progress output) and may return false to stop early.
template <class Sim, class OnSample>
settle_result settle(Sim& sim, const settle_params& o, OnSample&& on_sample) {
  if (!(o.zero_every > 0) || !(o.threshold > 0) || !(o.time_limit >= 0))
    throw configuration_error(detail::message("settle: zero_every ", o.zero_every, " s and threshold ", o.threshold,
                                              " N must be positive, time limit ", o.time_limit, " s non-negative"));
  settle_result r;
  const double t0 = sim.time();
  const std::int64_t per = std::max<std::int64_t>(1, std::llround(o.zero_every / sim.dt()));
  while (true) {
    sim.run(per);
    settle_sample s = detail::force_sample(sim, o.ignore);
    r.history.push_back(s);
    r.elapsed = sim.time() - t0;
    const bool go_on = on_sample(sim, s);
    if (s.mean_force < o.threshold) {
      r.settled = true;
      break;
    }
    if (!go_on || r.elapsed + 0.5 * sim.dt() >= o.time_limit) break;
    particles& p = sim.modify();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.driven(i)) {
        p.set_velocity(i, {});
        p.set_angular_velocity(i, {});
      }
  }
  return r;
}

template <class Sim>
settle_result settle(Sim& sim, const settle_params& o) {
  return settle(sim, o, [](const Sim&, const settle_sample&) { return true; });
}

}  // namespace graindem
