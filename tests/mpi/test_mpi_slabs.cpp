// The MPI slab decomposition against the serial run, on the benchmark bed
// (the seed paper's channel, a 10 m/s piston): run with mpirun -np 1, 2, 3.
// Every process also runs the whole bed serially and compares its owned
// particles with the serial ones by id after each stage.
//
// usage: test_mpi_slabs BED.dump STEPS [REBALANCE_EVERY] [plain|jump|nan] [THREADS] [GRID]
//
// GRID (e.g. 2x1x1) cuts the bed into a grid of boxes instead of slabs along
// y: along the periodic x, each end box takes ghosts from the box at the
// other end; with 2 along x each process is both neighbours of the other.
//
// With `jump`, half way the slab boundaries move by 2 cm (far more than a
// ghost layer), so particles touching the floor move to processes that never
// saw them, with their pair and wall history, and both runs restart with a
// setup evaluation, as after any outside change. A restart amplifies
// round-off: the serial run's own two force loops (reference and
// vectorised, which sum in different orders) differ by 1.4e-12 in velocity
// after the same 1,000 steps with the same restart. So the jump run is held
// to 1e-10, the plain run to 1e-12.
//
// With `nan`, after 10 steps one particle, owned by the last process, is
// given a NaN velocity: every process must stop with an instability_error
// at the next rebuild, none may hang in a collective call.
#include <mpi.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <graindem/decompose/mpi_slabs.hpp>
#include <graindem/graindem.hpp>

#include "against_serial.hpp"
#include "test_report.hpp"
#include "benchmark_bed.hpp"

namespace gd = graindem;

