#pragma once
// The prescribed motions of a simulation (drive/group_motion.hpp): which
// groups are driven since when, checking a motion before it starts,
// applying all of them at a step's time, releasing groups back to the
// integrator, and storing them in a checkpoint.
//
// A step resolves the motions once at its time (resolve: the same for every
// particle of a group, so a motion's functions are called once per step and
// never from the step's threads), then applies them range by range
// (apply_resolved), in the order the groups were driven, so one pass over
// all particles and the threads' passes over their ranges give the same
// numbers.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <graindem/core/archive.hpp>
#include <graindem/core/error.hpp>
#include <graindem/drive/group_motion.hpp>
#include <graindem/integrate/velocity_verlet.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

class driver_set {
 public:
  // A group's prescribed motion and when it started.
  struct driver {
    std::uint32_t mask;
    group_motion m;
    double t0;
  };

  // Throws configuration_error if the motion cannot be run.
  static void validate(const group_motion& m) {
    if (const auto* t = std::get_if<prescribed_trajectory>(&m))
      if (!t->displacement || !t->velocity)
        throw configuration_error(message("prescribed_trajectory needs both a displacement and a velocity function"));
    if (const auto* o = std::get_if<oscillation>(&m)) {
      const vec3d a = o->amplitude;
      if (!(o->frequency > 0) || !std::isfinite(o->frequency) || !std::isfinite(a.x) || !std::isfinite(a.y) ||
          !std::isfinite(a.z) || !(o->duration >= 0))
        throw configuration_error(message("oscillation: frequency ", o->frequency, " Hz must be positive, amplitude (",
                                                  a.x, ", ", a.y, ", ", a.z, ") m finite, duration ", o->duration,
                                                  " s non-negative"));
    }
  }

