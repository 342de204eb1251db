#pragma once
// The seed paper's wave sources, as policies a shock run starts with:
//   virtual_piston  the sheet 0 <= y < 2R is given v_p in +y at t = 0 and is
//                   then integrated like every other particle (a single P wave)
//   virtual_bender  the sheet follows z0 + A sin(2 pi f t) for one period,
//                   A = v_p / (2 pi f), f = 50 kHz, and then stays where it
//                   ended, at rest (a single S wave)
// and the paper's variants, by the sheet's extent: the whole end sheet, a thin
// strip (x within 2R of the origin), the top half (within `half_depth` of the
// surface) or the bottom half (within `half_depth` of the floor); with or
// without the frozen floor sheet (0 <= z < 2R, or below `floor_height`: the
// authors' script freezes z <= 2 mm); one source or two at opposite
// ends (colliding waves; the far sheet L - 2R < y <= L moves in -y).
// With `floor_in_piston` the frozen floor's particles inside the piston sheet
// are given v_p as well and keep it, force-free, for the rest of the run:
// what the authors' LIGGGHTS script does (its `velocity pistons set` reaches
// the floor particles of the sheet, and `fix freeze` zeroes their force, not
// their velocity), so they plough along the floor at v_p until they leave
// the channel through the far wall (counted as lost).
//
// A generator is applied once, at the start of the shock:
//   wave::virtual_piston gen({.speed = 10});
//   const wave::started s = gen.start(sim, {.length = L, .surface = H, .radius = R});
#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>

#include <graindem/core/error.hpp>
#include <graindem/drive/group_motion.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::wave {

// Which part of the end sheet moves.
enum class extent { full, thin_strip, top_half, bottom_half };

// Where the source sits.
enum class ends { one, both };

struct channel_frame {
  double length = 0;   // [m] y of the far end wall
  double surface = 0;  // [m] fill height
  double radius = 0;   // [m] particle radius R (sheets are 2R thick)
  double x_origin = 0; // [m] the thin strip is |x - x_origin| < 2R (periodic)
  double width = 0;    // [m] periodic x length (for the strip's wrap), 0: none
};

struct source_params {
  double speed = 10;              // [m/s] v_p (for the bender: the peak v_z)
  extent sheet = extent::full;
  ends where = ends::one;
  bool freeze_floor = true;       // the paper fixes 0 <= z < 2R before the shock
  double floor_height = 0;        // [m] the frozen floor is 0 <= z < floor_height (0: 2R)
  double half_depth = 0.10;       // [m] the paper's top/bottom halves: 10 cm
  bool floor_in_piston = false;   // the floor's piston-sheet particles move on at v_p (see the top)
};

struct started {
  std::uint32_t source_mask = 0, far_source_mask = 0, floor_mask = 0, floor_source_mask = 0;
  std::size_t source_particles = 0, far_source_particles = 0, floor_particles = 0, floor_source_particles = 0;
};

