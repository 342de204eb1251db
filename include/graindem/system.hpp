#pragma once
// The composed simulation: particles in a domain, a contact law for particle
// pairs, an integrator, and any number of external interactions (plane walls
// with their own laws, gravity), all fixed at compile time.
//
//   using law = gd::paper_law<gd::coulomb::total_force>;
//   auto sim = gd::make_simulation(std::move(bed), gd::domain::channel(0.02, 2.0), materials, law{},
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
//
// Particles may be added and removed between steps (insertion, trimming,
// lost particles): contact history is saved by particle id before the change
// and handed back at the rebuild that follows on the next step, as LIGGGHTS
// does for atoms created or deleted by a fix within a run.
//
// Where the parts live: the dynamic state in simulation_state.hpp; the
// decomposition (decompose/serial.hpp) holds the step's hooks, the
// collectives and the checkpoint (io/simulation_archive.hpp, or
// decompose/gathered_checkpoint.hpp for a distributed run); prescribed
// motions in drive/driver_set.hpp; the rebuild's domain upkeep in
// boundary/domain_upkeep.hpp; run control in run/.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <graindem/core/domain.hpp>
#include <graindem/boundary/domain_upkeep.hpp>
#include <graindem/boundary/external_hooks.hpp>
#include <graindem/boundary/force_context.hpp>
#include <graindem/contact/pair_forces.hpp>
#include <graindem/contact/pair_forces_simd.hpp>
#include <graindem/core/archive.hpp>
#include <graindem/core/part_clock.hpp>
#include <graindem/decompose/serial.hpp>
#include <graindem/drive/driver_set.hpp>
#include <graindem/drive/group_motion.hpp>
#include <graindem/integrate/velocity_verlet.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/material/time_step.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/pair_records.hpp>
#include <graindem/neighbor/verlet_list.hpp>
#include <graindem/simulation_state.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

// Which particle-pair force loop a simulation uses.
//  vectorized: SIMD over contacts, threads; bit-identical for any thread
//              count; agrees with `reference` to round-off.
//  reference:  scalar, one thread; the summation order of LIGGGHTS 3.8.0,
//              so its trajectories match LIGGGHTS bit for bit.
// Both use the same half neighbour list and contact history.
enum class force_loop { vectorized, reference };

// Where a run's time went, in seconds of wall time (simulation::profile()).
// The three contact_* parts are thread 0's share of pair_forces in the
// vectorised loop (finding the overlapping listed pairs, evaluating them,
// summing them per particle). In the fused step (simulation::fused_step:
// the displacement check is part of the first pass, external forces and the
// second half kick run in the pair-force loop's threads) `integration` is
// the first pass, `rebuild_check` only the agreement on it, and
// `external_forces` thread 0's external forces and second half kick.
struct step_profile {
  std::int64_t steps = 0;
  double integration = 0, rebuild_check = 0, rebuild = 0, pair_forces = 0, external_forces = 0;
  double contact_search = 0, contact_evaluation = 0, contact_sums = 0;
  double total() const { return integration + rebuild_check + rebuild + pair_forces + external_forces; }
};

struct simulation_options {
  double dt = 1e-6;             // [s]
  double skin = 5e-4;           // [m] neighbour skin (LIGGGHTS `neighbor <skin> bin`)
  // Between rebuilds the vectorized loop tests only the listed pairs within
  // near_skin_fraction * skin of touching, measured again once a particle
  // has moved half that (0: every listed pair, every step). The forces are
  // the same for any value in [0, 1]; only the time differs.
  double near_skin_fraction = 0.15;
  time_step_guard guard{};      // refuses unsafe time steps at the start of a run
  std::size_t sort_every = 0;   // reorder particles spatially every N rebuilds (0: never)
  // A rebuild lists again only the particles that moved (verlet_list::relist)
  // while they are at most this share of the particles (0: every rebuild a
  // full build); the
  // list then reaches relist_margin * skin further. The rebuilds come when
  // they would anyway and the state is the same bits; what differs is the
  // time (less where few particles move fast, a little more where none do,
  // the list being longer) and the memory (24 bytes a particle, and the
  // longer list). Serial runs only.
  double relist_share = 0.0;
  double relist_margin = 0.25;
  force_loop loop = force_loop::vectorized;
  int threads = 1;              // threads for the vectorized loop (0: OpenMP's default)
};

