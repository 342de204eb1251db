#pragma once
// Pouring with the semantics of LIGGGHTS' fix insert/stream: a planar
// insertion face (a rectangle at height z_face spanning [x_lo, x_hi] x
// [y_lo, y_hi]) is extruded by `extrude` against the insertion velocity
// (upwards for a downward stream); every extrude / |v_z| seconds a batch is
// placed at random, without overlaps, in that volume. Until a particle
// crosses the face it moves at the insertion velocity and feels nothing
// (LIGGGHTS' special integrator); from then on it is an ordinary particle.
// With the paper's 20 cm extrusion and 0.1 s between batches, v = -2 m/s.
//
// Batch size is rate x interval (the last batch takes what remains), so a
// rate of 100,000 particles/s creates 10,000 particles every 0.1 s.
//
//   stream_insertion pour({.x_lo = 0, .x_hi = 0.02, .y_lo = 0, .y_hi = 0.2, .z_face = 0.15,
//                          .total = 14000, .rate = 6000, .density = 2500, .seed = 1}, monodisperse(1.25e-3));
//   sim.run(steps, [&](auto& s) { pour.step(s); });
//
// A batch that cannot be placed (the region is too small for it) is refused
// as a whole with an insertion_error before any of it is added; nothing is
// ever half-inserted or dropped silently.
//
// Under a distributed decomposition every process runs the same insertion
// (same parameters and seed): each checks the batch against the particles of
// every process near the volume, so all draw the same batch, and the
// simulation hands the particles to their owners (add_particles).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <graindem/core/domain.hpp>
#include <graindem/core/archive.hpp>
#include <graindem/core/error.hpp>
#include <graindem/core/random.hpp>
#include <graindem/core/rounding.hpp>
#include <graindem/drive/group_motion.hpp>
#include <graindem/prepare/size_distribution.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

class insertion_error : public error {
 public:
  using error::error;
};

struct stream_params {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  // insertion face [m]
  double z_face = 0;                              // its height [m]
  double extrude = 0.2;                           // [m], against the velocity
  vec3d velocity{0, 0, -2};                       // [m/s]; v_z < 0
  double velocity_spread = 0;                     // std. deviation of each component [m/s]
  std::size_t total = 0;                          // particles to insert
  double rate = 0;                                // [particles/s]
  double start_time = 0;                          // [s] first batch
  int type = 1;                                   // material type
  double density = 0;                             // [kg/m^3]
  std::uint32_t groups = 0;                       // groups the particles join
  std::uint64_t seed = 0;
  int max_attempts = 50;                          // per particle, as LIGGGHTS' maxattempt
  bool all_in = true;                             // whole sphere inside the volume (along bounded axes)
  std::string group_name = "stream";              // the group of particles not yet through the face
};

template <size_distribution Sizes>
class stream_insertion {
 public:
  stream_insertion(stream_params p, Sizes sizes) : p_(std::move(p)), sizes_(std::move(sizes)), rng_(p_.seed) {
    auto bad = [](const std::string& what) { throw configuration_error(message("stream insertion: ", what)); };
    if (!(p_.x_hi > p_.x_lo) || !(p_.y_hi > p_.y_lo) || !std::isfinite(p_.x_lo + p_.x_hi + p_.y_lo + p_.y_hi + p_.z_face))
      bad(detail::concat("the insertion face [", p_.x_lo, ", ", p_.x_hi, "] x [", p_.y_lo, ", ", p_.y_hi,
                         "] at z = ", p_.z_face, " m must be a finite, non-empty rectangle"));
    if (!(p_.velocity.z < 0) || !std::isfinite(p_.velocity.x + p_.velocity.y + p_.velocity.z))
      bad(detail::concat("insertion velocity z component ", p_.velocity.z,
                         " m/s must be negative (particles stream down through the face)"));
    if (!(p_.extrude > 0) || !std::isfinite(p_.extrude)) bad(detail::concat("extrusion ", p_.extrude, " m must be positive"));
    if (!(p_.rate > 0) || !std::isfinite(p_.rate)) bad(detail::concat("rate ", p_.rate, " particles/s must be positive"));
    if (!(p_.density > 0) || !std::isfinite(p_.density)) bad(detail::concat("density ", p_.density, " kg/m^3 must be positive"));
    if (!(p_.velocity_spread >= 0)) bad(detail::concat("velocity spread ", p_.velocity_spread, " m/s must be non-negative"));
    if (p_.max_attempts < 1) bad(detail::concat("max_attempts ", p_.max_attempts, " must be at least 1"));
    if (p_.type < 1) bad(detail::concat("material type ", p_.type, " must be 1 or more"));
    const double rmax = sizes_.max_radius();
    if (p_.all_in && (p_.x_hi - p_.x_lo <= 2 * rmax || p_.y_hi - p_.y_lo <= 2 * rmax || p_.extrude <= 2 * rmax))
      bad(detail::concat("the insertion volume is narrower than the largest particle diameter ", 2 * rmax, " m"));
    interval_ = p_.extrude / -p_.velocity.z;
    batch_ = std::max<std::size_t>(1, std::size_t(std::llround(p_.rate * interval_)));
    next_time_ = p_.start_time;
  }