namespace detail {
inline bool in_extent(const vec3d& x, const channel_frame& f, const source_params& s) {
  switch (s.sheet) {
    case extent::full: return true;
    case extent::thin_strip: {
      double dx = x.x - f.x_origin;
      if (f.width > 0) dx -= f.width * std::round(dx / f.width);
      return std::fabs(dx) < 2 * f.radius;
    }
    case extent::top_half: return x.z > f.surface - s.half_depth;
    case extent::bottom_half: return x.z < s.half_depth;
  }
  return false;
}

template <class Sim>
void check(const Sim&, const channel_frame& f, const source_params& s, const char* who) {
  if (!(f.length > 0) || !(f.radius > 0) || !(f.surface > 0))
    throw configuration_error(graindem::message(who, ": the channel frame needs length ", f.length,
                                                        " m, surface ", f.surface, " m and radius ", f.radius,
                                                        " m, all positive"));
  if (!std::isfinite(s.speed) || !(s.half_depth > 0))
    throw configuration_error(graindem::message(who, ": speed ", s.speed, " m/s must be finite, half depth ",
                                                        s.half_depth, " m positive"));
  if (!(s.floor_height >= 0) || !std::isfinite(s.floor_height) ||
      (s.floor_height > 0 && !(s.floor_height > f.radius)))
    throw configuration_error(graindem::message(
        who, ": the frozen floor's height ", s.floor_height, " m must be 0 (2R) or above the grains' radius ",
        f.radius, " m (below it no grain's centre lies)"));
  if (s.floor_height > 0 && !s.freeze_floor)
    throw configuration_error(graindem::message(who, ": a frozen floor's height ", s.floor_height,
                                                        " m is given without the frozen floor"));
  if (s.floor_in_piston && !s.freeze_floor)
    throw configuration_error(graindem::message(
        who, ": floor_in_piston moves the frozen floor's piston particles; it needs the frozen floor"));
}

// Selects the near sheet (y < 2R), the far one (y > L - 2R) if asked, and
// freezes the floor sheet; the floor sheet's particles are not part of a source.
template <class Sim>
started select(Sim& sim, const channel_frame& f, const source_params& s, const std::string& name) {
  started r;
  const particles& p = sim.state();
  const double R2 = 2 * f.radius;
  const double floor_top = s.floor_height > 0 ? s.floor_height : R2;
  auto on_floor = [&](std::size_t i) { return s.freeze_floor && p.position(i).z < floor_top; };
  // the floor's particles of the near sheet, when they are to plough on at v_p
  auto floor_source = [&](std::size_t i) {
    return s.floor_in_piston && on_floor(i) && p.position(i).y < R2 && in_extent(p.position(i), f, s);
  };
  if (s.freeze_floor) {
    r.floor_mask = sim.define_group("floor");
    r.floor_particles =
        sim.add_to_group(r.floor_mask, [&](std::size_t i) { return p.position(i).z < floor_top && !floor_source(i); });
  }
  if (s.floor_in_piston) {
    r.floor_source_mask = sim.define_group(name + "_floor");
    r.floor_source_particles = sim.add_to_group(r.floor_source_mask, floor_source);
  }
  r.source_mask = sim.define_group(name);
  r.source_particles = sim.add_to_group(r.source_mask, [&](std::size_t i) {
    return p.position(i).y < R2 && !on_floor(i) && in_extent(p.position(i), f, s);
  });
  if (s.where == ends::both) {
    r.far_source_mask = sim.define_group(name + "_far");
    r.far_source_particles = sim.add_to_group(r.far_source_mask, [&](std::size_t i) {
      return p.position(i).y > f.length - R2 && !on_floor(i) && in_extent(p.position(i), f, s);
    });
  }
  // the counts of the whole bed, the same on every process (where a process
  // holds only its share)
  auto whole = [&](std::uint32_t mask, std::size_t& count) {
    if (!mask || sim.decomposition().holds_whole_bed()) return;
    std::size_t mine = 0;
    for (std::size_t i = 0; i < sim.owned_count(); ++i) mine += (p.groups()[i] & mask) != 0;
    count = std::size_t(sim.decomposition().sum(double(mine)));
  };
  whole(r.floor_mask, r.floor_particles);
  whole(r.source_mask, r.source_particles);
  whole(r.far_source_mask, r.far_source_particles);
  whole(r.floor_source_mask, r.floor_source_particles);
  if (r.source_particles == 0)
    throw configuration_error(graindem::message(name, ": no particle lies in the source sheet (y < ", R2,
                                                        " m with the chosen extent)"));
  if (s.freeze_floor) sim.drive(r.floor_mask, frozen{});
  return r;
}
}  // namespace detail

// A single P wave: the sheet's particles get v_p along +y (the far sheet -y).
struct virtual_piston {
  source_params params;

  template <class Sim>
  started start(Sim& sim, const channel_frame& f) const {
    detail::check(sim, f, params, "virtual_piston");
    const started r = detail::select(sim, f, params, "piston");
    if (r.floor_source_mask) sim.drive(r.floor_source_mask, prescribed_velocity{{0, params.speed, 0}, {}});
    particles& p = sim.modify();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.groups()[i] & r.source_mask) p.set_velocity(i, {0, params.speed, 0});
      if (p.groups()[i] & r.far_source_mask) p.set_velocity(i, {0, -params.speed, 0});
    }
    return r;
  }
};

// A single-period S wave: the sheet oscillates along z.
struct virtual_bender {
  source_params params;
  double frequency = 50e3;  // [Hz]

  double amplitude() const { return params.speed / (2 * 3.14159265358979323846 * frequency); }

  template <class Sim>
  started start(Sim& sim, const channel_frame& f) const {
    detail::check(sim, f, params, "virtual_bender");
    if (!(frequency > 0) || !std::isfinite(frequency))
      throw configuration_error(graindem::message("virtual_bender: frequency ", frequency, " Hz must be positive"));
    if (params.floor_in_piston)
      throw configuration_error("virtual_bender: floor_in_piston is a piston's option");
    const started r = detail::select(sim, f, params, "bender");
    const oscillation one_period{{0, 0, amplitude()}, frequency, 1 / frequency};
    sim.drive(r.source_mask, one_period);
    if (r.far_source_mask) sim.drive(r.far_source_mask, one_period);
    return r;
  }
};

template <class G, class Sim>
concept wave_generator = requires(const G& g, Sim& sim, const channel_frame& f) {
  { g.start(sim, f) } -> std::same_as<started>;
};

}  // namespace graindem::wave
