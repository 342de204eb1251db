#pragma once
// The composed simulation: particles in a domain, a contact law for particle
// pairs, an integrator, and any number of external interactions (plane walls
// with their own laws, gravity), all fixed at compile time.
//
//   using law = gd::paper_law<gd::coulomb::total_force>;
//   auto sim = gd::make_simulation(std::move(bed), materials, gd::domain::channel(0.02, 2.0), law{},
//                                  gd::velocity_verlet{}, {.dt = 1e-6},
//                                  gd::plane_wall<law>({.normal = gd::axis::z}), gd::gravity::lunar());
//   sim.run(1000);
//
// One step follows LIGGGHTS' order: initial integration; prescribed motion;
// neighbour rebuild if any particle moved more than skin/2 (wrapping periodic
// coordinates, removing or stopping on lost particles, carrying contact
// history over by particle id); pair forces; external forces in the order
// given; final integration. The first step of a run is preceded by a setup
// evaluation of the forces that does not advance contact history, as
// LIGGGHTS' `run` does.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <graindem/boundary/domain.hpp>
#include <graindem/contact/pair_forces.hpp>
#include <graindem/contact/pair_forces_simd.hpp>
#include <graindem/core/force_context.hpp>
#include <graindem/drive/group_motion.hpp>
#include <graindem/integrate/velocity_verlet.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/material/time_step.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

// Which particle-pair force loop a simulation uses.
//  vectorized: SIMD over contacts, threads; bit-identical for any thread
//              count; agrees with `reference` to round-off.
//  reference:  scalar, one thread; the summation order of LIGGGHTS 3.8.0,
//              so its trajectories match LIGGGHTS bit for bit.
// Both use the same half neighbour list and contact history.
enum class force_loop { vectorized, reference };

struct simulation_options {
  double dt = 1e-6;             // [s]
  double skin = 5e-4;           // [m] neighbour skin (LIGGGHTS `neighbor <skin> bin`)
  time_step_guard guard{};      // refuses unsafe time steps at the start of a run
  std::size_t sort_every = 0;   // reorder particles spatially every N rebuilds (0: never)
  force_loop loop = force_loop::vectorized;
  int threads = 1;              // threads for the vectorized loop (0: OpenMP's default)
};

struct lost_particle {
  particle last_state;
  std::int64_t step;
  double time;
};

template <class Law, class Integrator, class... Externals>
class simulation {
  static_assert(contact_law_type<Law>,
                "[graindem] simulation: the pair law must be a graindem::contact_law<normal, tangential, "
                "cohesion, rolling> (or provide lifetime, history_size and apply(contact&, coefficients, history*))");
  static_assert(integrator<Integrator>,
                "[graindem] simulation: the integrator needs initial_integrate(particles&, double dt) and "
                "final_integrate(particles&, double dt) (see integrate/velocity_verlet.hpp)");
  static_assert((external_interaction<Externals> && ...),
                "[graindem] simulation: every external interaction needs "
                "add_forces(graindem::force_context&) (see boundary/gravity.hpp)");

 public:
  using law_type = Law;

  simulation(particles p, domain d, material_table m, Law law, Integrator integ,
             simulation_options o, Externals... ext)
      : p_(std::move(p)), d_(std::move(d)), m_(std::move(m)), law_(std::move(law)),
        integ_(std::move(integ)), o_(o), ext_(std::move(ext)...), history_(Law::history_size) {
    d_.validate();
    if (!(o_.skin >= 0) || !std::isfinite(o_.skin))
      throw configuration_error(detail::message("neighbour skin ", o_.skin, " m must be non-negative"));
    if (!(o_.dt > 0) || !std::isfinite(o_.dt))
      throw configuration_error(detail::message("time step ", o_.dt, " s must be positive and finite"));
    for (std::size_t i = 0; i < p_.size(); ++i) m_.check_range(p_.type()[i]);
    std::size_t k = 0;
    std::apply([&](auto&... e) { (attach_one(e, k), ...); }, ext_);
  }

