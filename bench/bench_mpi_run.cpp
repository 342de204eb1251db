// Whole-run throughput of the MPI slab decomposition on any bed: the setup
// of bench_run (the seed paper's channel, a 10 m/s piston), cut into one
// slab per process (or a grid of boxes: --grid 1x2x2). Prints the throughput, the particles and ghosts per
// process and the bytes each process sent per step, for the communication
// model in BENCHMARKS.md.
//
// usage: mpirun -np P bench_mpi_run BED.dump STEPS [--threads N] [--rebalance-every N] [--grid PXxPYxPZ]
#include <mpi.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <graindem/decompose/mpi_slabs.hpp>
#include <graindem/graindem.hpp>

#include "benchmark_bed.hpp"

namespace gd = graindem;

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (argc < 3) {
    if (rank == 0) std::fprintf(stderr, "usage: bench_mpi_run BED.dump STEPS [--threads N] [--rebalance-every N] [--grid PXxPYxPZ]\n");
    MPI_Finalize();
    return 2;
  }
  const long steps = std::atol(argv[2]);
  int threads = 1;
  std::size_t rebalance = 10;
  std::array<int, 3> grid{0, 0, 0};
  for (int i = 3; i < argc; i += 2) {
    const std::string a = argv[i];
    const char* value = i + 1 < argc ? argv[i + 1] : nullptr;
    bool ok = value != nullptr;
    if (ok && a == "--threads") threads = std::atoi(value);
    else if (ok && a == "--rebalance-every") rebalance = std::size_t(std::atol(value));
    else if (ok && a == "--grid") ok = std::sscanf(value, "%dx%dx%d", &grid[0], &grid[1], &grid[2]) == 3;
    else ok = false;
    if (!ok) {
      if (rank == 0)
        std::fprintf(stderr, "bench_mpi_run: cannot use option %s %s (--threads N, --rebalance-every N, --grid 1x2x2)\n",
                     a.c_str(), value ? value : "(no value)");
      MPI_Finalize();
      return 2;
    }
  }
  int rc = 0;
  try {
    const bench::benchmark_bed bed = bench::read_bed(argv[1], {});
    auto sim = bench::make_run(gd::mpi_slabs(MPI_COMM_WORLD, {.grid = grid, .rebalance_every = rebalance}), bed.particles, bed,
                               {.dt = 1e-6, .skin = 5e-4, .sort_every = 1, .threads = threads});
    sim.run(0);
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    MPI_Barrier(MPI_COMM_WORLD);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const gd::mpi_slabs& dec = sim.decomposition();
    const double n = dec.sum(double(sim.owned_count()));
    const double ghosts = dec.sum(double(dec.ghosts()));
    const double update_bytes = dec.max(double(dec.sent().ghost_updates) / double(dec.sent().exchanges));
    const double rebuild_bytes = dec.max(double(dec.sent().rebuilds));
    if (rank == 0)
      std::printf("bench_mpi_run: %.0f particles, %ld steps, %d processes x %d threads: %.3f s, %.3f million "
                  "particle-steps/s; %.0f particles and %.0f ghosts per process; per process at most %.0f bytes "
                  "per step in ghost updates and %.0f bytes per step in rebuilds (%zu rebuilds)\n",
                  n, steps, size, gd::thread_count(threads), wall, n * double(steps) / wall / 1e6, n / size,
                  ghosts / size, update_bytes, rebuild_bytes / double(steps + 1), sim.rebuild_count());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "process %d: %s\n", rank, e.what());
    rc = 1;
  }
  MPI_Finalize();
  return rc;
}