// The simulation over a decomposition (serial_decomposition: one process
// holding every particle; see decompose/serial.hpp). `simulation` is the
// serial one.
//
// The dynamic state (particles, lists, history, motions, clock) is the
// simulation_state this class derives from (simulation_state.hpp): the part
// a checkpoint holds, written and read by the decomposition's `checkpoint`.
template <class Decomposition, class Law, class Integrator, class... Externals>
class basic_simulation : private simulation_state<Law, Integrator, Externals...> {
  using state_type = simulation_state<Law, Integrator, Externals...>;
  using state_type::p_, state_type::m_, state_type::coefficients_, state_type::file_coefficients_, state_type::ext_, state_type::integ_, state_type::list_,
      state_type::history_, state_type::pending_, state_type::rebuild_due_, state_type::drivers_, state_type::lost_,
      state_type::contacts_, state_type::step_, state_type::step0_, state_type::time0_, state_type::ready_;

  static_assert(decomposition_policy<Decomposition>,
                "[graindem] simulation: the decomposition must be serial_decomposition or model "
                "graindem::decomposition_policy (the collectives any, max, min, sum, sum_in_place, gather, "
                "allgather, together, rank, size; holds_whole_bed, ghosts, owned_of, share_of, share_pending, "
                "checkpoint; the hooks exchange_ghosts, restart, prepare_carried_fields, before_structural_change, "
                "redistribute, add_ghosts_and_list; see decompose/serial.hpp)");
  static_assert(contact_law_type<Law>,
                "[graindem] simulation: the pair law must be a graindem::contact_law<normal, tangential, "
                "cohesion, rolling> (or provide lifetime, history_size and apply(contact&, coefficients, history*))");
  static_assert(integrator<Integrator>,
                "[graindem] simulation: the integrator needs initial_integrate(particles&, double dt) and "
                "final_integrate(particles&, double dt) (see integrate/velocity_verlet.hpp)");
  static_assert((external_interaction<Externals> && ...),
                "[graindem] simulation: every external interaction needs "
                "add_forces(graindem::force_context&) (see boundary/gravity.hpp)");
  static_assert((detail::external_hooks_match<Externals>() && ...));

 public:
  using law_type = Law;

  static constexpr bool distributed = Decomposition::distributed;

  basic_simulation(particles p, domain d, material_table m, Law law, Integrator integ,
                   simulation_options o, Externals... ext)
    requires std::is_default_constructible_v<Decomposition>
      : basic_simulation(Decomposition{}, std::move(p), std::move(d), std::move(m), std::move(law), std::move(integ),
                         o, std::move(ext)...) {}
  // Under a distributed decomposition every process passes the same
  // arguments (the particles as the decomposition expects them: see its
  // header), and steps together.
  basic_simulation(Decomposition dec, particles p, domain d, material_table m, Law law, Integrator integ,
                   simulation_options o, Externals... ext)
      : state_type(std::move(p), std::move(m), std::tuple<Externals...>(std::move(ext)...), std::move(integ)),
        d_(std::move(d)), law_(std::move(law)), o_(o), dec_(std::move(dec)) {
    d_.validate();
    if (!(o_.skin >= 0) || !std::isfinite(o_.skin))
      throw configuration_error(message("neighbour skin ", o_.skin, " m must be non-negative"));
    if (!(o_.dt > 0) || !std::isfinite(o_.dt))
      throw configuration_error(message("time step ", o_.dt, " s must be positive and finite"));
    if (!(o_.near_skin_fraction >= 0 && o_.near_skin_fraction <= 1))
      throw configuration_error(
          message("near_skin_fraction ", o_.near_skin_fraction, " must be in [0, 1] (a fraction of the skin)"));
    work_.set_near_skin(o_.near_skin_fraction * o_.skin);
    if (!(o_.relist_share >= 0 && o_.relist_share <= 1))
      throw configuration_error(
          message("relist_share ", o_.relist_share, " must be in [0, 1] (a share of the particles)"));
    if (o_.relist_share > 0 && !(o_.relist_margin > 0 && o_.relist_margin <= 4))
      throw configuration_error(message("relist_margin ", o_.relist_margin,
                                                " must be in (0, 4] (a fraction of the skin) when relist_share > 0"));
    for (std::size_t i = 0; i < p_.size(); ++i) m_.check_range(p_.type()[i]);
    coefficients_.rebuild(law_, m_);
    std::size_t k = 0;
    std::apply([&](auto&... e) { (detail::attach_external(e, p_, k++), ...); }, ext_);
    dec_.prepare_carried_fields([&] { park_external_history(); },
                                [&] { std::apply([&](auto&... e) { (detail::unpark_history(e), ...); }, ext_); });
  }