namespace {

using mpi_test::expect;

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (argc < 3) {
    if (rank == 0) std::fprintf(stderr, "usage: test_mpi_slabs BED.dump STEPS [REBALANCE_EVERY]\n");
    MPI_Finalize();
    return 2;
  }
  const long steps = std::atol(argv[2]);
  const std::size_t rebalance = argc > 3 ? std::size_t(std::atol(argv[3])) : 1;
  const bool jump = argc > 4 && std::string(argv[4]) == "jump";
  const bool nan = argc > 4 && std::string(argv[4]) == "nan";
  const int threads = argc > 5 ? std::atoi(argv[5]) : 1;
  std::array<int, 3> grid{0, 0, 0};
  if (argc > 6 && std::sscanf(argv[6], "%dx%dx%d", &grid[0], &grid[1], &grid[2]) != 3) {
    if (rank == 0) std::fprintf(stderr, "test_mpi_slabs: GRID must read like 2x1x1, not %s\n", argv[6]);
    MPI_Finalize();
    return 2;
  }
  const double tolerance = jump ? 1e-10 : 1e-12;
  try {
    try {
      gd::mpi_slabs wrong(MPI_COMM_WORLD, {.grid = {size + 1, 1, 1}});
      expect(false, rank, "a grid of size + 1 processes was accepted");
    } catch (const gd::configuration_error& e) {
      expect(std::string(e.what()).find("multiply to " + std::to_string(size)) != std::string::npos, rank,
             std::string("the wrong grid's message does not say what is needed: ") + e.what());
    }
    const bench::benchmark_bed bed = bench::read_bed(argv[1], {});
    const gd::simulation_options o{.dt = 1e-6, .skin = 5e-4, .sort_every = 1};
    auto serial = bench::make_run(bed.particles, bed, o);
    gd::simulation_options po = o;
    po.threads = threads;  // the vectorised loop is bit-identical for any thread count
    auto parallel = bench::make_run(gd::mpi_slabs(MPI_COMM_WORLD, {.grid = grid, .rebalance_every = rebalance}), bed.particles, bed, po);
    const double diameter = 2 * bed.particles.max_radius();
    const std::size_t n = bed.particles.size();
    std::int64_t top_id = 0;
    for (std::size_t i = 0; i < n; ++i) top_id = std::max(top_id, bed.particles.id()[i]);

    if (nan) {
      parallel.run(10);
      const gd::particles& q = parallel.state();
      std::int64_t victim = -1;
      if (rank == size - 1 && parallel.owned_count() > 0) victim = q.id()[parallel.owned_count() / 2];
      bool stopped = false;
      std::string message;
      try {
        gd::particles& m = parallel.modify();
        if (victim >= 0) m.set_velocity(std::size_t(m.index_of(victim)), {std::nan(""), 0, 0});
        parallel.run(5);
      } catch (const gd::instability_error& e) {
        stopped = true;
        message = e.what();
      }
      expect(stopped, rank, "the run went on after a NaN velocity");
      if (victim >= 0)
        expect(message.find("particle " + std::to_string(victim)) != std::string::npos, rank,
               "the owner's message does not name the particle: " + message);
      if (rank == 0) std::printf("NaN on process %d: every process stopped; process 0 says: %s\n", size - 1,
                                 message.c_str());
      return mpi_test::finish();
    }
    const long stages[] = {1, 10, steps / 2, steps};
    long done = 0;
    for (const long upto : stages) {
      if (upto <= done) continue;
      if (jump && done == steps / 2 && size > 1) {
        std::vector<double> inner(parallel.decomposition().bounds().begin() + 1,
                                  parallel.decomposition().bounds().end() - 1);
        for (double& x : inner) x += 0.02;
        parallel.decomposition().set_bounds(inner);
        parallel.modify();
        serial.modify();
      }
      serial.run(upto - done);
      parallel.run(upto - done);
      done = upto;
      const gd::particles& b = parallel.state();
      const gd::mpi_slabs& dec = parallel.decomposition();
      // every particle owned by exactly one process
      std::vector<int> owners(std::size_t(top_id) + 1, 0), total(owners.size(), 0);
      for (std::size_t i = 0; i < parallel.owned_count(); ++i) ++owners[std::size_t(b.id()[i])];
      MPI_Allreduce(owners.data(), total.data(), int(owners.size()), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
      std::size_t wrong = 0;
      for (std::size_t i = 0; i < n; ++i) wrong += total[std::size_t(bed.particles.id()[i])] != 1;
      expect(wrong == 0, rank, std::to_string(wrong) + " particles not owned by exactly one process at step " +
                                   std::to_string(done));
      // the owned particles against the serial run
      const mpi_test::run_difference diff = mpi_test::against_serial(serial, parallel);
      expect(diff.unknown == 0, rank, "particles unknown to the serial run");
      const double dx = diff.position, dv = diff.velocity, dw = diff.angular_velocity, df = diff.force;
      // the sensors of the whole bed, reduced over the processes
      {
        namespace an = gd::analyze;
        const an::sensor_grid grid({.y_hi = 0.2, .z_hi = 0.15, .width = 0.02, .inside_bins = true});
        const an::grid_sample gs = grid.sample(serial), gp = grid.sample(parallel);
        // each quantity's difference against its largest value over the bins
        double worst = 0;
        for (std::size_t q = 0; q < gs.count.size(); ++q)
          expect(gs.count[q] == gp.count[q], rank, "sensor bin " + std::to_string(q) + " counts " +
                                                        std::to_string(gp.count[q]) + " particles, the serial run " +
                                                        std::to_string(gs.count[q]));
        for (std::size_t q = 0; q < gs.count.size(); ++q)
          expect(gs.inside.count[q] == gp.inside.count[q], rank,
                 "sensor bin " + std::to_string(q) + " counts " + std::to_string(gp.inside.count[q]) +
                     " particles wholly inside, the serial run " + std::to_string(gs.inside.count[q]));
        for (const auto& [a, b] : {std::pair{&gs.vy, &gp.vy}, std::pair{&gs.stress[1], &gp.stress[1]},
                                   std::pair{&gs.force, &gp.force}, std::pair{&gs.overlap, &gp.overlap},
                                   std::pair{&gs.overlap_pp, &gp.overlap_pp},
                                   std::pair{&gs.inside.overlap_pp, &gp.inside.overlap_pp},
                                   std::pair{&gs.inside.vy, &gp.inside.vy}}) {
          double scale = 0, diff = 0;
          for (std::size_t q = 0; q < a->size(); ++q) {
            scale = std::max(scale, std::fabs((*a)[q]));
            diff = std::max(diff, std::fabs((*a)[q] - (*b)[q]));
          }
          worst = std::max(worst, diff / scale);
        }
        const an::sensor_columns columns({.y_hi = 0.2, .top = 20, .width = 0.02});
        const std::vector<double> hs = columns.sample(serial.state()), hp = columns.sample_of(parallel, 20);
        double worst_h = 0;
        for (std::size_t c = 0; c < hs.size(); ++c) worst_h = std::max(worst_h, std::fabs(hs[c] - hp[c]) / diameter);
        const an::tracers followed({1, 5000, 15000, 28000});
        const auto ts = followed.sample(serial.state()), tp = followed.sample_of(parallel);
        double worst_t = 0;
        for (std::size_t k = 0; k < ts.size(); ++k) {
          expect(ts[k].present == tp[k].present, rank, "tracer " + std::to_string(ts[k].id) + " presence differs");
          worst_t = std::max(worst_t, gd::norm(ts[k].position - tp[k].position) / diameter);
        }
        if (rank == 0)
          std::printf("  sensors: grid means differ by %.3g (relative), column heights by %.3g diameters, tracers "
                      "by %.3g diameters\n", worst, worst_h, worst_t);
        expect(worst < 1e-11 && worst_h < 1e-12 && worst_t < 1e-12, rank,
               "the reduced sensors differ from the serial run's at step " + std::to_string(done));
      }
      const double owned = dec.sum(double(parallel.owned_count()));
      const double ghosts = dec.sum(double(dec.ghosts()));
      if (rank == 0)
        std::printf("step %ld, %d processes: %.0f owned, %.0f ghosts; largest difference from the serial run: "
                    "position %.3g diameters, velocity %.3g, angular velocity %.3g, force %.3g (of the largest)\n",
                    done, size, owned, ghosts, dx, dv, dw, df);
      expect(owned == double(n), rank, "the processes own " + std::to_string(owned) + " particles, not " +
                                           std::to_string(n));
      expect(dx <= tolerance && dv <= tolerance && dw <= tolerance, rank,
             std::string("trajectories differ from the serial run by more than ") + (jump ? "1e-10" : "1e-12") +
                 " at step " + std::to_string(done));
    }
    const gd::mpi_slabs& dec = parallel.decomposition();
    const double updates = dec.sum(double(dec.sent().ghost_updates)) / double(std::max<std::uint64_t>(1, dec.sent().exchanges));
    const double rebuild_bytes = dec.sum(double(dec.sent().rebuilds));
    const double builds = double(parallel.rebuild_count());
    const double migrated = dec.sum(double(dec.sent().migrated));
    if (rank == 0)
      std::printf("communication: %.0f bytes per step in ghost updates (all processes), %.0f bytes per rebuild "
                  "(%.0f rebuilds), %.0f particles migrated; slab boundaries:", updates, rebuild_bytes / builds, builds,
                  migrated);
    if (size > 1) expect(migrated > 0, rank, "no particle changed process: migration is untested by this run");
    if (rank == 0) {
      for (const gd::axis a : {gd::axis::x, gd::axis::y, gd::axis::z}) {
        const std::vector<double>& b = dec.bounds(a);
        if (b.size() < 3) continue;
        std::printf(" %c", "xyz"[int(a)]);
        for (std::size_t r = 1; r + 1 < b.size(); ++r) std::printf(" %.4f", b[r]);
      }
      std::printf(" m\n");
    }
  } catch (const std::exception& e) {
    mpi_test::failed(rank, e);
  }
  return mpi_test::finish();
}