  // Prescribes motion m, from time t, to every particle now in the
  // group(s) `mask`; returns how many. A particle driven by another motion
  // is refused.
  std::size_t drive(particles& p, std::uint32_t mask, group_motion m, double t, double dt) {
    validate(m);
    if (origin_ == std::size_t(-1)) origin_ = p.attach("drive.origin", 3);
    std::size_t n = 0;
    double* o = p.attached(origin_);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!(p.groups()[i] & mask)) continue;
      for (const driver& other : drivers_)
        if (p.groups()[i] & other.mask)
          throw configuration_error(message("particle ", p.id()[i], " is already driven by another group motion"));
      if (p.motion_of()[i] == motion::held)
        throw configuration_error(message("particle ", p.id()[i],
                                                  " is left out of the integration (held); integrate it again before "
                                                  "driving it"));
      p.set_motion(i, motion::driven);
      o[3 * i] = p[field::x][i];
      o[3 * i + 1] = p[field::y][i];
      o[3 * i + 2] = p[field::z][i];
      ++n;
    }
    drivers_.push_back(driver{mask, std::move(m), t});
    const resolved now = resolve_one(drivers_.back(), t);
    apply(&now, 1, p, dt, 0, p.size());
    return n;
  }

  // Returns the group(s) `mask` to the integrator.
  void release(particles& p, std::uint32_t mask) {
    drivers_.erase(std::remove_if(drivers_.begin(), drivers_.end(), [&](const driver& d) { return d.mask == mask; }),
                   drivers_.end());
    for (std::size_t i = 0; i < p.size(); ++i)
      if ((p.groups()[i] & mask) && p.driven(i) && !drives(p, i)) p.set_motion(i, motion::integrated);
  }
  // Takes the particles of group(s) `mask` for which pred(index) holds out
  // of the group and, unless another motion drives them, back to the
  // integrator. Returns how many.
  template <class Pred>
  std::size_t release_if(particles& p, std::uint32_t mask, Pred pred) const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!(p.groups()[i] & mask) || !pred(i)) continue;
      p.groups()[i] &= ~mask;
      if (p.driven(i) && !drives(p, i)) p.set_motion(i, motion::integrated);
      ++n;
    }
    return n;
  }

  // Leaves the particles now in group(s) `mask` out of the integration
  // (motion::held, LIGGGHTS' particles outside every `fix nve/sphere`
  // group); returns how many. A driven particle is refused: it is not
  // integrated already, and a held one would keep the prescription's last
  // velocity with its own finite mass, which no LIGGGHTS script does either.
  std::size_t hold(particles& p, std::uint32_t mask) const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!(p.groups()[i] & mask)) continue;
      if (p.driven(i))
        throw configuration_error(message("particle ", p.id()[i],
                                                  " is driven by a group motion; it cannot also be left unintegrated"));
      p.set_motion(i, motion::held);
      ++n;
    }
    return n;
  }
  // Returns the held particles of group(s) `mask` to the integrator; returns how many.
  std::size_t unhold(particles& p, std::uint32_t mask) const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if ((p.groups()[i] & mask) && p.motion_of()[i] == motion::held) {
        p.set_motion(i, motion::integrated);
        ++n;
      }
    return n;
  }

  bool drives(const particles& p, std::size_t i) const {
    for (const driver& d : drivers_)
      if (p.groups()[i] & d.mask) return true;
    return false;
  }

  // Every motion at time t, for apply_resolved.
  void resolve(double t) {
    now_.resize(drivers_.size());
    for (std::size_t k = 0; k < drivers_.size(); ++k) now_[k] = resolve_one(drivers_[k], t);
  }
  // The resolved motions on the group members among particles [begin, end).
  void apply_resolved(particles& p, double dt, std::size_t begin, std::size_t end) const {
    apply(now_.data(), now_.size(), p, dt, begin, end);
  }
  // Every motion at time t on every particle.
  void apply_all(particles& p, double t, double dt) {
    resolve(t);
    apply_resolved(p, dt, 0, p.size());
  }

  const std::vector<driver>& motions() const { return drivers_; }
  bool empty() const { return drivers_.empty(); }
  // The attached field of start positions (size_t(-1) before any motion).
  std::size_t origin_field() const { return origin_; }

  // ---- checkpoints (the simulation section keeps this layout) ---------------
  template <archive_writer Writer>
  void save_motions(Writer& w) const {
    w.put(std::uint64_t(drivers_.size()));
    for (const driver& d : drivers_) save_one(w, d);
  }
  template <archive_reader Reader>
  void load_motions(Reader& r) {
    const auto nd = r.template get<std::uint64_t>("driver count");
    if (nd > 64) r.fail(detail::concat(nd, " prescribed motions is not plausible"));
    drivers_.clear();
    for (std::uint64_t k = 0; k < nd; ++k) drivers_.push_back(load_one(r));
  }
  template <archive_writer Writer>
  void save_origin(Writer& w) const {
    w.put(std::uint64_t(origin_));
  }
  template <archive_reader Reader>
  void load_origin(Reader& r, const particles& p) {
    origin_ = std::size_t(r.template get<std::uint64_t>("drive origin field"));
    if (origin_ != std::size_t(-1) && (origin_ >= 1024 || p.find_attached("drive.origin") != std::ptrdiff_t(origin_)))
      r.fail("the drive origin field is missing");
    if (!drivers_.empty() && origin_ == std::size_t(-1)) r.fail("prescribed motions without their origin field");
  }

 private:
  // A motion evaluated at one time.
  struct resolved {
    std::uint32_t mask;
    bool drift;         // prescribed velocity: move with it first
    bool set_position;  // origin + offset * scale, per particle as the motion writes it
    vec3d offset;
    double scale;
    vec3d velocity, angular_velocity;
  };

  static resolved resolve_one(const driver& dr, double t) {
    resolved n{dr.mask, false, false, {}, 1.0, {}, {}};
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, prescribed_velocity>) {
            n.drift = t > dr.t0;
            n.velocity = m.velocity;
            n.angular_velocity = m.angular_velocity;
          } else if constexpr (std::is_same_v<M, oscillation>) {
            const double tau = std::min(t - dr.t0, m.duration);
            const double phase = 2 * 3.14159265358979323846 * m.frequency * tau;
            const double s = std::sin(phase), c = t - dr.t0 < m.duration ? std::cos(phase) : 0.0;
            const double w = 2 * 3.14159265358979323846 * m.frequency;
            n.set_position = true;
            n.offset = m.amplitude;
            n.scale = s;
            n.velocity = {w * m.amplitude.x * c, w * m.amplitude.y * c, w * m.amplitude.z * c};
          } else if constexpr (std::is_same_v<M, prescribed_trajectory>) {
            n.set_position = true;
            n.offset = m.displacement(t - dr.t0);
            n.velocity = m.velocity(t - dr.t0);
          }  // frozen: zero velocities
        },
        dr.m);
    return n;
  }

  void apply(const resolved* now, std::size_t count, particles& p, double dt, std::size_t begin,
             std::size_t end) const {
    const double* o = origin_ == std::size_t(-1) ? nullptr : p.attached(origin_);
    const std::uint32_t* groups = p.groups();
    for (std::size_t k = 0; k < count; ++k) {
      const resolved& n = now[k];
      for (std::size_t i = begin; i < end; ++i) {
        if (!(groups[i] & n.mask)) continue;
        if (n.drift) detail::drift(p, i, dt);
        if (n.set_position)
          p.set_position(i, {o[3 * i] + n.offset.x * n.scale, o[3 * i + 1] + n.offset.y * n.scale,
                             o[3 * i + 2] + n.offset.z * n.scale});
        p.set_velocity(i, n.velocity);
        p.set_angular_velocity(i, n.angular_velocity);
      }
    }
  }

  template <archive_writer Writer>
  static void save_one(Writer& w, const driver& d) {
    w.put(d.mask);
    w.put(d.t0);
    w.put(std::uint32_t(d.m.index()));
    std::visit(
        [&](const auto& m) {
          using M = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<M, prescribed_velocity>) {
            w.put(m.velocity);
            w.put(m.angular_velocity);
          } else if constexpr (std::is_same_v<M, oscillation>) {
            w.put(m.amplitude);
            w.put(m.frequency);
            w.put(m.duration);
          } else if constexpr (std::is_same_v<M, prescribed_trajectory>) {
            throw configuration_error(message(
                "a prescribed_trajectory (a user function) cannot be stored in a checkpoint; use "
                "oscillation or prescribed_velocity, or release the group before saving"));
          }
        },
        d.m);
  }
  template <archive_reader Reader>
  static driver load_one(Reader& r) {
    const auto mask = r.template get<std::uint32_t>("driver group");
    const double t0 = r.template get<double>("driver start");
    const auto kind = r.template get<std::uint32_t>("driver kind");
    switch (kind) {
      case 0: return {mask, frozen{}, t0};
      case 1: {
        prescribed_velocity v;
        v.velocity = r.template get<vec3d>("driver velocity");
        v.angular_velocity = r.template get<vec3d>("driver angular velocity");
        return {mask, v, t0};
      }
      case 2: {
        oscillation o;
        o.amplitude = r.template get<vec3d>("oscillation amplitude");
        o.frequency = r.template get<double>("oscillation frequency");
        o.duration = r.template get<double>("oscillation duration");
        return {mask, o, t0};
      }
      default: r.fail(detail::concat("unknown prescribed motion kind ", kind));
    }
  }

  std::vector<driver> drivers_;
  std::vector<resolved> now_;  // drivers_ resolved at the current step
  std::size_t origin_ = std::size_t(-1);
};

}  // namespace graindem