  // ---- running --------------------------------------------------------------
  void run(std::int64_t steps) {
    run(steps, [](const basic_simulation&) {});
  }
  // Runs `steps` steps, calling after_step(*this) after each.
  template <class F>
  void run(std::int64_t steps, F&& after_step) {
    if (steps < 0)
      throw configuration_error(message("run of ", steps, " steps: the count must be non-negative"));
    if (!ready_) setup();
    for (std::int64_t s = 0; s < steps; ++s) {
      advance();
      after_step(*this);
    }
  }

  // Drops the evaluated forces, so the next run starts with a setup evaluation
  // (needed after particles are changed from outside).
  void invalidate() { ready_ = false; }
  // While the decomposition has yet to cut the bed into this process's
  // share (a distributed run that loaded a checkpoint holds the whole bed
  // until its next rebuild), a setup evaluation, so each process lists the
  // contacts of its share before sensors look at them; otherwise (a serial
  // run keeps its checkpoint's list and forces) nothing.
  void refresh_contacts() {
    if (!dec_.share_pending()) return;
    invalidate();
    run(0);
  }

  // ---- prescribed motion ------------------------------------------------------
  // Prescribes the motion of every particle now in the group(s) `mask`.
  // Returns the number of particles driven.
  std::size_t drive(std::uint32_t mask, group_motion m) { return drivers_.drive(p_, mask, std::move(m), time(), o_.dt); }
  // Takes the particles of group(s) `mask` for which pred(index) holds out of
  // the group and, unless another motion drives them, back to the integrator
  // (a stream's particles crossing its insertion face). Returns how many.
  template <class Pred>
  std::size_t release_if(std::uint32_t mask, Pred pred) {
    return drivers_.release_if(p_, mask, pred);
  }

  // ---- adding and removing particles -----------------------------------------
  // Adds particles between steps; returns their ids. Their forces are zero
  // until the next step evaluates them.
  //
  // Under a distributed decomposition this is collective: every process
  // passes the same batch (the same insertion code with the same seed), the
  // ids are the same on every process (from the largest next id of any),
  // process 0 stores the batch (every process, while each holds the whole
  // bed) and the next step's rebuild hands each particle to the process
  // owning its position. Ids must be left to the simulation (id -1). A
  // serial run keeps the ids it is given and numbers the others on.
  std::vector<std::int64_t> add_particles(const std::vector<particle>& batch) {
    // the largest next id of any process: ids are only ever handed out together
    const auto first = std::int64_t(dec_.max(double(p_.next_id())));
    begin_structural_change();
    const bool store = dec_.holds_whole_bed() || dec_.rank() == 0;
    std::vector<std::int64_t> ids;
    ids.reserve(batch.size());
    p_.reserve(p_.size() + (store ? batch.size() : 0));
    // every process checks the whole batch, so a bad particle stops them all
    dec_.together(
        [&] {
          for (std::size_t k = 0; k < batch.size(); ++k) {
            particle q = batch[k];
            if constexpr (Decomposition::hands_out_ids) {
              if (q.id != -1)
                throw configuration_error(message("add_particles: particle ", k, " of the batch has id ", q.id,
                                                          "; a distributed run hands out the ids itself (leave them -1)"));
              q.id = first + std::int64_t(k);
            }
            m_.check_range(q.type);
            if (store) {
              ids.push_back(p_.id()[p_.add(q)]);
            } else {
              particles::validate(q);
              ids.push_back(q.id);
            }
          }
        },
        step_);
    if constexpr (Decomposition::hands_out_ids) p_.reserve_ids_below(first + std::int64_t(batch.size()));
    return ids;
  }
  // Removes every particle for which pred(index) holds; returns them. Under
  // a distributed decomposition each process removes among its own and
  // returns those.
  template <class Pred>
  std::vector<particle> remove_particles(Pred pred) {
    begin_structural_change();
    return p_.remove_if(pred);
  }

