#pragma once
// How a simulation's particles are spread over processes. The simulation
// calls its decomposition at fixed points of the step: at its end (ghosts
// take their owners' velocities, forces and torques), at the rebuild
// decision (every process must agree), and around the rebuild (ghosts are
// dropped, particles move to the process that owns their place, with their
// contact history, and ghosts are made again). Measurements over the whole
// bed use its collectives (sum, max, gather, ...).
//
// serial_decomposition is one process holding every particle: its
// collectives return their input and its hooks do nothing, so the serial
// and the distributed run share one code path and the serial one compiles
// to exactly the serial step. mpi_slabs (decompose/mpi_slabs.hpp) is the
// MPI one.
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <graindem/core/domain.hpp>
#include <graindem/io/simulation_archive.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

// How the particles were handed to the processes of a distributed run:
// every process the same bed, or each its own part.
enum class start_layout { replicated, partitioned };

struct serial_decomposition {
  static constexpr bool distributed = false;
  // A checkpoint is this process's whole state as it is.
  using checkpoint = io::simulation_archive;

  // ---- collectives over the one process -------------------------------------
  bool any(bool local) const { return local; }
  double max(double local) const { return local; }
  double min(double local) const { return local; }
  double sum(double local) const { return local; }
  std::uint64_t sum(std::uint64_t local) const { return local; }
  void sum_in_place(std::vector<double>&) const {}
  std::vector<double> gather(std::vector<double> mine) const { return mine; }
  std::vector<double> allgather(std::vector<double> mine) const { return mine; }
  // Runs f; what it throws is the run's error as it is.
  template <class F>
  void together(F&& f, std::int64_t /*step*/) const {
    std::forward<F>(f)();
  }

  int rank() const { return 0; }
  int size() const { return 1; }
  // The one process always holds the whole bed, and owns all of it.
  bool holds_whole_bed() const { return true; }
  std::size_t ghosts() const { return 0; }
  std::size_t owned_of(const particles& p) const { return p.size(); }
  // The particles this process adds to a sum over the whole bed: all of them.
  std::size_t share_of(const particles& p) const { return p.size(); }
  // Whether the bed is yet to be cut into this process's share: never.
  bool share_pending() const { return false; }
  // Particles keep the ids they are given (-1: the next free one).
  static constexpr bool hands_out_ids = false;

  // ---- the step's hooks: nothing moves between processes ---------------------
  // The fields that travel with a particle are made before the first step
  // (the walls' parked history: see boundary/plane_wall.hpp); here none travel.
  template <class Park, class Unpark>
  void prepare_carried_fields(Park&&, Unpark&&) {}
  // Before particles are added or removed.
  template <class Park>
  void before_structural_change(particles&, Park&&) {}
  // The rebuild's domain upkeep (wrapping, lost particles, finiteness).
  template <class Park, class Upkeep>
  void redistribute(particles&, pair_history::saved&, const domain&, Park&&, Upkeep&& upkeep, std::int64_t) {
    std::forward<Upkeep>(upkeep)();
  }
  // Lists the pairs of every particle (build(owned count)).
  template <class Build>
  void add_ghosts_and_list(particles& p, const domain&, double /*skin*/, Build&& build, std::int64_t) {
    std::forward<Build>(build)(p.size());
  }
  void exchange_ghosts(particles&) {}
  void restart(start_layout) {}
};

// Stand-ins for the callables the simulation hands its decomposition's
// hooks, so the concept below can ask for the hooks as the simulation calls
// them: an action (park or unpark the walls' history, the rebuild's upkeep,
// a step's work) and a list build over the first `owned` particles.
namespace decomposition_probe {
struct action {
  void operator()() const {}
};
struct list_build {
  void operator()(std::size_t /*owned*/) const {}
};
}  // namespace decomposition_probe

// A decomposition a simulation can run over: the collectives above and the
// hooks, with the serial one's meaning over several processes. Every member
// the simulation calls is named here, so a decomposition that lacks one is
// refused where it is composed, with the message of basic_simulation.
template <class D>
concept decomposition_policy =
    requires(D& d, const D& cd, particles& p, const particles& cp, pair_history::saved& s, const domain& dom,
             double x, bool flag, std::vector<double>& v, std::int64_t step, decomposition_probe::action act,
             decomposition_probe::list_build build) {
      { D::distributed } -> std::convertible_to<bool>;
      { D::hands_out_ids } -> std::convertible_to<bool>;
      typename D::checkpoint;                                 // saves and loads a simulation's state
      { cd.any(flag) } -> std::same_as<bool>;                 // true if any process's flag is
      { cd.max(x) } -> std::same_as<double>;                  // largest over processes
      { cd.min(x) } -> std::same_as<double>;                  // smallest over processes
      { cd.sum(x) } -> std::same_as<double>;
      { cd.sum_in_place(v) };                                 // element-wise sums
      { cd.gather(std::vector<double>{}) } -> std::same_as<std::vector<double>>;     // all to process 0
      { cd.allgather(std::vector<double>{}) } -> std::same_as<std::vector<double>>;  // all to every process
      { cd.rank() } -> std::convertible_to<int>;
      { cd.size() } -> std::convertible_to<int>;
      { cd.holds_whole_bed() } -> std::same_as<bool>;         // every particle here (a replicated start, or serial)
      { cd.ghosts() } -> std::convertible_to<std::size_t>;
      { cd.owned_of(cp) } -> std::convertible_to<std::size_t>;  // particles [0, owned) are this process's
      { cd.share_of(cp) } -> std::convertible_to<std::size_t>;  // particles [0, share) count in a sum over the bed
      { cd.share_pending() } -> std::same_as<bool>;           // the bed is yet to be cut into shares
      { cd.together(act, step) };                             // runs it on every process; an error is all of theirs
      { d.exchange_ghosts(p) };                               // ghosts take their owners' state
      { d.restart(start_layout::replicated) };                // every process holds the whole bed again
      { d.prepare_carried_fields(act, act) };                 // park, unpark: fields that travel with a particle
      { d.before_structural_change(p, act) };                 // before particles are added or removed
      { d.redistribute(p, s, dom, act, act, step) };          // the rebuild: particles to their owners, history too
      { d.add_ghosts_and_list(p, dom, x, build, step) };      // ghosts made, then the pairs listed
    };

// A decomposition over several processes. Ghosts are the particles of other
// processes near this one's region, stored after the owned ones (indices
// owned_of(p) and up); pairs of two ghosts are not listed.
template <class D>
concept distributed_decomposition = decomposition_policy<D> && D::distributed;

}  // namespace graindem
