// A law acting beyond touching (LAMMPS' JKR) over processes whose grains
// differ in size: every process must list and search as far as the widest
// reach anywhere in the bed, not its own grains'. Run with mpirun -np 2 or 3.
//
// Forty pairs straddle the slab boundary at y = 0: a small grain (R = 0.25)
// on process 0's side, a large one (R = 1) on process 1's (with 3
// processes the third slab, beyond y = 4, is empty). Each pair starts
// touching and is pulled apart at its own speed: the slow ones are held,
// the fast ones stretch JKR's neck past touching and break. Alone, process
// 0's grains reach 1.97e-3 past touching, while a small-large pair holds on
// to 2.31e-3; with a skin of 1e-4 a process that lists only as far as its
// own grains reach loses the pair between the two and lets its small grain
// go while the large one is still held. The distributed run must equal the
// serial run, which sees every grain.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <graindem/decompose/mpi_slabs.hpp>
#include <graindem/graindem.hpp>

#include "against_serial.hpp"
#include "test_report.hpp"

namespace gd = graindem;
namespace lm = graindem::lammps;

namespace {

using law = gd::contact_law<lm::normal<lm::normal_model::jkr>, lm::tangential<lm::tangential_model::linear_history>,
                            gd::none, gd::none, gd::reset_on_separation>;

constexpr int pairs = 40;
constexpr double small = 0.25, large = 1.0, overlap = 1e-3;

gd::particles straddling_pairs() {
  gd::particles p;
  for (int k = 0; k < pairs; ++k) {
    // separation speeds from 1e-2 to 10, geometrically
    const double v = 1e-2 * std::pow(1000.0, double(k) / (pairs - 1));
    const double ms = gd::sphere_mass(small, 1.0), ml = gd::sphere_mass(large, 1.0);
    const double x = -60.0 + 3.0 * k;
    p.add({.id = 2 * k + 1, .radius = small, .mass = ms, .position = {x, -small + overlap / 2, 0},
           .velocity = {0, -v * ml / (ms + ml), 0}});
    p.add({.id = 2 * k + 2, .radius = large, .mass = ml, .position = {x, large - overlap / 2, 0},
           .velocity = {0, v * ms / (ms + ml), 0}});
  }
  return p;
}

gd::domain box() {
  gd::domain d;
  d.axes = {gd::axis_bounds{gd::axis_kind::bounded, -62, 62}, {gd::axis_kind::bounded, -50, 50},
            {gd::axis_kind::bounded, -5, 5}};
  return d;
}

gd::material_table materials() {
  return gd::material_table({{.youngs_modulus = 1e5, .poisson_ratio = 0.3}}, {.friction = 0.5});
}

// Pairs still held at the end (their gap within the small-large pull-off
// gap, 2.31e-3) and pairs broken.
struct outcome {
  int held = 0, broken = 0;
};

template <class Sim>
outcome count(const Sim& s) {
  const gd::particles& p = s.state();
  outcome o;
  for (int k = 0; k < pairs; ++k) {
    const std::size_t i = std::size_t(p.index_of(2 * k + 1)), j = std::size_t(p.index_of(2 * k + 2));
    const double gap = gd::norm(p.position(j) - p.position(i)) - small - large;
    (gap > 2.5e-3 ? o.broken : o.held) += 1;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  using mpi_test::expect;
  try {
    const law l{{.p = {.damping = 0.3, .surface_energy = 10}}, {.p = {.stiffness = 800, .damping_ratio = 1.0}}, {}, {}};
    const gd::simulation_options o{.dt = 1e-4, .skin = 1e-4};
    auto serial = gd::make_simulation(straddling_pairs(), box(), materials(), l, gd::velocity_verlet{}, o);
    gd::mpi_slabs dec(MPI_COMM_WORLD, {.rebalance_every = 0});
    std::vector<double> inner{0.0};
    if (size == 3) inner.push_back(4.0);
    expect(size == 2 || size == 3, rank, "run with 2 or 3 processes");
    dec.set_bounds(inner);
    auto parallel = gd::make_distributed_simulation(std::move(dec), straddling_pairs(), box(), materials(), l,
                                                    gd::velocity_verlet{}, o);
    const long stages[] = {1, 100, 1000, 4000, 8000};
    long done = 0;
    for (const long upto : stages) {
      serial.run(upto - done);
      parallel.run(upto - done);
      done = upto;
      const mpi_test::run_difference d = mpi_test::against_serial(serial, parallel);
      if (rank == 0)
        std::printf("step %ld, %d processes: position %.3g diameters, velocity %.3g, angular velocity %.3g, force "
                    "%.3g (of the largest) from the serial run\n",
                    done, size, d.position, d.velocity, d.angular_velocity, d.force);
      expect(d.within(1e-12), rank, "the distributed run left the serial one at step " + std::to_string(done));
    }
    // the case must hold both kinds of pair, or it tests nothing
    const outcome c = count(serial);
    if (rank == 0) std::printf("serial run: %d pairs held, %d broken\n", c.held, c.broken);
    expect(c.held >= 5 && c.broken >= 5, rank, "the speeds no longer span held and broken pairs");
    const double owned = parallel.decomposition().sum(double(parallel.owned_count()));
    expect(owned == 2.0 * pairs, rank, "the processes own " + std::to_string(owned) + " grains, not 80");
  } catch (const std::exception& e) {
    mpi_test::failed(rank, e);
  }
  return mpi_test::finish();
}