  // Replaces the material table (e.g. restitution and rolling damping after
  // pouring); every particle's type must be in the new table.
  void set_materials(material_table m) {
    for (std::size_t i = 0; i < p_.size(); ++i) m.check_range(p_.type()[i]);
    m_ = std::move(m);
    coefficients_.rebuild(law_, m_);
  }

  // Defines a named group (or returns its bit), without touching any particle.
  std::uint32_t define_group(const std::string& name) { return p_.define_group(name); }
  // Adds the particles for which pred(index) holds to the group(s) `mask`.
  template <class Pred>
  std::size_t add_to_group(std::uint32_t mask, Pred pred) {
    return p_.add_to_group(mask, pred);
  }

  // Returns the group(s) `mask` to the integrator.
  void release(std::uint32_t mask) { drivers_.release(p_, mask); }

  // Leaves the particles now in group(s) `mask` out of the integration, as
  // LIGGGHTS leaves those outside every `fix nve/sphere` group: they keep
  // their position, velocity and spin, feel forces and keep their own mass
  // in their contacts (a frozen particle, `fix freeze`, is infinitely
  // massive instead). A driven particle is refused. Returns how many (under
  // a distributed decomposition, of this process's).
  std::size_t leave_unintegrated(std::uint32_t mask) { return drivers_.hold(p_, mask); }
  // Returns the held particles of group(s) `mask` to the integrator.
  std::size_t integrate_again(std::uint32_t mask) { return drivers_.unhold(p_, mask); }

