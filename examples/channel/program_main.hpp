#pragma once
// main() of a channel program, serial or, built with GRAINDEM_EXAMPLE_MPI
// (mpi_prepare, mpi_shock, mpi_sweep), on MPI processes: every process
// runs the same program on its share of the bed, process 0 writes the
// files, and the exit status is the worst of any process.
#if defined(GRAINDEM_EXAMPLE_MPI)
#include <mpi.h>
#include <graindem/decompose/mpi_slabs.hpp>
#endif

#include <cstdio>
#include <exception>

#include "../common/stop_signals.hpp"

namespace channel_example {

// Whether this process writes the files and prints (process 0; a serial program always).
inline bool is_root() {
#if defined(GRAINDEM_EXAMPLE_MPI)
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank == 0;
#else
  return true;
#endif
}

// Runs program(argc, argv) -> exit status; an exception is printed and
// gives status 1 (under MPI it stops every process: a failure on one only,
// a file it cannot write, must not leave the others waiting). SIGTERM,
// SIGINT and SIGUSR1 are caught (stop_signals.hpp): the program stops at
// its next resumable point; one thrown out of a stage without such a point
// (stopped_by_signal) ends it with 128 + N.
template <class Program>
int run_main(int argc, char** argv, Program&& program) {
#if defined(GRAINDEM_EXAMPLE_MPI)
  MPI_Init(&argc, &argv);
  graindem_programs::catch_stop_signals();
  int status = 1;
  try {
    status = program(argc, argv);
  } catch (const graindem_programs::stopped_by_signal& e) {
    if (is_root()) std::fprintf(stderr, "%s\n", e.what());
    status = graindem_programs::stopped_status(e.signal);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  int worst = 0;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
#else
  graindem_programs::catch_stop_signals();
  try {
    return program(argc, argv);
  } catch (const graindem_programs::stopped_by_signal& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return graindem_programs::stopped_status(e.signal);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
#endif
}

}  // namespace channel_example