  // ---- running --------------------------------------------------------------
  void run(std::int64_t steps) {
    run(steps, [](const simulation&) {});
  }
  // Runs `steps` steps, calling after_step(*this) after each.
  template <class F>
  void run(std::int64_t steps, F&& after_step) {
    if (steps < 0)
      throw configuration_error(detail::message("run of ", steps, " steps: the count must be non-negative"));
    if (!ready_) setup();
    for (std::int64_t s = 0; s < steps; ++s) {
      advance();
      after_step(*this);
    }
  }

  // Drops the evaluated forces, so the next run starts with a setup evaluation
  // (needed after particles are changed from outside).
  void invalidate() { ready_ = false; }

  // ---- prescribed motion ------------------------------------------------------
  // Prescribes the motion of every particle now in the group(s) `mask`.
  // Returns the number of particles driven.
  std::size_t drive(std::uint32_t mask, group_motion m) {
    if (const auto* t = std::get_if<prescribed_trajectory>(&m))
      if (!t->displacement || !t->velocity)
        throw configuration_error(detail::message("prescribed_trajectory needs both a displacement and a velocity function"));
    if (origin_ == std::size_t(-1)) origin_ = p_.attach("drive.origin", 3);
    std::size_t n = 0;
    double* o = p_.attached(origin_);
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (!(p_.groups()[i] & mask)) continue;
      for (const driver& other : drivers_)
        if (p_.groups()[i] & other.mask)
          throw configuration_error(detail::message("particle ", p_.id()[i],
                                                    " is already driven by another group motion"));
      p_.set_motion(i, motion::driven);
      o[3 * i] = p_[field::x][i];
      o[3 * i + 1] = p_[field::y][i];
      o[3 * i + 2] = p_[field::z][i];
      ++n;
    }
    drivers_.emplace_back(mask, std::move(m), time());
    apply_driver(drivers_.back(), time());
    return n;
  }
  // Returns the group(s) `mask` to the integrator.
  void release(std::uint32_t mask) {
    drivers_.erase(std::remove_if(drivers_.begin(), drivers_.end(),
                                  [&](const driver& d) { return d.mask == mask; }),
                   drivers_.end());
    for (std::size_t i = 0; i < p_.size(); ++i)
      if ((p_.groups()[i] & mask) && !driven_by_any(i)) p_.set_motion(i, motion::integrated);
  }

  // ---- state ----------------------------------------------------------------
  const particles& state() const { return p_; }
  particles& modify() {
    ready_ = false;
    return p_;
  }
  const domain& box() const { return d_; }
  const material_table& materials() const { return m_; }
  const Law& law() const { return law_; }
  const Integrator& integrator_state() const { return integ_; }
  template <std::size_t I> auto& external() { return std::get<I>(ext_); }
  template <std::size_t I> const auto& external() const { return std::get<I>(ext_); }
  const simulation_options& options() const { return o_; }

  double dt() const { return o_.dt; }
  std::int64_t step_count() const { return step_; }
  double time() const { return time0_ + double(step_ - step0_) * o_.dt; }
  // Sets the clock (e.g. to continue a LIGGGHTS run at its step number).
  void set_clock(std::int64_t step, double time) {
    step_ = step0_ = step;
    time0_ = time;
  }

  std::size_t rebuild_count() const { return list_.build_count(); }
  std::size_t contact_count() const { return contacts_; }
  const std::vector<lost_particle>& lost() const { return lost_; }
  const verlet_list& neighbors() const { return list_; }
  const pair_history& history() const { return history_; }

  // The history record of the pair (id_a, id_b), as seen from id_a, if listed.
  std::optional<std::vector<double>> pair_record(std::int64_t id_a, std::int64_t id_b) const {
    const std::ptrdiff_t a = p_.index_of(id_a), b = p_.index_of(id_b);
    if (a < 0 || b < 0) return std::nullopt;
    // the pair is in the row of either particle
    if (std::size_t(std::max(a, b)) >= list_.rows()) return std::nullopt;  // no list yet, or particles changed
    for (const auto& [i, j, sign] : {std::tuple{std::size_t(a), std::size_t(b), 1.0},
                                    std::tuple{std::size_t(b), std::size_t(a), -1.0}})
      for (std::uint32_t k = list_.begin(i); k < list_.end(i); ++k) {
        if (list_.partner(k) != j) continue;
        std::vector<double> r(history_.components());
        for (std::size_t c = 0; c < r.size(); ++c) r[c] = sign * history_.component(c)[k];
        return r;
      }
    return std::nullopt;
  }

  double translational_kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const vec3d v = p_.velocity(i);
      e += 0.5 * p_.mass(i) * (v.x * v.x + v.y * v.y + v.z * v.z);
    }
    return e;
  }
  double rotational_kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const vec3d w = p_.angular_velocity(i);
      e += 0.5 * sphere_inertia(p_.mass(i), p_.radius(i)) * (w.x * w.x + w.y * w.y + w.z * w.z);
    }
    return e;
  }

 private:
  struct driver {
    std::uint32_t mask;
    group_motion m;
    double t0;
  };

  template <class E>
  void attach_one(E& e, std::size_t& k) {
    if constexpr (requires { e.attach(p_, k); }) e.attach(p_, k);
    ++k;
  }

  void setup() {
    o_.guard.check(p_, m_, o_.dt);
    rebuild();
    compute_forces(false);
    ready_ = true;
  }

  void advance() {
    initial_integrate();
    ++step_;
    for (const driver& dr : drivers_) apply_driver(dr, time());
    if (list_.needs_rebuild(p_, o_.threads)) rebuild();
    compute_forces(true);
    final_integrate();
  }

  // Integrators may take a thread count as a third argument.
  void initial_integrate() {
    if constexpr (requires { integ_.initial_integrate(p_, o_.dt, o_.threads); })
      integ_.initial_integrate(p_, o_.dt, o_.threads);
    else
      integ_.initial_integrate(p_, o_.dt);
  }
  void final_integrate() {
    if constexpr (requires { integ_.final_integrate(p_, o_.dt, o_.threads); })
      integ_.final_integrate(p_, o_.dt, o_.threads);
    else
      integ_.final_integrate(p_, o_.dt);
  }

  void compute_forces(bool update_history) {
    if (o_.loop == force_loop::vectorized) {
      // sets the forces and torques
      contacts_ = compute_pair_forces_simd(p_, list_, history_, m_, law_, d_, o_.dt, update_history, work_, o_.threads).contacts;
    } else {
      p_.zero_forces();
      contacts_ = compute_pair_forces(p_, list_, history_, m_, law_, d_, o_.dt, update_history).contacts;
    }
    force_context ctx{p_, m_, o_.dt, update_history, o_.threads};
    std::apply([&](auto&... e) { (e.add_forces(ctx), ...); }, ext_);
  }

  void rebuild() {
    pair_history::saved saved = history_.save(list_, p_);
    check_finite();
    wrap_and_collect_lost();
    if (o_.sort_every > 0 && list_.build_count() % o_.sort_every == 0) sort_spatially();
    list_.build(p_, d_, o_.skin);
    history_.restore(list_, p_, d_, saved);
    std::apply([&](auto&... e) { (rebuild_one(e), ...); }, ext_);
  }

  template <class E>
  void rebuild_one(E& e) {
    if constexpr (requires { e.rebuild(p_, m_, o_.skin); }) e.rebuild(p_, m_, o_.skin);
  }

  void check_finite() const {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const vec3d x = p_.position(i), v = p_.velocity(i), w = p_.angular_velocity(i);
      const bool ok = std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z) &&
                      std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) &&
                      std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z);
      if (!ok) {
        const time_step_estimate e = estimate_time_step(p_, m_);
        throw instability_error(detail::message(
            "particle ", p_.id()[i], " has a non-finite state at step ", step_, " (t = ", time(),
            " s): position (", x.x, ", ", x.y, ", ", x.z, "), velocity (", v.x, ", ", v.y, ", ", v.z,
            "); dt = ", o_.dt, " s against Rayleigh time ", e.rayleigh,
            " s suggests whether the time step is too large"));
      }
    }
  }

  void wrap_and_collect_lost() {
    for (int a = 0; a < 3; ++a) {
      const axis_bounds& b = d_.axes[std::size_t(a)];
      if (b.kind != axis_kind::periodic) continue;
      double* x = p_[static_cast<field>(a)];
      for (std::size_t i = 0; i < p_.size(); ++i) x[i] = detail::wrap_periodic(x[i], b.lo, b.hi);
    }
    auto outside = [&](std::size_t i) {
      for (int a = 0; a < 3; ++a) {
        const axis_bounds& b = d_.axes[std::size_t(a)];
        if (b.kind != axis_kind::bounded) continue;
        const double x = p_[static_cast<field>(a)][i];
        if (x < b.lo || x >= b.hi) return true;
      }
      return false;
    };
    bool any = false;
    for (std::size_t i = 0; i < p_.size() && !any; ++i) any = outside(i);
    if (!any) return;
    if (d_.on_lost == lost_particle_policy::stop) {
      for (std::size_t i = 0; i < p_.size(); ++i)
        if (outside(i)) {
          const vec3d x = p_.position(i);
          throw instability_error(detail::message(
              "particle ", p_.id()[i], " left the domain at step ", step_, " (t = ", time(),
              " s) at (", x.x, ", ", x.y, ", ", x.z, "); set domain.on_lost to remove_and_report "
              "to continue without it"));
        }
    }
    for (particle& q : p_.remove_if(outside)) lost_.push_back({q, step_, time()});
  }

  void sort_spatially() {
    // Cell order, as a counting sort already produces it: any order is valid
    // since history follows particle ids.
    cell_grid g;
    g.build(p_, d_, 2 * p_.max_radius() + o_.skin);
    p_.permute(std::vector<std::size_t>(g.begin(0), g.begin(0) + p_.size()));
  }

  void apply_driver(const driver& dr, double t) {
    const double* o = p_.attached(origin_);
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (!(p_.groups()[i] & dr.mask)) continue;
      std::visit(
          [&](const auto& m) {
            using M = std::decay_t<decltype(m)>;
            if constexpr (std::is_same_v<M, frozen>) {
              p_.set_velocity(i, {});
              p_.set_angular_velocity(i, {});
            } else if constexpr (std::is_same_v<M, prescribed_velocity>) {
              if (t > dr.t0) detail::drift(p_, i, o_.dt);
              p_.set_velocity(i, m.velocity);
              p_.set_angular_velocity(i, m.angular_velocity);
            } else {
              const vec3d d = m.displacement(t - dr.t0);
              p_.set_position(i, {o[3 * i] + d.x, o[3 * i + 1] + d.y, o[3 * i + 2] + d.z});
              p_.set_velocity(i, m.velocity(t - dr.t0));
              p_.set_angular_velocity(i, {});
            }
          },
          dr.m);
    }
  }

  bool driven_by_any(std::size_t i) const {
    for (const driver& d : drivers_)
      if (p_.groups()[i] & d.mask) return true;
    return false;
  }

  particles p_;
  domain d_;
  material_table m_;
  Law law_;
  Integrator integ_;
  simulation_options o_;
  std::tuple<Externals...> ext_;
  verlet_list list_;
  pair_history history_;
  pair_workspace work_;
  std::vector<driver> drivers_;
  std::vector<lost_particle> lost_;
  std::size_t origin_ = std::size_t(-1);
  std::size_t contacts_ = 0;
  std::int64_t step_ = 0, step0_ = 0;
  double time0_ = 0;
  bool ready_ = false;
};

template <class Law, class Integrator, class... Externals>
auto make_simulation(particles p, domain d, material_table m, Law law, Integrator integ,
                     simulation_options o, Externals... ext) {
  return simulation<Law, Integrator, Externals...>(std::move(p), std::move(d), std::move(m),
                                                   std::move(law), std::move(integ), o,
                                                   std::move(ext)...);
}

}  // namespace graindem