  // ---- state ----------------------------------------------------------------
  // This process's particles: under a distributed decomposition the owned
  // ones, [0, owned_count()), followed by ghosts.
  const particles& state() const { return p_; }
  // (Before the first step of a replicated start every process holds, and
  // counts, the whole bed; after an add or remove, before the next step, a
  // process holds only its own.)
  std::size_t owned_count() const { return dec_.owned_of(p_); }
  // The particles this process adds to a sum over the whole bed, [0,
  // share_count()): its owned ones; before the first step of a replicated
  // start, when every process holds the whole bed, all of them on process 0
  // and none on the others.
  std::size_t share_count() const { return dec_.share_of(p_); }
  // The particles of the whole run, on every process (collective when distributed).
  std::size_t total_count() const {
    return dec_.holds_whole_bed() ? p_.size() : std::size_t(dec_.sum(double(owned_count())));
  }
  const Decomposition& decomposition() const { return dec_; }
  Decomposition& decomposition() { return dec_; }
  // Any change, structural ones included; the next run starts with a setup.
  particles& modify() {
    begin_structural_change();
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
  // Changes the time step between runs, as LIGGGHTS' `timestep` does: the
  // clock keeps its time and counts on in steps of the new dt. The state
  // between two steps (full-step velocities, forces at the positions, spring
  // displacements) does not depend on dt, so a bed prepared with one step
  // can be shocked with another. The guard checks the new step at once.
  void set_time_step(double dt) {
    o_.guard.check(p_, m_, dt);
    time0_ = time();
    step0_ = step_;
    o_.dt = dt;
  }

  std::size_t rebuild_count() const { return list_.build_count(); }
  // Of those, the rebuilds that re-listed only the particles that moved
  // (simulation_options::relist_share).
  std::size_t relist_count() const { return list_.relist_count(); }
  // How often the vectorized loop measured its near pairs (see near_skin_fraction).
  std::size_t near_pair_measurements() const { return work_.near_measurements(); }
  std::size_t contact_count() const { return contacts_; }

  // Wall time per part of the step, accumulated while profiling is on
  // (off by default; it costs a few clock reads per step).
  void set_profiling(bool on) {
    profiling_ = on;
    work_.set_profiling(on);
  }
  step_profile profile() const {
    step_profile r = profile_;
    r.contact_search = work_.phase_seconds()[0];
    r.contact_evaluation = work_.phase_seconds()[1];
    r.contact_sums = work_.phase_seconds()[2];
    return r;
  }
  // Whether a step runs fused (see advance_fused): the integrator and every
  // external interaction work range by range (range_integrator,
  // range_external) and the loop is the vectorised one.
  bool fused_step() const { return range_composition && o_.loop == force_loop::vectorized; }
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
        for (std::size_t c = 0; c < r.size(); ++c) r[c] = sign * history_.value(k, c);
        return r;
      }
    return std::nullopt;
  }

  // Evaluates the current contacts again without changing any history and
  // calls visit(i, j, k, contact) for each (sensors: per-contact overlap,
  // force and virial between steps). The forces equal those of the last
  // step's evaluation up to that step's history increment.
  template <class Visit>
  std::size_t visit_contacts(Visit&& visit) const {
    if (list_.rows() != p_.size() || rebuild_due_)
      throw configuration_error(message("visit_contacts at step ", step_,
                                                ": particles changed since the last step; run a step first"));
    return visit_pair_contacts<false>(p_, list_, history_, coefficients_, law_, d_, o_.dt, false, std::forward<Visit>(visit));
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

  // ---- checkpoints ----------------------------------------------------------
  // The whole dynamic state (simulation_state): particles with every field,
  // group and attached value, the neighbour list with the positions it was
  // built from, pair and wall history, prescribed motions, lost particles,
  // materials and the clock. A simulation of the same composition that
  // loads it continues exactly as this one would (see io/checkpoint.hpp,
  // io/simulation_archive.hpp).
  //
  // The decomposition's `checkpoint` saves and loads it: the serial one as
  // it is; a distributed one (decompose/gathered_checkpoint.hpp)
  // collectively, writing on process 0 only the file a serial run of the
  // whole bed would write, which any number of processes reads.
  template <archive_writer W>
  void save_state(W& w) const {
    Decomposition::checkpoint::save(w, dynamic_state(), o_, dec_);
  }
  template <archive_reader R>
  void load_state(R& r) {
    Decomposition::checkpoint::load(r, dynamic_state(), o_, dec_);
    coefficients_.rebuild(law_, m_);
    // the list comes from the file (built with the law's reach); the search reaches as far
    reach_ = law_reach();
    work_.set_reach(reach_);
    // a file with its law's coefficients must have been written by this
    // law (the same fields, derived to the same values)
    if (file_coefficients_) check_same_coefficients(*file_coefficients_, coefficients_, "the checkpoint");
  }

 private:
  const state_type& dynamic_state() const { return *this; }
  state_type& dynamic_state() { return *this; }

  void setup() {
    o_.guard.check(p_, m_, o_.dt);
    rebuild();
    compute_forces(false);
    dec_.exchange_ghosts(p_);
    ready_ = true;
  }

  // The integrator, every external interaction and the vectorised loop
  // working range by range (fused_step()): a step is then two parallel passes (move, drive
  // and check the particles; pair forces with, per thread and for the
  // thread's own rows, external forces and the second half kick) instead of
  // a parallel loop per part. Results equal those of the separate parts
  // bit for bit (each particle sees the same operations in the same order).
  static constexpr bool range_composition = range_integrator<Integrator> && (range_external<Externals> && ...);

  void advance() {
    if constexpr (range_composition)
      if (o_.loop == force_loop::vectorized) return profiling_ ? step<true, true>() : step<true, false>();
    profiling_ ? step<false, true>() : step<false, false>();
  }

  // One step in LIGGGHTS' order. Fused: the integrator, the prescribed
  // motions, the displacement check, the external forces and the second
  // half kick run inside the two parallel passes (move_drive_and_check,
  // forces_and_kick); otherwise each part is its own loop. Profiled: the
  // wall time of each part goes to profile_ (the clock reads vanish when
  // not).
  template <bool Fused, bool Profiled>
  void step() {
    detail::part_clock<Profiled> clock;
    bool due = false;
    if constexpr (Fused) {
      ++step_;
      const bool moved = move_drive_and_check();
      clock.lap(profile_.integration);
      due = rebuild_due_ || moved;
    } else {
      initial_integrate();
      ++step_;
      drivers_.apply_all(p_, time(), o_.dt);
      clock.lap(profile_.integration);
      due = rebuild_due_ || list_.needs_rebuild(p_, o_.threads);
    }
    due = dec_.any(due);  // every process rebuilds when any must
    clock.lap(profile_.rebuild_check);
    if (due) rebuild();
    clock.lap(profile_.rebuild);
    if constexpr (Fused) {
      [[maybe_unused]] const double tail_before = work_.phase_seconds()[3];
      forces_and_kick();
      clock.lap(profile_.pair_forces);
      if constexpr (Profiled) {
        // the tail (external forces, second half kick) counts as external forces
        const double tail = work_.phase_seconds()[3] - tail_before;
        profile_.pair_forces -= tail;
        profile_.external_forces += tail;
      }
    } else {
      compute_pair_forces_now(true);
      clock.lap(profile_.pair_forces);
      compute_external_forces(true);
      clock.lap(profile_.external_forces);
      final_integrate();
    }
    dec_.exchange_ghosts(p_);
    clock.lap(profile_.integration);
    if constexpr (Profiled) ++profile_.steps;
  }

  // The first half kick and drift, the prescribed motions at the new time,
  // and whether any particle moved far enough to need a rebuild, each
  // thread for its own particles in one pass. (This and forces_and_kick()
  // are reached, and so compiled, only for a range composition.)
  bool move_drive_and_check() {
    drivers_.resolve(time());
    const std::size_t n = p_.size(), blocks = p_.padded_size() / particles::pad;
    const bool listed = list_.built_for(p_);
    bool moved = !listed;
    const int nt = thread_count(o_.threads);
    GRAINDEM_OMP(parallel num_threads(nt) reduction(|| : moved))
    {
      const auto [t, k] = this_thread();
      const std::size_t b = blocks * std::size_t(t) / std::size_t(k) * particles::pad,
                        e = blocks * std::size_t(t + 1) / std::size_t(k) * particles::pad;
      integ_.initial_integrate_range(p_, o_.dt, b, e);
      const std::size_t last = std::min(e, n);
      if (b < last) {
        drivers_.apply_resolved(p_, o_.dt, b, last);
        if (listed) moved = moved || list_.moved_too_far(p_, b, last);
      }
    }
    return moved;
  }

  // Pair forces, and in each thread's pass over its finished rows the
  // external forces and the second half kick (the last thread also takes
  // the particles after the rows, a distributed run's ghosts, and the padding).
  void forces_and_kick() {
    force_context ctx{p_, m_, o_.dt, true, o_.threads};
    const int nt = thread_count(o_.threads);
    std::apply([&](auto&... e) { (detail::begin_ranges(e, ctx, nt), ...); }, ext_);
    contacts_ = compute_pair_forces_simd(
                    p_, list_, history_, coefficients_, law_, d_, o_.dt, true, work_, o_.threads,
                    [&](std::size_t r0, std::size_t r1, int t, int k) {
                      const bool last = t == k - 1;
                      const std::size_t end = last ? p_.size() : r1;
                      std::apply([&](auto&... e) { (e.add_forces_range(ctx, r0, end, t), ...); }, ext_);
                      integ_.final_integrate_range(p_, o_.dt, r0, last ? p_.padded_size() : r1);
                    })
                    .contacts;
    std::apply([&](auto&... e) { (detail::end_ranges(e), ...); }, ext_);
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
    compute_pair_forces_now(update_history);
    compute_external_forces(update_history);
  }
  void compute_pair_forces_now(bool update_history) {
    if (o_.loop == force_loop::vectorized) {
      // sets the forces and torques
      contacts_ = compute_pair_forces_simd(p_, list_, history_, coefficients_, law_, d_, o_.dt, update_history, work_, o_.threads).contacts;
    } else {
      p_.zero_forces();
      contacts_ = compute_pair_forces(p_, list_, history_, coefficients_, law_, d_, o_.dt, update_history).contacts;
    }
  }
  void compute_external_forces(bool update_history) {
    force_context ctx{p_, m_, o_.dt, update_history, o_.threads};
    std::apply([&](auto&... e) { (e.add_forces(ctx), ...); }, ext_);
  }

  // Saves the contact history by id while the list still describes the
  // storage; the next step rebuilds.
  void begin_structural_change() {
    if (!pending_ && list_.rows() == p_.size() && list_.pair_count() > 0) pending_ = history_.save(list_, p_, o_.threads);
    dec_.before_structural_change(p_, [&] { park_external_history(); });
    rebuild_due_ = true;
  }

  void rebuild() {
    if constexpr (!Decomposition::distributed)
      if (!pending_ && !rebuild_due_ && relist_movers()) return;
    if (pending_)
      std::swap(saved_, *pending_);
    else
      history_.save(list_, p_, saved_, o_.threads);
    pending_.reset();
    rebuild_due_ = false;
    // a failure on one process stops every process
    dec_.redistribute(
        p_, saved_, d_, [&] { park_external_history(); },
        [&] {
          check_finite();
          wrap_and_collect_lost();
        },
        step_);
    if (o_.sort_every > 0 && list_.build_count() % o_.sort_every == 0) sort_spatially();
    reach_ = law_reach();
    work_.set_reach(reach_);
    dec_.add_ghosts_and_list(p_, d_, o_.skin + reach_, [&](std::size_t owned) { build_lists(owned); }, step_);
  }

  // The rebuild as a re-listing of the particles that moved (or must be
  // wrapped into the box), when they are few: false, with nothing changed,
  // when a full build is due instead (too many, a particle outside a bounded
  // axis or with a position that is not finite, whose full build stops the
  // run or removes it, or a spatial sort due). What it changes is what a
  // full build would: the wrapped positions, the list (up to pairs listed
  // beyond its reach, which touch nothing), the records kept, the walls'
  // near lists.
  bool relist_movers() {
    const std::size_t n = p_.size();
    if (!(o_.relist_share > 0) || n == 0) return false;
    if (o_.sort_every > 0 && list_.build_count() % o_.sort_every == 0) return false;
    if (!list_.can_relist(p_)) return false;
    // a law whose reach changed (new materials) is listed again in full
    if (law_reach() != reach_) return false;
    // the full path's check of every per-particle value, here too
    check_finite();
    const std::size_t limit = std::size_t(o_.relist_share * double(n));
    if (!detail::find_movers(p_, d_, list_.listed_positions(), list_.relist_distance(), limit, movers_)) return false;
    detail::wrap_movers(p_, d_, movers_);
    list_.relist(p_, d_, movers_, relisted_from_);
    history_.follow(list_, p_, d_, relisted_from_, o_.threads, reach_);
    std::apply([&](auto&... e) { (detail::rebuild_near(e, p_, m_, o_.skin), ...); }, ext_);
    return true;
  }

  // How far beyond touching the law may act in this bed (0 for a law acting
  // only in contact): the list, the ghosts and the vectorised search reach
  // as far. A pair of radii in [lo, hi] has R* = Ri Rj / (Ri + Rj) in
  // [lo/2, hi/2], so the law's reach at both ends covers every pair (a reach
  // may grow or shrink with R*, monotonically). The radii are the whole
  // bed's, over every process: a pair across a boundary must be listed by
  // both of its processes alike.
  double law_reach() const {
    double r = 0.0;
    if constexpr (Law::beyond_contact) {
      auto [lo, hi] = p_.radius_range();
      if (p_.size() == 0) lo = std::numeric_limits<double>::infinity();
      lo = dec_.min(lo);
      hi = dec_.max(hi);
      if (!(hi > 0)) return 0.0;
      const int n = coefficients_.type_count();
      for (int ti = 1; ti <= n; ++ti)
        for (int tj = ti; tj <= n; ++tj) r = std::max(r, law_.reach(coefficients_(ti, tj), {lo / 2, hi / 2}));
    }
    return r;
  }

  // The neighbour list of particles [0, owned) and their ghosts, the pair
  // history handed back to it, the walls' near lists.
  void build_lists(std::size_t owned) {
    const bool relisting = !Decomposition::distributed && o_.relist_share > 0;
    list_.build(p_, d_, o_.skin, o_.threads, owned, reach_, relisting ? o_.relist_margin * o_.skin : 0.0);
    history_.restore(list_, p_, d_, saved_, o_.threads, reach_);
    std::apply([&](auto&... e) { (detail::rebuild_near(e, p_, m_, o_.skin), ...); }, ext_);
  }

  // Walls' history onto the particles, so it moves with them between processes.
  void park_external_history() {
    std::apply([&](auto&... e) { (detail::park_history(e, p_), ...); }, ext_);
  }

  void check_finite() const { check_finite_state(p_, m_, o_.dt, step_, time()); }
  void wrap_and_collect_lost() { wrap_and_remove_lost(p_, d_, step_, time(), lost_); }

  void sort_spatially() {
    // Cell order, as a counting sort already produces it: any order is valid
    // since history follows particle ids.
    cell_grid g;
    g.build(p_, d_, 2 * p_.max_radius() + o_.skin);
    p_.permute(std::vector<std::size_t>(g.begin(0), g.begin(0) + p_.size()), o_.threads);
  }

  // (the dynamic state is the base, simulation_state)
  domain d_;
  Law law_;
  double reach_ = 0.0;  // law_reach() at the last rebuild
  simulation_options o_;
  pair_workspace work_;
  bool profiling_ = false;
  step_profile profile_{};
  pair_history::saved saved_;  // the history across a rebuild (scratch, kept for its buffers)
  std::vector<std::uint32_t> movers_, relisted_from_;  // scratch of relist_movers()
  Decomposition dec_;
};

template <class Law, class Integrator, class... Externals>
using simulation = basic_simulation<serial_decomposition, Law, Integrator, Externals...>;

template <class Law, class Integrator, class... Externals>
auto make_simulation(particles p, domain d, material_table m, Law law, Integrator integ,
                     simulation_options o, Externals... ext) {
  return simulation<Law, Integrator, Externals...>(std::move(p), std::move(d), std::move(m),
                                                   std::move(law), std::move(integ), o,
                                                   std::move(ext)...);
}

// The same simulation over a decomposition (e.g. mpi_slabs).
template <class Decomposition, class Law, class Integrator, class... Externals>
auto make_distributed_simulation(Decomposition dec, particles p, domain d, material_table m, Law law,
                                 Integrator integ, simulation_options o, Externals... ext) {
  return basic_simulation<Decomposition, Law, Integrator, Externals...>(
      std::move(dec), std::move(p), std::move(d), std::move(m), std::move(law), std::move(integ), o,
      std::move(ext)...);
}

}  // namespace graindem
