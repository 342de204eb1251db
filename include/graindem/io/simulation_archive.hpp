#pragma once
// A simulation's checkpoint section ("simulation"): its state
// (simulation_state.hpp), each component saving itself through the archive
// (core/archive.hpp), and the options a run must share to continue exactly.
//
//   tag "simulation"; history values per pair, external count; dt, skin,
//   sort interval, force loop; materials (-2, then the table), the pair
//   law's coefficient table (names, then values); particles; neighbour list; pair
//   history; the pending history (flag, then the saved rows); the rebuild
//   flag; prescribed motions; lost particles; the drivers' origin field;
//   contact count; step, clock step, clock time; the ready flag; each
//   external interaction (tag "external", then its own state); the
//   integrator's state, if it keeps one.
//
// simulation_archive is the serial decomposition's checkpoint: the process
// holds the whole state and writes it as it is. A distributed run gathers
// its processes' states into the same section (decompose/gathered_checkpoint.hpp),
// so a checkpoint is read by any number of processes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <vector>

#include <graindem/core/archive.hpp>
#include <graindem/core/error.hpp>
#include <graindem/io/binary_archive.hpp>
#include <graindem/boundary/external_hooks.hpp>
#include <graindem/contact/law_coefficients.hpp>
#include <graindem/material/material_table.hpp>

namespace graindem::io {

struct simulation_archive {
  // The decomposition's checkpoint hooks (see basic_simulation::save_state).
  template <archive_writer W, class State, class Options, class Decomposition>
  static void save(W& w, const State& s, const Options& o, const Decomposition&) {
    write(w, s, o);
  }
  template <archive_reader R, class State, class Options, class Decomposition>
  static void load(R& r, State& s, const Options& o, Decomposition&) {
    read(r, s, o);
  }

  template <archive_writer W, class State, class Options>
  static void write(W& w, const State& s, const Options& o) {
    w.tag("simulation");
    w.put(std::uint64_t(State::history_size));
    w.put(std::uint64_t(State::external_count));
    w.put(o.dt);
    w.put(o.skin);
    w.put(std::uint64_t(o.sort_every));
    w.put(std::int32_t(o.loop));
    // a negative count marks materials followed by the law's coefficients
    // (files without them are read too)
    w.put(std::int32_t(-2));
    save_materials(w, s.m_);
    save_coefficient_table(w, save_coefficients(s.coefficients_));
    s.p_.save_state(w);
    s.list_.save_state(w);
    s.history_.save_state(w);
    w.put(std::uint8_t(s.pending_.has_value()));
    if (s.pending_) s.pending_->save_state(w);
    w.put(std::uint8_t(s.rebuild_due_));
    s.drivers_.save_motions(w);
    w.put_array(s.lost_);
    s.drivers_.save_origin(w);
    w.put(std::uint64_t(s.contacts_));
    w.put(s.step_);
    w.put(s.step0_);
    w.put(s.time0_);
    w.put(std::uint8_t(s.ready_));
    std::apply([&](const auto&... e) { (save_external(w, e), ...); }, s.ext_);
    if constexpr (requires { s.integ_.save_state(w); }) s.integ_.save_state(w);
  }

  // Reads into `s`, whose composition must be the file's and whose options
  // `o` the file's run's.
  template <archive_reader R, class State, class Options>
  static void read(R& r, State& s, const Options& o) {
    r.expect_tag("simulation");
    const auto hs = r.template get<std::uint64_t>("history size");
    const auto ne = r.template get<std::uint64_t>("external count");
    if (hs != State::history_size || ne != State::external_count)
      r.fail(graindem::detail::concat("the file was written by a simulation whose pair law keeps ", hs,
                                      " history values and which has ", ne, " external interactions; this one keeps ",
                                      State::history_size, " and has ", State::external_count));
    const double dt = r.template get<double>("time step"), skin = r.template get<double>("skin");
    const auto sort_every = r.template get<std::uint64_t>("sort interval");
    const auto loop = r.template get<std::int32_t>("force loop");
    if (dt != o.dt || skin != o.skin || sort_every != o.sort_every || loop != std::int32_t(o.loop))
      r.fail(graindem::detail::concat("the file's run used dt = ", dt, " s, skin = ", skin, " m, sort_every = ",
                                      sort_every, ", force loop ", loop, "; this simulation has dt = ", o.dt,
                                      " s, skin = ", o.skin, " m, sort_every = ", o.sort_every, ", force loop ",
                                      std::int32_t(o.loop),
                                      ": construct it with the file's options to continue the run exactly"));
    s.file_coefficients_.reset();
    auto n = r.template get<std::int32_t>("material type count");
    const bool with_coefficients = n == -2;
    if (with_coefficients) n = r.template get<std::int32_t>("material type count");
    load_materials(r, n, s.m_);
    if (with_coefficients) s.file_coefficients_ = load_coefficient_table(r);
    s.p_.load_state(r);
    for (std::size_t i = 0; i < s.p_.size(); ++i)
      if (s.p_.type()[i] > s.m_.type_count())
        r.fail(graindem::detail::concat("particle ", s.p_.id()[i], " has an undefined type"));
    s.list_.load_state(r);
    s.history_.load_state(r, s.list_.pair_count());
    // files from before pairs were stored in the row of their higher-index
    // particle: the vectorised loop needs that order
    if (!s.list_.oriented()) s.history_.rearrange(s.list_.reorient());
    s.pending_.reset();
    if (r.template get<std::uint8_t>("pending history flag")) {
      s.pending_.emplace();
      s.pending_->load_state(r, State::history_size);
    }
    s.rebuild_due_ = r.template get<std::uint8_t>("rebuild flag") != 0;
    if (!s.rebuild_due_ && s.list_.rows() != s.p_.size()) r.fail("the neighbour list does not cover the particles");
    s.drivers_.load_motions(r);
    r.get_array(s.lost_, "lost particles");
    s.drivers_.load_origin(r, s.p_);
    s.contacts_ = std::size_t(r.template get<std::uint64_t>("contact count"));
    s.step_ = r.template get<std::int64_t>("step");
    s.step0_ = r.template get<std::int64_t>("clock step");
    s.time0_ = r.template get<double>("clock time");
    // a step count is below 2^62 and a clock starts no later than its steps
    constexpr std::int64_t limit = std::int64_t(1) << 62;
    if (s.step_ < -limit || s.step_ > limit || s.step0_ > s.step_ || s.step0_ < -limit || !std::isfinite(s.time0_))
      r.fail(graindem::detail::concat("the clock (step ", s.step_, ", started at step ", s.step0_, ", time ", s.time0_,
                                      " s) is not a valid one"));
    s.ready_ = r.template get<std::uint8_t>("ready flag") != 0;
    std::apply([&](auto&... e) { (load_external(r, e, s), ...); }, s.ext_);
    if constexpr (requires { s.integ_.load_state(r); }) s.integ_.load_state(r);
  }

