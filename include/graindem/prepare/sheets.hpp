#pragma once
// The bed operations of the paper between pouring and shocking: trimming the
// surface to the fill height, selecting the floor sheet (0 <= z < 2R), and
// tapping with that sheet as a virtual shaker.
#include <cstdint>
#include <string>
#include <vector>

#include <graindem/core/error.hpp>
#include <graindem/drive/group_motion.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

// Deletes every particle whose centre is above `height`; returns them, so
// the caller can report the count (nothing disappears unreported). Under a
// distributed decomposition each process returns those it owned.
template <class Sim>
std::vector<particle> trim_above(Sim& sim, double height) {
  if (!std::isfinite(height)) throw configuration_error(message("trim height ", height, " m must be finite"));
  const double* z = sim.state()[field::z];
  return sim.remove_particles([&](std::size_t i) { return z[i] > height; });
}

// Puts every particle whose centre lies in [lo, hi) along `axis` into the
// named group; returns its mask and the number of members (under a
// distributed decomposition, of the whole bed: collective).
struct sheet {
  std::uint32_t mask = 0;
  std::size_t members = 0;
};
template <class Sim>
sheet select_sheet(Sim& sim, const std::string& name, int axis, double lo, double hi) {
  if (axis < 0 || axis > 2 || !(hi > lo))
    throw configuration_error(message("sheet '", name, "': axis ", axis, ", bounds [", lo, ", ", hi, ")"));
  sheet s;
  s.mask = sim.define_group(name);
  const double* x = sim.state()[static_cast<field>(axis)];
  s.members = sim.add_to_group(s.mask, [&](std::size_t i) { return x[i] >= lo && x[i] < hi; });
  if (sim.decomposition().ghosts() > 0 || !sim.decomposition().holds_whole_bed()) {
    // ghosts joined too (they are copies), but only owners count
    std::size_t mine = 0;
    for (std::size_t i = 0; i < sim.share_count(); ++i) mine += (sim.state().groups()[i] & s.mask) != 0;
    s.members = std::size_t(sim.decomposition().sum(double(mine)));
  }
  return s;
}

struct tapping_params {
  double amplitude = 5e-4;  // [m] A
  double frequency = 30;    // [Hz] f
  double duration = 1;      // [s]
};

// Drives the sheet along z: z = z0 + A sin(2 pi f t) for the duration, then
// runs it, and returns the sheet to the integrator.
template <class Sim, class Progress>
void tap(Sim& sim, std::uint32_t sheet_mask, const tapping_params& t, Progress&& progress) {
  if (!(t.amplitude >= 0) || !(t.frequency > 0) || !(t.duration >= 0))
    throw configuration_error(message("tapping: amplitude ", t.amplitude, " m, frequency ", t.frequency,
                                              " Hz, duration ", t.duration, " s"));
  sim.drive(sheet_mask, oscillation{{0, 0, t.amplitude}, t.frequency, t.duration});
  const std::int64_t steps = std::llround(t.duration / sim.dt());
  sim.run(steps, progress);
  sim.release(sheet_mask);
}

}  // namespace graindem
