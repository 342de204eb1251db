#pragma once
// The checkpoint of a distributed run: the file a serial run of the whole
// bed would write, so a checkpoint written by any number of processes is
// read by any other number, serial included (a distributed decomposition's
// `checkpoint`; see decompose/mpi_slabs.hpp).
//
// Saving is collective and writes on process 0 only (call
// checkpoint_writer::write there alone): the particles every process owns,
// with the walls' contact history parked on them, the contact history of
// every process by particle id (one record per pair: a pair across a
// boundary is kept on both sides) and its lost particles are gathered into
// the state of the whole bed, with a rebuild pending. Loading reads such a
// file (or any serial checkpoint) on every process, which keeps its share
// of the bed at the next rebuild.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

#include <graindem/boundary/domain_upkeep.hpp>
#include <graindem/boundary/external_hooks.hpp>
#include <graindem/boundary/force_context.hpp>
#include <graindem/core/archive.hpp>
#include <graindem/decompose/serial.hpp>
#include <graindem/io/simulation_archive.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/pair_records.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

namespace detail {
// A lost particle as doubles, exactly (ids and steps bit for bit).
inline constexpr std::size_t lost_values = 16;
inline void pack_lost(const lost_particle& q, std::vector<double>& out) {
  const particle& a = q.last_state;
  const double v[lost_values] = {std::bit_cast<double>(a.id), double(a.type), a.radius, a.mass,
                                 a.position.x, a.position.y, a.position.z, a.velocity.x, a.velocity.y,
                                 a.velocity.z, a.angular_velocity.x, a.angular_velocity.y, a.angular_velocity.z,
                                 double(a.groups), std::bit_cast<double>(q.step), q.time};
  out.insert(out.end(), v, v + lost_values);
}
inline lost_particle unpack_lost(const double* v) {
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
}  // namespace detail

struct gathered_checkpoint {
  template <archive_writer W, class State, class Options, class Decomposition>
  static void save(W& w, const State& s, const Options& o, const Decomposition& dec) {
    constexpr std::size_t H = State::history_size;
    // the history of every pair with an owned particle, canonical (lower id first)
    pair_history::saved here;
    if (s.pending_) here = *s.pending_;
    else if (s.list_.rows() == s.p_.size()) s.history_.save(s.list_, s.p_, here, o.threads);
    std::vector<double> records;
    append_canonical_records(here, H, records);
    // the walls' history onto a copy of the particles (the run goes on with
    // its own), then the particles this process counts
    particles parked = s.p_;
    auto ext = s.ext_;
    std::apply([&](auto&... e) { (detail::park_history(e, parked), ...); }, ext);
    const std::size_t rec = parked.record_size(), owned = dec.share_of(parked);
    std::vector<double> mine(owned * rec);
    for (std::size_t i = 0; i < owned; ++i) parked.pack(i, mine.data() + i * rec);
    std::vector<double> lost;
    for (const lost_particle& q : s.lost_) detail::pack_lost(q, lost);
    const std::vector<double> all_particles = dec.gather(mine), all_records = dec.gather(records),
                              all_lost = dec.gather(lost);
    // the next free id of the whole run (a process's own may be lower)
    const auto next_id = std::int64_t(dec.max(double(s.p_.next_id())));
    if (dec.rank() != 0) return;

    particles whole = std::move(parked);
    whole.truncate(0);
    whole.reserve_ids_below(next_id);
    whole.reserve(all_particles.size() / rec);
    for (std::size_t k = 0; k < all_particles.size(); k += rec) whole.append_packed(&all_particles[k]);
    State all(std::move(whole), s.m_, std::move(ext), s.integ_);
    all.coefficients_ = s.coefficients_;
    // the walls' near lists from the history parked on the particles
    std::apply([&](auto&... e) { (detail::rebuild_near(e, all.p_, all.m_, o.skin), ...); }, all.ext_);
    // one record per pair (a pair across a boundary was kept on both sides)
    all.pending_ = saved_from_records(all_records, {}, H);
    all.rebuild_due_ = true;
    all.drivers_ = s.drivers_;
    for (std::size_t k = 0; k + detail::lost_values <= all_lost.size(); k += detail::lost_values)
      all.lost_.push_back(detail::unpack_lost(&all_lost[k]));
    all.contacts_ = s.contacts_;
    all.step_ = s.step_;
    all.step0_ = s.step0_;
    all.time0_ = s.time0_;
    all.ready_ = s.ready_;
    io::simulation_archive::write(w, all, o);
  }

  // Reads a serial-format checkpoint of the whole bed on every process; the
  // next rebuild cuts it into this process's share again.
  template <archive_reader R, class State, class Options, class Decomposition>
  static void load(R& r, State& s, const Options& o, Decomposition& dec) {
    particles none = s.p_;
    none.truncate(0);
    State all(std::move(none), s.m_, s.ext_, s.integ_);
    io::simulation_archive::read(r, all, o);
    // the contact history by particle id, for the rebuild
    if (!all.pending_ && !all.rebuild_due_ && all.list_.rows() == all.p_.size())
      all.pending_ = all.history_.save(all.list_, all.p_, o.threads);
    all.list_ = verlet_list{};
    all.history_ = pair_history(State::history_size);
    all.rebuild_due_ = true;
    if (dec.rank() != 0) all.lost_.clear();
    s = std::move(all);
    dec.restart(start_layout::replicated);
  }
};

}  // namespace graindem
