// Bed preparation under the MPI slab decomposition against the serial run:
// pouring with stream_insertion (every process draws the same batch, checks
// it against the whole bed near the insertion volume, and the particles go
// to the processes owning their positions), settling with its criterion
// reduced over the processes, selecting and tapping the floor sheet, and
// trimming the surface. Run with mpirun -np 1, 2, 3; every process also runs
// the serial preparation and compares its owned particles with it by id.
//
// usage: test_mpi_prepare
//
// The pour is a granular flow with thousands of collisions, which amplify
// round-off: a process sums a particle's contacts in the order of its own
// storage, not the whole bed's. The difference is compared with that of the
// serial preparation run with its particles stored in another order (sorted
// every third rebuild instead of every one), the same kind of perturbation,
// printed beside it.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <graindem/decompose/mpi_slabs.hpp>
#include <graindem/graindem.hpp>

#include "against_serial.hpp"
#include "test_report.hpp"

namespace gd = graindem;

namespace {

using mpi_test::expect;

const gd::channel::geometry shape{.length = 0.06};

gd::stream_params pour_params() {
  // three batches of 300, 2 ms apart, into a volume 1 cm deep above z = 2 cm
  return {.x_lo = 0, .x_hi = shape.width, .y_lo = 0, .y_hi = shape.length, .z_face = 0.02, .extrude = 0.01,
          .velocity = {0, 0, -5}, .total = 900, .rate = 150000, .density = gd::paper::density, .seed = 11};
}

struct prepared {
  std::size_t inserted = 0, trimmed = 0, sheet = 0;
  std::vector<gd::settle_sample> settling;
};

// The preparation, the same code for the serial and the distributed run.
template <class Sim>
prepared prepare(Sim& sim) {
  prepared r;
  gd::stream_insertion pour(pour_params(), gd::monodisperse(gd::paper::radius));
  sim.run(7000, [&](Sim& s) { r.inserted += pour.step(s); });
  r.settling = gd::settle(sim, {.zero_every = 2e-3, .threshold = 1e-30, .time_limit = 6e-3}).history;
  const gd::sheet floor = gd::select_sheet(sim, "floor", 2, 0.0, 2 * gd::paper::radius);
  r.sheet = floor.members;
  gd::tap(sim, floor.mask, {.amplitude = 1e-4, .frequency = 500, .duration = 2e-3}, [](Sim&) {});
  r.trimmed = gd::trim_above(sim, 0.008).size();
  sim.run(500);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  try {
    const gd::simulation_options o{.dt = gd::paper::time_step, .skin = 5e-4, .sort_every = 1};
    gd::simulation_options ro = o;
    ro.sort_every = 3;
    auto serial = gd::channel::make(gd::particles{}, shape, gd::paper::materials(), o);
    auto reordered = gd::channel::make(gd::particles{}, shape, gd::paper::materials(), ro);
    auto parallel = gd::channel::make(gd::mpi_slabs(MPI_COMM_WORLD, {.rebalance_every = 2}), gd::particles{}, shape,
                                      gd::paper::materials(), o);
    const prepared s = prepare(serial);
    const prepared f = prepare(reordered);
    const prepared p = prepare(parallel);
    const gd::mpi_slabs& dec = parallel.decomposition();

    expect(s.inserted == 900, rank, "the serial pour inserted " + std::to_string(s.inserted));
    expect(p.inserted == s.inserted, rank, "the distributed pour counted " + std::to_string(p.inserted));
    // select_sheet counts the whole bed's members; trim_above returns this process's
    const double trimmed = dec.sum(double(p.trimmed));
    expect(p.sheet == s.sheet && s.sheet > 20, rank,
           "floor sheet: " + std::to_string(p.sheet) + " members against " + std::to_string(s.sheet));
    expect(trimmed == double(s.trimmed) && s.trimmed > 20, rank,
           "trimmed: " + std::to_string(trimmed) + " against " + std::to_string(s.trimmed));
    const double owned = dec.sum(double(parallel.owned_count()));
    expect(owned == double(serial.state().size()), rank,
           "owned: " + std::to_string(owned) + " particles, the serial run has " + std::to_string(serial.state().size()));
    expect(parallel.total_count() == serial.state().size(), rank, "total_count() differs from the serial count");
    // every process took part (the slabs were rebalanced by count)
    expect(dec.sum(parallel.owned_count() > 0 ? 1.0 : 0.0) == double(size), rank, "a process owns no particle");

    // the settling criterion reduced over the processes
    expect(p.settling.size() == s.settling.size() && !s.settling.empty(), rank, "settle sample count differs");
    double criterion = 0, criterion_ref = 0;
    for (std::size_t k = 0; k < std::min(p.settling.size(), s.settling.size()); ++k) {
      const auto rel = [](double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); };
      criterion = std::max({criterion, rel(p.settling[k].mean_force, s.settling[k].mean_force),
                            rel(p.settling[k].max_force, s.settling[k].max_force),
                            rel(p.settling[k].kinetic_energy, s.settling[k].kinetic_energy)});
      criterion_ref = std::max({criterion_ref, rel(f.settling[k].mean_force, s.settling[k].mean_force),
                                rel(f.settling[k].kinetic_energy, s.settling[k].kinetic_energy)});
    }
    const mpi_test::run_difference d = mpi_test::against_serial(serial, parallel);
    // the serial run against itself stored in another order: the scale of the round-off
    double dv_ref = 0, vmax = 0;
    const gd::particles& a = serial.state();
    for (std::size_t i = 0; i < a.size(); ++i) vmax = std::max(vmax, gd::norm(a.velocity(i)));
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::ptrdiff_t j = reordered.state().index_of(a.id()[i]);
      if (j >= 0) dv_ref = std::max(dv_ref, gd::norm(a.velocity(i) - reordered.state().velocity(std::size_t(j))) / vmax);
    }
    if (rank == 0)
      std::printf("%d processes: poured %zu, floor sheet %zu, trimmed %zu, %zu left; largest difference from the "
                  "serial run: position %.3g diameters, velocity %.3g, angular velocity %.3g, settle criterion %.3g; "
                  "the serial run stored in another order: velocity %.3g, settle criterion %.3g\n",
                  size, s.inserted, s.sheet, s.trimmed, serial.state().size(), d.position, d.velocity,
                  d.angular_velocity, criterion, dv_ref, criterion_ref);
    expect(d.unknown == 0, rank, "owned particles the serial run does not have");
    // held to ten times the reordered serial run's difference (the two are
    // alike: 9e-10 to 1.0e-9 against 1.2e-9 in velocity when written)
    const double tolerance = std::max(1e-10, 10 * dv_ref);
    expect(d.within(tolerance), rank, "the distributed preparation differs from the serial one beyond " +
                                          std::to_string(tolerance));
    expect(criterion <= std::max(1e-10, 10 * criterion_ref), rank, "the reduced settle criterion differs");

    // the prepared bed's checkpoint, written by every process and read back
    // serially on process 0: the whole bed, and the run's next free id
    gd::io::checkpoint_writer w;
    parallel.save_state(w.section("simulation"));
    if (rank == 0) {
      const std::string path =
          (std::filesystem::temp_directory_path() / ("graindem_mpi_prepare_np" + std::to_string(size) + ".gdck")).string();
      w.write(path);
      auto back = gd::channel::make(gd::particles{}, shape, gd::paper::materials(), o);
      const gd::io::checkpoint_reader file(path);
      gd::io::binary_reader r = file.section("simulation");
      back.load_state(r);
      std::filesystem::remove(path);
      expect(back.state().size() == serial.state().size(), rank, "the checkpoint holds another particle count");
      expect(back.state().next_id() == serial.state().next_id(), rank,
             "the checkpoint's next id " + std::to_string(back.state().next_id()) + ", the serial run's " +
                 std::to_string(serial.state().next_id()));
      back.run(10);
    }
  } catch (const std::exception& e) {
    mpi_test::failed(rank, e);
  }
  return mpi_test::finish();
}
