#pragma once
// The dynamic state of a simulation: everything a checkpoint holds and a
// simulation of the same composition continues from bit for bit. The
// simulation (system.hpp) keeps its state here and adds what is fixed at
// composition (domain, pair law, options), scratch space and the
// decomposition; io/simulation_archive.hpp writes and reads a state, and
// decompose/gathered_checkpoint.hpp gathers a distributed run's states into
// the whole bed's.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <graindem/boundary/domain_upkeep.hpp>
#include <graindem/contact/law_coefficients.hpp>
#include <graindem/drive/driver_set.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/verlet_list.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

template <class Law, class Integrator, class... Externals>
struct simulation_state {
  static constexpr std::size_t history_size = Law::history_size;
  static constexpr std::size_t external_count = sizeof...(Externals);

  simulation_state(particles p, material_table m, std::tuple<Externals...> ext, Integrator integ)
      : p_(std::move(p)), m_(std::move(m)), ext_(std::move(ext)), integ_(std::move(integ)) {}

  particles p_;
  material_table m_;
  // The pair law's coefficients derived from m_ (kept current by the
  // simulation), and those a loaded checkpoint was written with, which the
  // simulation holds against its own derivation.
  law_coefficients<Law> coefficients_;
  std::optional<saved_coefficients> file_coefficients_;
  std::tuple<Externals...> ext_;
  Integrator integ_;
  verlet_list list_;
  pair_history history_{Law::history_size};
  // The contact history saved by particle id before a structural change,
  // handed back at the next rebuild (which rebuild_due_ then asks for).
  std::optional<pair_history::saved> pending_;
  bool rebuild_due_ = false;
  driver_set drivers_;
  std::vector<lost_particle> lost_;
  std::size_t contacts_ = 0;
  // the clock: step_ steps, time time0_ at step step0_ (set_time_step starts it again)
  std::int64_t step_ = 0, step0_ = 0;
  double time0_ = 0;
  bool ready_ = false;  // the forces are those of the state (no setup evaluation due)
};

}  // namespace graindem
