#pragma once
// Failures of an MPI test program: each process reports what it saw, and
// the exit status counts every process's failures.
#include <mpi.h>

#include <cstdio>
#include <exception>
#include <string>

namespace mpi_test {

inline int failures = 0;

inline void expect(bool ok, int rank, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "FAILED on process %d: %s\n", rank, what.c_str());
    ++failures;
  }
}

inline void failed(int rank, const std::exception& e) {
  std::fprintf(stderr, "process %d: %s\n", rank, e.what());
  ++failures;
}

// Collective: the failures of all processes; finalises MPI and returns the
// program's exit status.
inline int finish() {
  int all = 0;
  MPI_Allreduce(&failures, &all, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  MPI_Finalize();
  return all == 0 ? 0 : 1;
}

}  // namespace mpi_test