 private:
  template <archive_writer W>
  static void save_materials(W& w, const material_table& m) {
    const int n = m.type_count();
    w.put(std::int32_t(n));
    for (int t = 1; t <= n; ++t) w.put(m.type(t));
    for (int i = 1; i <= n; ++i)
      for (int j = 1; j <= n; ++j) w.put(m.interaction(i, j));
  }
  template <archive_reader R>
  static void load_materials(R& r, std::int32_t n, material_table& into) {
    if (n < 1 || n > 4096) r.fail(graindem::detail::concat(n, " material types is not plausible"));
    std::vector<type_properties> types(static_cast<std::size_t>(n));
    for (auto& t : types) t = r.template get<type_properties>("material type");
    std::vector<interaction_properties> inter(std::size_t(n) * std::size_t(n));
    for (auto& q : inter) q = r.template get<interaction_properties>("material interaction");
    try {
      material_table m(types, inter[0]);
      for (int i = 1; i <= n; ++i)
        for (int j = 1; j <= n; ++j)
          m.set_interaction(i, j, inter[std::size_t(i - 1) * std::size_t(n) + std::size_t(j - 1)]);
      into = std::move(m);
    } catch (const configuration_error& e) {
      r.fail(graindem::detail::concat("the file's material table is invalid: ", e.what()));
    }
  }

  template <archive_writer W>
  static void save_coefficient_table(W& w, const saved_coefficients& t) {
    w.put(std::int32_t(t.type_count));
    w.put(std::uint64_t(t.names.size()));
    for (const auto& n : t.names) w.put_string(n);
    w.put_array(t.values);
  }
  template <archive_reader R>
  static saved_coefficients load_coefficient_table(R& r) {
    saved_coefficients t;
    t.type_count = r.template get<std::int32_t>("coefficient table type count");
    const auto fields = r.template get<std::uint64_t>("coefficient count");
    if (t.type_count < 1 || t.type_count > 4096 || fields > 4096)
      r.fail(graindem::detail::concat("a coefficient table of ", fields, " fields for ", t.type_count,
                                      " types is not plausible"));
    for (std::uint64_t k = 0; k < fields; ++k) t.names.push_back(r.get_string("coefficient name"));
    r.get_array(t.values, "coefficient values");
    if (t.values.size() != fields * std::uint64_t(t.type_count) * std::uint64_t(t.type_count))
      r.fail(graindem::detail::concat("the coefficient table holds ", t.values.size(), " values, not ", fields, " for each of ",
                                      t.type_count, " x ", t.type_count, " type pairs"));
    return t;
  }

  template <archive_writer W, class E>
  static void save_external(W& w, const E& e) {
    w.tag("external");
    if constexpr (hooks_of<E>().checkpointed) {
      if constexpr (requires { e.save_state(w); }) {
        e.save_state(w);
      } else {
        // an interaction that saves to a binary_writer only (what its hooks
        // declare), into another writer: through one, byte for byte
        io::binary_writer own;
        e.save_state(own);
        own.for_each_block([&](const unsigned char* d, std::size_t n) {
          for (std::size_t k = 0; k < n; ++k) w.put(d[k]);
        });
      }
    }
  }
  template <archive_reader R, class E, class State>
  static void load_external(R& r, E& e, const State& s) {
    r.expect_tag("external");
    // a wall's near list is current only if the particle list is
    if constexpr (hooks_of<E>().checkpointed) e.load_state(r, s.p_, !s.rebuild_due_);
  }
};

}  // namespace graindem::io

namespace graindem {

// The time step of the run a checkpoint's "simulation" section was written
// by (reads a copy of the reader): construct with it to load the section,
// then set_time_step to go on with another.
inline double saved_time_step(io::binary_reader r) {
  r.expect_tag("simulation");
  (void)r.get<std::uint64_t>("history size");
  (void)r.get<std::uint64_t>("external count");
  return r.get<double>("time step");
}

}  // namespace graindem
