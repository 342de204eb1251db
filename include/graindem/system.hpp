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
#include <algorithm>
#include <array>
#include <cmath>
#include <bit>
#include <cstdint>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <graindem/boundary/domain.hpp>
#include <graindem/boundary/domain_upkeep.hpp>
#include <graindem/boundary/force_context.hpp>
#include <graindem/contact/pair_forces.hpp>
#include <graindem/contact/pair_forces_simd.hpp>
#include <graindem/core/part_clock.hpp>
#include <graindem/decompose/serial.hpp>
#include <graindem/drive/driver_set.hpp>
#include <graindem/drive/group_motion.hpp>
#include <graindem/integrate/velocity_verlet.hpp>
#include <graindem/io/binary_archive.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/material/time_step.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/pair_records.hpp>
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
  force_loop loop = force_loop::vectorized;
  int threads = 1;              // threads for the vectorized loop (0: OpenMP's default)
};

// The simulation over a decomposition (serial_decomposition: one process
// holding every particle; see decompose/serial.hpp). `simulation` is the
// serial one.
template <class Decomposition, class Law, class Integrator, class... Externals>
class basic_simulation {
  static_assert(decomposition_policy<Decomposition>,
                "[graindem] simulation: the decomposition must be serial_decomposition or model "
                "graindem::decomposition_policy (the collectives any, max, sum, sum_in_place, gather, allgather, "
                "rank, size, and holds_whole_bed, ghosts, owned_of, exchange_ghosts, restart; see decompose/serial.hpp)");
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
      : p_(std::move(p)), d_(std::move(d)), m_(std::move(m)), law_(std::move(law)),
        integ_(std::move(integ)), o_(o), ext_(std::move(ext)...), history_(Law::history_size), dec_(std::move(dec)) {
    d_.validate();
    if (!(o_.skin >= 0) || !std::isfinite(o_.skin))
      throw configuration_error(detail::message("neighbour skin ", o_.skin, " m must be non-negative"));
    if (!(o_.dt > 0) || !std::isfinite(o_.dt))
      throw configuration_error(detail::message("time step ", o_.dt, " s must be positive and finite"));
    if (!(o_.near_skin_fraction >= 0 && o_.near_skin_fraction <= 1))
      throw configuration_error(
          detail::message("near_skin_fraction ", o_.near_skin_fraction, " must be in [0, 1] (a fraction of the skin)"));
    work_.set_near_skin(o_.near_skin_fraction * o_.skin);
    for (std::size_t i = 0; i < p_.size(); ++i) m_.check_range(p_.type()[i]);
    std::size_t k = 0;
    std::apply([&](auto&... e) { (attach_one(e, k), ...); }, ext_);
    dec_.prepare_carried_fields([&] { park_external_history(); },
                                [&] { std::apply([&](auto&... e) { (unpark_one(e), ...); }, ext_); });
  }