  // Time between batches [s] and particles per batch.
  double interval() const { return interval_; }
  std::size_t batch_size() const { return batch_; }
  std::size_t inserted() const { return inserted_; }
  std::size_t batches() const { return batches_; }
  bool done() const { return inserted_ >= p_.total; }
  double next_batch_time() const { return next_time_; }
  // The time at which the last particle will have crossed the face.
  double end_time() const {
    const std::size_t left = (p_.total - inserted_ + batch_ - 1) / batch_;
    return next_time_ + double(left) * interval_;
  }
  const stream_params& parameters() const { return p_; }

  // Call after every step: releases particles that crossed the face and
  // inserts the next batch when it is due. Returns the number inserted now.
  template <class Sim>
  std::size_t step(Sim& sim) {
    const std::uint32_t mask = stream_mask(sim);
    if (mask) {
      const double* z = sim.state()[field::z];
      sim.release_if(mask, [&](std::size_t i) { return z[i] <= p_.z_face; });
    }
    if (done() || sim.time() + 0.5 * sim.dt() < next_time_) return 0;
    const std::size_t n = insert_batch(sim);
    next_time_ += interval_;
    return n;
  }

  // Places and adds one batch now (normally called by step()).
  template <class Sim>
  std::size_t insert_batch(Sim& sim) {
    const std::size_t want = std::min(batch_, p_.total - inserted_);
    if (want == 0) return 0;
    const domain& d = sim.box();
    const bool per_x = d.periodic(0) && p_.x_lo <= d.axes[0].lo && p_.x_hi >= d.axes[0].hi;
    const bool per_y = d.periodic(1) && p_.y_lo <= d.axes[1].lo && p_.y_hi >= d.axes[1].hi;
    // the stream's previous batch has travelled the whole extrusion: release it
    const std::uint32_t mask = sim.define_group(p_.group_name);
    sim.release_if(mask, [](std::size_t) { return true; });
    sim.release(mask);

    const random_stream saved_rng = rng_;
    const double rmax = sizes_.max_radius();
    const double zlo = p_.z_face, zhi = p_.z_face + p_.extrude;
    // a grid of cells at least one largest diameter wide over the volume
    const double lx = p_.x_hi - p_.x_lo, ly = p_.y_hi - p_.y_lo;
    const double cell = std::max(2 * rmax, 1e-12);
    const long nx = std::max(1L, long(lx / cell)), ny = std::max(1L, long(ly / cell)),
               nz = std::max(1L, long(p_.extrude / cell)) + 2;  // + a layer below the face for old particles
    const double cx = lx / double(nx), cy = ly / double(ny), cz = p_.extrude / double(nz - 2);
    if (double(nx) * double(ny) * double(nz) > 5e8)
      throw configuration_error(message("stream insertion: the insertion volume is ",
                                                double(nx) * double(ny) * double(nz), " cells of one particle diameter; "
                                                "reduce the extrusion or the face"));
    std::vector<std::vector<std::array<double, 4>>> grid(std::size_t(nx * ny * nz));
    auto cell_of = [&](double x, double y, double z) {
      const long i = graindem::detail::clamped_floor((x - p_.x_lo) / cx, 0L, nx - 1),
                 j = graindem::detail::clamped_floor((y - p_.y_lo) / cy, 0L, ny - 1);
      long k = graindem::detail::clamped_floor((z - zlo) / cz, -1L, nz) + 1;
      k = std::clamp(k, 0L, nz - 1);
      return std::array<long, 3>{i, j, k};
    };
    auto index = [&](long i, long j, long k) { return std::size_t((k * ny + j) * nx + i); };
    auto put = [&](double x, double y, double z, double r) {
      const auto c = cell_of(x, y, z);
      grid[index(c[0], c[1], c[2])].push_back({x, y, z, r});
    };
    // particles already near or in the volume (of every process, so that
    // every process of a distributed run draws the same batch)
    const particles& P = sim.state();
    std::vector<double> near;
    for (std::size_t i = 0; i < sim.owned_count(); ++i) {
      const vec3d q = P.position(i);
      const double r = P.radius(i);
      if (q.z + r + rmax <= zlo || q.z - r - rmax >= zhi) continue;
      if (!per_x && (q.x + r + rmax <= p_.x_lo || q.x - r - rmax >= p_.x_hi)) continue;
      if (!per_y && (q.y + r + rmax <= p_.y_lo || q.y - r - rmax >= p_.y_hi)) continue;
      near.insert(near.end(), {per_x ? detail::wrap_periodic(q.x, d.axes[0].lo, d.axes[0].hi) : q.x,
                               per_y ? detail::wrap_periodic(q.y, d.axes[1].lo, d.axes[1].hi) : q.y, q.z, r});
    }
    if (!sim.decomposition().holds_whole_bed()) near = sim.decomposition().allgather(near);
    for (std::size_t k = 0; k < near.size(); k += 4) put(near[k], near[k + 1], near[k + 2], near[k + 3]);
    // a neighbour cell index along an axis, wrapped with its image shift on a
    // periodic one; false if it lies outside a bounded one
    auto neighbour = [](long& c, long n, bool periodic, double length, double& shift) {
      shift = 0;
      if (c >= 0 && c < n) return true;
      if (!periodic) return false;
      shift = c < 0 ? -length : length;
      c += c < 0 ? n : -n;
      return true;
    };
    auto overlaps = [&](double x, double y, double z, double r) {
      const auto c = cell_of(x, y, z);
      for (long dk = -1; dk <= 1; ++dk) {
        const long k = c[2] + dk;
        if (k < 0 || k >= nz) continue;
        for (long dj = -1; dj <= 1; ++dj) {
          long j = c[1] + dj;
          double sy;
          if (!neighbour(j, ny, per_y, ly, sy)) continue;
          for (long di = -1; di <= 1; ++di) {
            long i = c[0] + di;
            double sx;
            if (!neighbour(i, nx, per_x, lx, sx)) continue;
            for (const auto& o : grid[index(i, j, k)]) {
              const double dx = x - (o[0] + sx), dy = y - (o[1] + sy), dz = z - o[2];
              const double reach = r + o[3];
              if (dx * dx + dy * dy + dz * dz < reach * reach) return true;
            }
          }
        }
      }
      return false;
    };

    std::vector<particle> batch;
    batch.reserve(want);
    const std::size_t budget = want * std::size_t(p_.max_attempts);
    std::size_t attempts = 0;
    const vec3d v = p_.velocity;
    while (batch.size() < want && attempts < budget) {
      ++attempts;
      const double r = sizes_.sample(rng_);
      const double mx = per_x || !p_.all_in ? 0.0 : r, my = per_y || !p_.all_in ? 0.0 : r,
                   mz = p_.all_in ? r : 0.0;
      const double x = p_.x_lo + mx + (lx - 2 * mx) * rng_.uniform();
      const double y = p_.y_lo + my + (ly - 2 * my) * rng_.uniform();
      const double z = zlo + mz + (p_.extrude - 2 * mz) * rng_.uniform();
      if (overlaps(x, y, z, r)) continue;
      put(x, y, z, r);
      particle q;
      q.type = p_.type;
      q.radius = r;
      q.mass = sphere_mass(r, p_.density);
      q.position = {x, y, z};
      q.velocity = v;
      if (p_.velocity_spread > 0)
        q.velocity = {v.x + p_.velocity_spread * rng_.normal(), v.y + p_.velocity_spread * rng_.normal(),
                      std::min(v.z + p_.velocity_spread * rng_.normal(), 0.5 * v.z)};
      q.groups = p_.groups | mask;
      batch.push_back(q);
    }
    if (batch.size() < want) {
      rng_ = saved_rng;  // the refused batch leaves no trace
      double vol = 0;
      for (const particle& q : batch) vol += detail::sphere_volume(q.radius);
      throw insertion_error(message(
          "stream insertion, batch ", batches_ + 1, " at t = ", sim.time(), " s (step ", sim.step_count(), "): placed ",
          batch.size(), " of ", want, " particles without overlap in ", budget, " attempts; the batch alone would fill ",
          100.0 * double(want) * sizes_.mean_volume() / (lx * ly * p_.extrude), "% of the insertion volume (",
          lx * ly * p_.extrude, " m^3). Lower the rate, or enlarge the face or the extrusion. Nothing of this batch "
          "was inserted; ", inserted_, " particles were inserted before it"));
    }
    sim.add_particles(batch);
    sim.drive(mask, prescribed_velocity{v, {}});
    inserted_ += batch.size();
    ++batches_;
    return batch.size();
  }

  // Progress and the random stream, for checkpoints.
  template <archive_writer W>
  void save_state(W& w) const {
    w.tag("stream_insertion");
    w.put(rng_.state());
    w.put(std::uint64_t(inserted_));
    w.put(std::uint64_t(batches_));
    w.put(next_time_);
  }
  template <archive_reader R>
  void load_state(R& r) {
    r.expect_tag("stream_insertion");
    rng_.set_state(r.template get<std::array<std::uint64_t, 4>>("insertion random state"));
    inserted_ = std::size_t(r.template get<std::uint64_t>("inserted count"));
    batches_ = std::size_t(r.template get<std::uint64_t>("batch count"));
    next_time_ = r.template get<double>("next batch time");
    if (inserted_ > p_.total) r.fail(detail::concat(inserted_, " particles inserted of ", p_.total, " requested"));
  }

 private:
  template <class Sim>
  std::uint32_t stream_mask(const Sim& sim) const {
    return sim.state().group_mask(p_.group_name);
  }

  stream_params p_;
  Sizes sizes_;
  random_stream rng_;
  double interval_ = 0, next_time_ = 0;
  std::size_t batch_ = 0, inserted_ = 0, batches_ = 0;
};

}  // namespace graindem
