// Checkpoints of the MPI slab decomposition: a file written by P processes
// is read by any number of processes, serial included, and both continue the
// same run. `write` runs STEPS steps on the benchmark bed, saves FILE (on
// process 0) and loads it back; `read` (any process count, after a `write`)
// loads FILE. Then the distributed run and a serial run loading FILE both
// run STEPS steps and are compared (1e-12) with each other and with the
// uninterrupted serial run given a rebuild at the same step.
//
// usage: test_mpi_checkpoint BED.dump STEPS write|read FILE
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <graindem/decompose/mpi_slabs.hpp>
#include <graindem/graindem.hpp>

#include "against_serial.hpp"
#include "benchmark_bed.hpp"

namespace gd = graindem;

namespace {

template <class Serial, class Parallel>
bool same_run(const Serial& serial, const Parallel& parallel, const std::string& what) {
  const gd::mpi_slabs& dec = parallel.decomposition();
  const mpi_test::run_difference d = mpi_test::against_serial(serial, parallel);
  const double owned = dec.sum(double(parallel.owned_count()));
  const bool ok = owned == double(serial.state().size()) && d.within(1e-12);
  if (dec.rank() == 0)
    std::printf("%s, step %lld, %d processes: %.0f owned of %zu, %.0f unknown to the serial run; largest difference: "
                "position %.3g diameters, velocity %.3g, angular velocity %.3g: %s\n",
                what.c_str(), (long long)parallel.step_count(), dec.size(), owned, serial.state().size(), d.unknown,
                d.position, d.velocity, d.angular_velocity, ok ? "ok" : "FAILED");
  return ok;
}

template <class Sim>
void load(Sim& sim, const std::string& path) {
  gd::io::checkpoint_reader r(path);
  auto in = r.section("simulation");
  sim.load_state(in);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int rc = 0;
  if (argc < 5) {
    if (rank == 0) std::fprintf(stderr, "usage: test_mpi_checkpoint BED.dump STEPS write|read FILE\n");
    MPI_Finalize();
    return 2;
  }
  try {
    const long steps = std::atol(argv[2]);
    const std::string mode = argv[3], path = argv[4];
    const bench::benchmark_bed bed = bench::read_bed(argv[1], {});
    const gd::simulation_options o{.dt = 1e-6, .skin = 5e-4, .sort_every = 1};
    auto parallel = bench::make_run(gd::mpi_slabs(MPI_COMM_WORLD, {.rebalance_every = 1}), bed.particles, bed, o);
    auto serial = bench::make_run(gd::particles{}, bed, o);
    if (mode == "write") {
      parallel.run(steps);
      gd::io::checkpoint_writer w;
      parallel.save_state(w.section("simulation"));
      if (rank == 0) w.write(path);
      MPI_Barrier(MPI_COMM_WORLD);
    }
    load(parallel, path);
    load(serial, path);
    parallel.run(steps);
    serial.run(steps);
    // The run without a checkpoint but with a rebuild forced at the same
    // step (loading rebuilds, which drops the history of pairs that are
    // apart; 6.4e-4 in velocity by the end, against the run that never
    // rebuilt there): both loaded runs must continue exactly it, so nothing
    // of the state (pair and wall history above all) was lost in the file.
    auto forced = bench::make_run(bed.particles, bed, o);
    forced.run(steps);
    forced.add_particles({});
    forced.run(steps);
    const bool a = same_run(serial, parallel, "a distributed and a serial run loading the file (" + mode + ")");
    const bool b = same_run(forced, parallel, "the distributed run loading the file and the serial run with a rebuild there");
    rc = a && b ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "process %d: %s\n", rank, e.what());
    rc = 1;
  }
  int all = 0;
  MPI_Allreduce(&rc, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return all;
}
