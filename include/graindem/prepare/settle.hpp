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
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <graindem/core/archive.hpp>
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
  bool stopped = false;     // stopped part-way on request; its settle_progress resumes it
  double elapsed = 0;       // [s] simulated
  std::vector<settle_sample> history;
};

// Where a settling stands, so that one stopped part-way (a signal, a
// wall-time budget) goes on from a checkpoint exactly as it would have gone
// on unbroken: when it began, the steps run since the last zeroing and the
// criterion's history. Saved beside the simulation's own state.
struct settle_progress {
  double start_time = 0;           // [s] simulation time at which the settling began
  std::int64_t into_interval = 0;  // steps run since the last zeroing
  std::vector<settle_sample> history;
  bool begun = false;

  template <archive_writer W>
  void save_state(W& w) const {
    w.tag("settle progress");
    w.put(std::uint64_t(begun));
    w.put(start_time);
    w.put(into_interval);
    std::vector<double> h;
    for (const settle_sample& s : history) h.insert(h.end(), {s.time, s.mean_force, s.max_force, s.kinetic_energy});
    w.put_array(h);
  }
  template <archive_reader R>
  void load_state(R& r) {
    r.expect_tag("settle progress");
    begun = r.template get<std::uint64_t>("settling begun") != 0;
    start_time = r.template get<double>("settling start time");
    into_interval = r.template get<std::int64_t>("steps since the last zeroing");
    std::vector<double> h;
    r.get_array(h, "settling history");
    if (h.size() % 4 != 0 || into_interval < 0) r.fail("the settling history is not whole samples");
    history.clear();
    for (std::size_t k = 0; k + 3 < h.size(); k += 4) history.push_back({h[k], h[k + 1], h[k + 2], h[k + 3]});
  }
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

// Runs the settling from where `at` stands (a fresh settle_progress: from
// now). on_sample(sim, sample) is called at each zeroing (for progress
// output) and may return false to end the settling there. Between zeroings,
// every `check_every` steps (0: never), should_stop(sim) may return true to
// stop part-way: the result says `stopped` and `at` holds what resumes it
// (with the simulation's state saved at this step, the same call on the
// loaded simulation and `at` goes on bit for bit as the unbroken settling).
// A stop is taken only inside an interval, never at a zeroing, whose
// change to the particles makes the next step start with a setup.
template <class Sim, class OnSample, class ShouldStop>
settle_result settle(Sim& sim, const settle_params& o, settle_progress& at, OnSample&& on_sample,
                     ShouldStop&& should_stop, std::int64_t check_every) {
  if (!(o.zero_every > 0) || !(o.threshold > 0) || !(o.time_limit >= 0))
    throw configuration_error(message("settle: zero_every ", o.zero_every, " s and threshold ", o.threshold,
                                              " N must be positive, time limit ", o.time_limit, " s non-negative"));
  if (check_every < 0)
    throw configuration_error(message("settle: check_every ", check_every, " steps must be non-negative"));
  const std::int64_t per = std::max<std::int64_t>(1, std::llround(o.zero_every / sim.dt()));
  if (at.into_interval >= per)
    throw configuration_error(message("settle: the settling to resume is ", at.into_interval,
                                              " steps into an interval of ", per, " (another time step or zero_every)"));
  if (!at.begun) {
    at = settle_progress{.start_time = sim.time(), .into_interval = 0, .history = {}, .begun = true};
  }
  // pieces that leave a last one inside every interval, so a stop is never at a zeroing
  const std::int64_t piece = check_every > 0 ? std::min(check_every, std::max<std::int64_t>(1, per / 2)) : per;
  settle_result r;
  auto finish = [&](bool settled, bool stopped) {
    r.settled = settled;
    r.stopped = stopped;
    r.elapsed = sim.time() - at.start_time;
    r.history = at.history;
    return r;
  };
  while (true) {
    while (at.into_interval < per) {
      const std::int64_t n = std::min(piece, per - at.into_interval);
      sim.run(n);
      at.into_interval += n;
      if (at.into_interval < per && check_every > 0 && should_stop(sim)) return finish(false, true);
    }
    settle_sample s = detail::force_sample(sim, o.ignore);
    at.history.push_back(s);
    const double elapsed = sim.time() - at.start_time;
    const bool go_on = on_sample(sim, s);
    if (s.mean_force < o.threshold) return finish(true, false);
    if (!go_on || elapsed + 0.5 * sim.dt() >= o.time_limit) return finish(false, false);
    particles& p = sim.modify();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.driven(i)) {
        p.set_velocity(i, {});
        p.set_angular_velocity(i, {});
      }
    at.into_interval = 0;
  }
}

// Runs the settling; on_sample(sim, sample) is called at each zeroing (for
// progress output) and may return false to stop early.
template <class Sim, class OnSample>
settle_result settle(Sim& sim, const settle_params& o, OnSample&& on_sample) {
  settle_progress at;
  return settle(sim, o, at, std::forward<OnSample>(on_sample), [](const Sim&) { return false; }, 0);
}

template <class Sim>
settle_result settle(Sim& sim, const settle_params& o) {
  return settle(sim, o, [](const Sim&, const settle_sample&) { return true; });
}

}  // namespace graindem