  // ---- running --------------------------------------------------------------
  void run(std::int64_t steps) {
    run(steps, [](const basic_simulation&) {});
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
                throw configuration_error(detail::message("add_particles: particle ", k, " of the batch has id ", q.id,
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
  std::size_t share_count() const {
    return dec_.holds_whole_bed() ? (dec_.rank() == 0 ? p_.size() : 0) : owned_count();
  }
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
      throw configuration_error(detail::message("visit_contacts at step ", step_,
                                                ": particles changed since the last step; run a step first"));
    return visit_pair_contacts<false>(p_, list_, history_, m_, law_, d_, o_.dt, false, std::forward<Visit>(visit));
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
  // The whole dynamic state: particles with every field, group and attached
  // value, the neighbour list with the positions it was built from, pair and
  // wall history, prescribed motions, lost particles, materials and the
  // clock. A simulation of the same composition that loads it continues
  // exactly as this one would (see io/checkpoint.hpp).
  //
  // Under a distributed decomposition both are collective: save_state
  // writes, on process 0 only, the file a serial run of the whole bed would
  // write (call checkpoint_writer::write there alone), with the contact and
  // wall history of every process by particle id and a rebuild pending;
  // load_state reads such a file (or any serial checkpoint) on every
  // process, which keeps its slab's share at the next step. So a checkpoint
  // written by any number of processes is read by any other number,
  // serial included.
  void save_state(io::binary_writer& w)
    requires distributed
  {
    save_distributed(w);
  }
  void save_state(io::binary_writer& w) const
    requires (!distributed)
  {
    w.tag("simulation");
    w.put(std::uint64_t(Law::history_size));
    w.put(std::uint64_t(sizeof...(Externals)));
    w.put(o_.dt);
    w.put(o_.skin);
    w.put(std::uint64_t(o_.sort_every));
    w.put(std::int32_t(o_.loop));
    save_materials(w);
    p_.save_state(w);
    list_.save_state(w);
    history_.save_state(w);
    w.put(std::uint8_t(pending_.has_value()));
    if (pending_) pending_->save_state(w);
    w.put(std::uint8_t(rebuild_due_));
    drivers_.save_motions(w);
    w.put_array(lost_);
    drivers_.save_origin(w);
    w.put(std::uint64_t(contacts_));
    w.put(step_);
    w.put(step0_);
    w.put(time0_);
    w.put(std::uint8_t(ready_));
    std::apply([&](const auto&... e) { (save_external(w, e), ...); }, ext_);
    if constexpr (requires { integ_.save_state(w); }) integ_.save_state(w);
  }

  void load_state(io::binary_reader& r) {
    if constexpr (distributed) return load_distributed(r);
    r.expect_tag("simulation");
    const auto hs = r.get<std::uint64_t>("history size");
    const auto ne = r.get<std::uint64_t>("external count");
    if (hs != Law::history_size || ne != sizeof...(Externals))
      r.fail(detail::concat("the file was written by a simulation whose pair law keeps ", hs,
                            " history values and which has ", ne, " external interactions; this one keeps ",
                            Law::history_size, " and has ", sizeof...(Externals)));
    const double dt = r.get<double>("time step"), skin = r.get<double>("skin");
    const auto sort_every = r.get<std::uint64_t>("sort interval");
    const auto loop = r.get<std::int32_t>("force loop");
    if (dt != o_.dt || skin != o_.skin || sort_every != o_.sort_every || loop != std::int32_t(o_.loop))
      r.fail(detail::concat("the file's run used dt = ", dt, " s, skin = ", skin, " m, sort_every = ", sort_every,
                            ", force loop ", loop, "; this simulation has dt = ", o_.dt, " s, skin = ", o_.skin,
                            " m, sort_every = ", o_.sort_every, ", force loop ", std::int32_t(o_.loop),
                            ": construct it with the file's options to continue the run exactly"));
    load_materials(r);
    p_.load_state(r);
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (p_.type()[i] > m_.type_count()) r.fail(detail::concat("particle ", p_.id()[i], " has an undefined type"));
    list_.load_state(r);
    history_.load_state(r, list_.pair_count());
    // files from before pairs were stored in the row of their higher-index
    // particle: the vectorised loop needs that order
    if (!list_.oriented()) history_.rearrange(list_.reorient());
    pending_.reset();
    if (r.get<std::uint8_t>("pending history flag")) {
      pending_.emplace();
      pending_->load_state(r, Law::history_size);
    }
    rebuild_due_ = r.get<std::uint8_t>("rebuild flag") != 0;
    if (!rebuild_due_ && list_.rows() != p_.size()) r.fail("the neighbour list does not cover the particles");
    drivers_.load_motions(r);
    r.get_array(lost_, "lost particles");
    drivers_.load_origin(r, p_);
    contacts_ = std::size_t(r.get<std::uint64_t>("contact count"));
    step_ = r.get<std::int64_t>("step");
    step0_ = r.get<std::int64_t>("clock step");
    time0_ = r.get<double>("clock time");
    // a step count is below 2^62 and a clock starts no later than its steps
    if (step_ < -(std::int64_t(1) << 62) || step_ > (std::int64_t(1) << 62) || step0_ > step_ ||
        step0_ < -(std::int64_t(1) << 62) || !std::isfinite(time0_))
      r.fail(detail::concat("the clock (step ", step_, ", started at step ", step0_, ", time ", time0_,
                            " s) is not a valid one"));
    ready_ = r.get<std::uint8_t>("ready flag") != 0;
    std::apply([&](auto&... e) { (load_external(r, e), ...); }, ext_);
    if constexpr (requires { integ_.load_state(r); }) integ_.load_state(r);
  }

 private:
  template <class, class, class, class...>
  friend class basic_simulation;
  using serial_type = basic_simulation<serial_decomposition, Law, Integrator, Externals...>;

  // Gathers the whole state on process 0 into the serial simulation of the
  // whole bed and writes that.
  void save_distributed(io::binary_writer& w) {
    // the history of every pair with an owned particle, canonical (lower id first)
    pair_history::saved here;
    if (pending_) here = *pending_;
    else if (list_.rows() == p_.size()) history_.save(list_, p_, here, o_.threads);
    std::vector<double> records;
    append_canonical_records(here, Law::history_size, records);
    // wall history onto the particles (only the walls not parked already
    // are unparked afterwards), then the owned particles
    std::array<bool, sizeof...(Externals) + 1> was_parked{};
    {
      std::size_t k = 0;
      std::apply([&](auto&... e) { ((was_parked[k++] = parked_now(e)), ...); }, ext_);
    }
    park_external_history();
    // Before the first rebuild every process may hold the whole bed (then
    // process 0 writes it); once ghosts exist they follow the owned ones.
    const std::size_t rec = p_.record_size();
    const std::size_t owned = share_count();
    std::vector<double> mine(owned * rec);
    for (std::size_t i = 0; i < owned; ++i) p_.pack(i, mine.data() + i * rec);
    std::vector<double> lost;
    for (const lost_particle& q : lost_) pack_lost(q, lost);
    const std::vector<double> all_particles = dec_.gather(mine), all_records = dec_.gather(records),
                              all_lost = dec_.gather(lost);
    // the next free id of the whole run (a process's own may be lower)
    const auto next_id = std::int64_t(dec_.max(double(p_.next_id())));
    if (dec_.rank() == 0) write_whole(w, all_particles, all_records, all_lost, rec, next_id);
    // the walls go on as before: their history was only copied out
    {
      std::size_t k = 0;
      std::apply([&](auto&... e) { ((was_parked[k++] ? void() : unpark_one(e)), ...); }, ext_);
    }
  }

  void write_whole(io::binary_writer& w, const std::vector<double>& all_particles,
                   const std::vector<double>& all_records, const std::vector<double>& all_lost, std::size_t rec,
                   std::int64_t next_id) {
    const std::size_t H = Law::history_size;

    particles whole = p_;
    whole.truncate(0);
    whole.reserve_ids_below(next_id);
    whole.reserve(all_particles.size() / rec);
    for (std::size_t k = 0; k < all_particles.size(); k += rec) whole.append_packed(&all_particles[k]);
    serial_type s = std::apply(
        [&](const auto&... e) { return serial_type(std::move(whole), d_, m_, law_, integ_, o_, e...); }, ext_);
    std::apply([&](auto&... e) { (s.rebuild_one(e), ...); }, s.ext_);  // walls from the parked history
    // one record per pair (a pair across a boundary was kept on both sides)
    s.pending_ = saved_from_records(all_records, {}, H);
    s.rebuild_due_ = true;
    s.drivers_ = drivers_;
    s.lost_.clear();
    for (std::size_t k = 0; k + lost_values <= all_lost.size(); k += lost_values)
      s.lost_.push_back(unpack_lost(&all_lost[k]));
    s.contacts_ = contacts_;
    s.step_ = step_;
    s.step0_ = step0_;
    s.time0_ = time0_;
    s.ready_ = ready_;
    s.save_state(w);
  }

  // Reads a serial-format checkpoint of the whole bed on every process; the
  // next rebuild cuts it into slabs again.
  void load_distributed(io::binary_reader& r) {
    particles none = p_;
    none.truncate(0);
    serial_type s = std::apply(
        [&](const auto&... e) { return serial_type(std::move(none), d_, m_, law_, integ_, o_, e...); }, ext_);
    s.load_state(r);
    pending_.reset();
    if (s.pending_) pending_ = std::move(s.pending_);
    else if (!s.rebuild_due_ && s.list_.rows() == s.p_.size()) pending_ = s.history_.save(s.list_, s.p_, o_.threads);
    p_ = std::move(s.p_);
    m_ = std::move(s.m_);
    ext_ = std::move(s.ext_);
    integ_ = std::move(s.integ_);
    list_ = verlet_list{};
    history_ = pair_history(Law::history_size);
    rebuild_due_ = true;
    drivers_ = std::move(s.drivers_);
    lost_ = dec_.rank() == 0 ? std::move(s.lost_) : std::vector<lost_particle>{};
    contacts_ = s.contacts_;
    step_ = s.step_;
    step0_ = s.step0_;
    time0_ = s.time0_;
    ready_ = s.ready_;
    dec_.restart(start_layout::replicated);
  }

  // A lost particle as doubles, exactly (ids and steps bit for bit).
  static constexpr std::size_t lost_values = 16;
  static void pack_lost(const lost_particle& q, std::vector<double>& out) {
    const particle& a = q.last_state;
    const double v[lost_values] = {std::bit_cast<double>(a.id), double(a.type), a.radius, a.mass,
                                   a.position.x, a.position.y, a.position.z, a.velocity.x, a.velocity.y,
                                   a.velocity.z, a.angular_velocity.x, a.angular_velocity.y, a.angular_velocity.z,
                                   double(a.groups), std::bit_cast<double>(q.step), q.time};
    out.insert(out.end(), v, v + lost_values);
  }
  static lost_particle unpack_lost(const double* v) {
    lost_particle q;
    q.last_state.id = std::bit_cast<std::int64_t>(v[0]);
    q.last_state.type = int(v[1]);
    q.last_state.radius = v[2];
    q.last_state.mass = v[3];
    q.last_state.position = {v[4], v[5], v[6]};
    q.last_state.velocity = {v[7], v[8], v[9]};
    q.last_state.angular_velocity = {v[10], v[11], v[12]};
    q.last_state.groups = std::uint32_t(v[13]);
    q.step = std::bit_cast<std::int64_t>(v[14]);
    q.time = v[15];
    return q;
  }

  template <class E>
  static bool parked_now(const E& e) {
    if constexpr (requires { e.parked(); }) return e.parked();
    else return false;
  }

  template <class E>
  static void unpark_one(E& e) {
    if constexpr (requires { e.unpark_history(); }) e.unpark_history();
  }

  void save_materials(io::binary_writer& w) const {
    const int n = m_.type_count();
    w.put(std::int32_t(n));
    for (int t = 1; t <= n; ++t) w.put(m_.type(t));
    for (int i = 1; i <= n; ++i)
      for (int j = 1; j <= n; ++j) w.put(m_.interaction(i, j));
  }
  void load_materials(io::binary_reader& r) {
    const auto n = r.get<std::int32_t>("material type count");
    if (n < 1 || n > 4096) r.fail(detail::concat(n, " material types is not plausible"));
    std::vector<type_properties> types(static_cast<std::size_t>(n));
    for (auto& t : types) t = r.get<type_properties>("material type");
    std::vector<interaction_properties> inter(std::size_t(n) * std::size_t(n));
    for (auto& q : inter) q = r.get<interaction_properties>("material interaction");
    try {
      material_table m(types, inter[0]);
      for (int i = 1; i <= n; ++i)
        for (int j = 1; j <= n; ++j) m.set_interaction(i, j, inter[std::size_t(i - 1) * std::size_t(n) + std::size_t(j - 1)]);
      m_ = std::move(m);
    } catch (const configuration_error& e) {
      r.fail(detail::concat("the file's material table is invalid: ", e.what()));
    }
  }

  template <class E>
  static void save_external(io::binary_writer& w, const E& e) {
    w.tag("external");
    if constexpr (requires { e.save_state(w); }) e.save_state(w);
  }
  template <class E>
  void load_external(io::binary_reader& r, E& e) {
    r.expect_tag("external");
    if constexpr (requires { e.load_state(r, p_, !rebuild_due_); }) e.load_state(r, p_, !rebuild_due_);
  }


  template <class E>
  void attach_one(E& e, std::size_t& k) {
    if constexpr (requires { e.attach(p_, k); }) e.attach(p_, k);
    ++k;
  }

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
                    p_, list_, history_, m_, law_, d_, o_.dt, true, work_, o_.threads,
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
      contacts_ = compute_pair_forces_simd(p_, list_, history_, m_, law_, d_, o_.dt, update_history, work_, o_.threads).contacts;
    } else {
      p_.zero_forces();
      contacts_ = compute_pair_forces(p_, list_, history_, m_, law_, d_, o_.dt, update_history).contacts;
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
    dec_.add_ghosts_and_list(p_, d_, o_.skin, [&](std::size_t owned) { build_lists(owned); }, step_);
  }

  // The neighbour list of particles [0, owned) and their ghosts, the pair
  // history handed back to it, the walls' near lists.
  void build_lists(std::size_t owned) {
    list_.build(p_, d_, o_.skin, o_.threads, owned);
    history_.restore(list_, p_, d_, saved_, o_.threads);
    std::apply([&](auto&... e) { (rebuild_one(e), ...); }, ext_);
  }

  // Walls' history onto the particles, so it moves with them between processes.
  void park_external_history() {
    std::apply([&](auto&... e) { (park_one(e), ...); }, ext_);
  }
  template <class E>
  void park_one(E& e) {
    if constexpr (requires { e.park_history(p_); }) e.park_history(p_);
  }

  template <class E>
  void rebuild_one(E& e) {
    if constexpr (requires { e.rebuild(p_, m_, o_.skin); }) e.rebuild(p_, m_, o_.skin);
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
  bool profiling_ = false;
  step_profile profile_{};
  driver_set drivers_;
  std::vector<lost_particle> lost_;
  std::optional<pair_history::saved> pending_;
  pair_history::saved saved_;  // the history across a rebuild (scratch, kept for its buffers)
  bool rebuild_due_ = false;
  std::size_t contacts_ = 0;
  std::int64_t step_ = 0, step0_ = 0;
  double time0_ = 0;
  bool ready_ = false;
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

// The time step of the run a checkpoint's "simulation" section was written
// by (reads a copy of the reader): construct with it to load the section,
// then set_time_step to go on with another.
inline double saved_time_step(io::binary_reader r) {
  r.expect_tag("simulation");
  (void)r.get<std::uint64_t>("history size");
  (void)r.get<std::uint64_t>("external count");
  return r.get<double>("time step");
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
