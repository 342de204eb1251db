#pragma once
// How a simulation's particles are spread over processes. The simulation
// calls its decomposition at fixed points of the step: at its end (ghosts
// take their owners' velocities, forces and torques), at the rebuild
// decision (every process must agree), and around the rebuild
// (ghosts are dropped, particles move to the process that owns their
// place, with their contact history, and ghosts are made again).
//
// serial_decomposition is one process holding every particle: each hook is
// empty, and the simulation compiles to exactly the serial step.
// mpi_slabs (decompose/mpi_slabs.hpp) is the MPI one.
#include <concepts>
#include <utility>
#include <cstddef>
#include <vector>

#include <graindem/boundary/domain.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

struct serial_decomposition {
  static constexpr bool distributed = false;
};

// How the particles were handed to the processes of a distributed run:
// every process the same bed, or each its own part.
enum class slab_start { replicated, partitioned };

// A decomposition over processes. Ghosts are the particles of other
// processes near this one's region, stored after the owned ones
// (indices owned() and up); pairs of two ghosts are not listed.
template <class D>
concept distributed_decomposition =
    D::distributed && requires(D& d, const D& cd, particles& p, pair_history::saved& s, const domain& dom,
                               double x, bool flag) {
      { d.any(flag) } -> std::same_as<bool>;                 // true if any process's flag is
      { d.max(x) } -> std::same_as<double>;                  // largest over processes
      { d.exchange_ghosts(p) };                              // ghosts take their owners' state
      { d.drop_ghosts(p) };                                  // before a rebuild
      { d.migrate(p, s, dom) };                              // owned particles to their owners, with history
      { d.add_ghosts(p, dom, x) };                           // ghosts within x of this region
      { cd.owned() } -> std::convertible_to<std::size_t>;    // particles [0, owned()) are this process's
      { cd.rank() } -> std::convertible_to<int>;
      { cd.gather(std::vector<double>{}) } -> std::same_as<std::vector<double>>;  // all to process 0
      { d.restart(slab_start::replicated) };                 // every process holds the whole bed again
      { cd.holds_whole_bed() } -> std::same_as<bool>;         // before the first rebuild of a replicated start
      { cd.ghosts() } -> std::convertible_to<std::size_t>;
      { cd.sum_in_place(std::declval<std::vector<double>&>()) };        // element-wise sums, for the sensors
      { cd.allgather(std::vector<double>{}) } -> std::same_as<std::vector<double>>;
    };

template <class D>
concept decomposition_policy = std::same_as<D, serial_decomposition> || distributed_decomposition<D>;

}  // namespace graindem
