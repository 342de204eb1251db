// settle_channel: the quick-start run. A short slice of the seed paper's
// channel (periodic in x, end walls, floor, open top, lunar gravity, the
// paper's cohesive material and contact stack; the material and gravity
// are options, examples/channel/world_options.hpp) is filled with spheres at
// random non-overlapping positions, which fall onto the floor (0.1 s) and are
// then left to settle with all velocities zeroed every 25 ms, as in the
// paper's preparation. It prints what happened and writes
//   <out>/settle.csv     time series: kinetic energy, contacts, bed height, overlap
//   <out>/profile.csv    final packing fraction against height
//   <out>/bed.dump       the settled bed (LAMMPS dump custom; OVITO, continue_dump)
//
// usage: settle_channel OUT-DIR [--length L] [--height H] [--time T] [--seed S]
// (--help for every option; with no arguments it prints its usage)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <graindem/graindem.hpp>

#include "../channel/world_options.hpp"
#include "../common/command_line.hpp"

namespace gd = graindem;

int main(int argc, char** argv) try {
  std::string out = "out";
  double length = 0.08, height = 0.02, duration = 0.25;
  std::uint64_t seed = 1;
  graindem_programs::command_line cli(
      "settle_channel",
      "The quick-start run: a short slice of the seed paper's channel (periodic in x, end walls, floor, open "
      "top, lunar gravity and the paper's cohesive material unless given) filled with spheres that fall and "
      "settle, velocities "
      "zeroed every 25 ms. Writes OUT/settle.csv, OUT/profile.csv and OUT/bed.dump.");
  cli.text("OUT", out, "folder for the outputs", "DIR");
  // at least a few diameters (R = 1.25 mm), or no sphere fits
  cli.number("--length", length, "channel length along y", "m")->check(CLI::Range(0.01, 10.0));
  cli.number("--height", height, "bed height the particle count is made for", "m")->check(CLI::Range(0.005, 1.0));
  cli.number("--time", duration, "simulated time in all: 0.1 s of fall, then settling", "s")->check(cli.positive);
  cli.count("--seed", seed, "seed of the random placement");
  // the material and gravity (the paper's by default); one grain size: the
  // random placement is for equal spheres (prepare pours distributions)
  channel_example::world_inputs world_in;
  world_in.pouring = false;
  world_in.add(cli);
  if (const auto done = cli.parse(argc, argv, "settle_channel out")) return *done;
  const channel_example::world world = world_in.apply(nullptr);
  if (world.sizes != "mono")
    throw gd::configuration_error("--sizes " + world.sizes +
                                  ": the random placement is for one radius; prepare pours a distribution");
  std::filesystem::create_directories(out);
  std::ofstream(out + "/run.toml") << cli.provenance();

  // The seed paper's contact stack, with its corrected Coulomb limit.
  using law = gd::paper_law<gd::coulomb::total_force>;
  const double R = world.radius, rho = world.density, width = 0.01, dt = 1e-6;
  const gd::material_table materials = world.materials();
  world.check_time_step(dt, 0.3 + std::sqrt(2 * std::max(0.0, world.vertical_gravity()) * 2.0 * height));

  // Random sequential placement at 25% volume fraction in a region twice as
  // tall as the bed will be, falling at 0.3 m/s (as from an insertion plane).
  gd::random_stream rng(seed);
  gd::particles bed;
  const double region_top = 2.0 * height + R;
  const std::size_t target = std::size_t(0.55 * width * length * height / (4.0 / 3.0 * M_PI * R * R * R));
  std::size_t attempts = 0;
  while (bed.size() < target && ++attempts < 200 * target) {
    const gd::vec3d x{rng.uniform(0, width), rng.uniform(1.01 * R, length - 1.01 * R),
                      rng.uniform(1.01 * R, region_top)};
    bool free = true;
    for (std::size_t i = 0; i < bed.size() && free; ++i) {
      gd::vec3d d = x - bed.position(i);
      d.x -= width * std::round(d.x / width);
      free = gd::norm_squared(d) > 4.04 * R * R;
    }
    if (free)
      bed.add({.radius = R, .mass = gd::sphere_mass(R, rho), .position = x,
               .velocity = {0.02 * rng.uniform(-1, 1), 0.02 * rng.uniform(-1, 1), -0.3}});
  }

  auto sim = gd::make_simulation(std::move(bed), gd::domain::channel(width, length), materials, law{},
                                 gd::velocity_verlet{}, {.dt = dt, .skin = 5e-4},
                                 gd::gravity::from_direction(world.gravity, world.gravity_vector_direction()),
                                 gd::plane_wall<law>({.normal = gd::axis::z, .position = 0.0}),
                                 gd::plane_wall<law>({.normal = gd::axis::y, .position = 0.0}),
                                 gd::plane_wall<law>({.normal = gd::axis::y, .position = length}));
  const std::size_t n = sim.state().size();
  std::printf("settle_channel: %zu spheres in a %g cm x %g cm channel, dt = %g s\n  %s\n", n, width * 100,
              length * 100, dt, world.describe().c_str());

  std::ofstream series(out + "/settle.csv");
  series << "time_s,kinetic_energy_J,pair_contacts,floor_contacts,mean_height_m,max_overlap_over_R\n";
  auto record = [&](const auto& s) {
    const auto& p = s.state();
    double zsum = 0, worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) zsum += p.position(i).z;
    const auto& list = s.neighbors();
    const gd::image_shifts shifts(s.box());
    for (std::size_t i = 0; i < list.rows(); ++i)
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::size_t j = list.partner(k);
        const double r = gd::norm(p.position(i) - (p.position(j) + shifts.shift[list.image(k)]));
        worst = std::max(worst, (p.radius(i) + p.radius(j) - r) / R);
      }
    series << s.time() << ',' << s.translational_kinetic_energy() + s.rotational_kinetic_energy() << ','
           << s.contact_count() << ',' << s.template external<1>().touching() << ',' << zsum / double(p.size())
           << ',' << worst << '\n';
  };

  const auto t0 = std::chrono::steady_clock::now();
  const long steps = long(std::lround(duration / dt));
  const long zero_every = long(std::lround(0.025 / dt));
  const long fall = long(std::lround(0.1 / dt));
  const long sample_every = long(std::lround(1e-3 / dt));
  sim.run(0);
  record(sim);
  for (long s = 1; s <= steps; ++s) {
    sim.run(1);
    if (s > fall && s < steps && (s - fall) % zero_every == 0) {
      // the paper's preparation: remove kinetic energy every 25 ms
      auto& p = sim.modify();
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.set_velocity(i, {});
        p.set_angular_velocity(i, {});
      }
    }
    if (s % sample_every == 0) record(sim);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Packing fraction against height, in 2.5 mm slabs (volume of each sphere
  // assigned to the slab of its centre; the bed's own sensors come later).
  const auto& p = sim.state();
  const double slab = 2 * R;
  std::vector<double> volume(std::size_t(height / slab) + 4, 0.0);
  double top = 0, mean_force = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t k = std::min(volume.size() - 1, std::size_t(std::max(0.0, p.position(i).z / slab)));
    volume[k] += 4.0 / 3.0 * M_PI * R * R * R;
    top = std::max(top, p.position(i).z + R);
    mean_force += gd::norm(p.force(i));
  }
  mean_force /= double(p.size());
  std::ofstream profile(out + "/profile.csv");
  profile << "height_m,packing_fraction\n";
  double phi_bulk = 0;
  int bulk_slabs = 0;
  for (std::size_t k = 0; k < volume.size(); ++k) {
    const double phi = volume[k] / (width * length * slab);
    profile << (double(k) + 0.5) * slab << ',' << phi << '\n';
    if ((double(k) + 1) * slab < top - 2 * R && k > 0) {
      phi_bulk += phi;
      ++bulk_slabs;
    }
  }
  if (bulk_slabs) phi_bulk /= bulk_slabs;
  gd::io::dump_writer(out + "/bed.dump").write(p, sim.box(), sim.step_count());

  std::printf("  simulated %.3g s in %ld steps: %.1f s wall clock, %.3g million particle-steps/s\n", sim.time(),
              steps, wall, double(n) * double(steps) / wall / 1e6);
  std::printf("  settled bed: top at %.2f cm, bulk packing fraction %.3f, %zu pair contacts (%.2f per particle)\n",
              top * 100, phi_bulk, sim.contact_count(), 2.0 * double(sim.contact_count()) / double(n));
  std::printf("  kinetic energy %.3g J, mean net force per particle %.3g N (weight %.3g N), %zu neighbour builds\n",
              sim.translational_kinetic_energy() + sim.rotational_kinetic_energy(), mean_force,
              gd::sphere_mass(R, rho) * world.gravity, sim.rebuild_count());
  std::printf("  wrote %s/settle.csv, %s/profile.csv and %s/bed.dump\n", out.c_str(), out.c_str(), out.c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "settle_channel: %s\n", e.what());
  return 1;
}
