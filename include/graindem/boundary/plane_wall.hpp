#pragma once
// A plane wall perpendicular to a coordinate axis (LIGGGHTS `fix wall/gran
// primitive type T xplane|yplane|zplane`). The plane is two-sided: a particle
// on either side touches it when its centre is within one radius. The wall
// has its own contact law (cohesion or rolling act at the wall only if the
// wall's law has them), its own material type, and one history record per
// particle, cleared on any step the particle does not touch it.
#include <cmath>
#include <string>
#include <vector>

#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/kinematics.hpp>
#include <graindem/core/error.hpp>
#include <graindem/core/force_context.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

enum class axis : int { x = 0, y = 1, z = 2 };

template <class Law>
class plane_wall {
  static_assert(contact_law_type<Law>,
                "[graindem] plane_wall<Law>: Law must be a graindem::contact_law<...>, the wall's own model list");

 public:
  using law_type = Law;
  static constexpr std::size_t history_size = Law::history_size;

  struct params {
    graindem::axis normal = graindem::axis::z;  // the wall is the plane {x_normal = position}
    double position = 0.0;
    int type = 1;                               // material type of the wall
    Law law{};
  };

  plane_wall() = default;
  explicit plane_wall(params p) : p_(std::move(p)) {
    if (!std::isfinite(p_.position))
      throw configuration_error(detail::message("plane wall position ", p_.position, " must be finite"));
  }

  const params& parameters() const { return p_; }
  int axis_index() const { return static_cast<int>(p_.normal); }

  // Registers the per-particle history with the particle storage; the
  // simulation passes the wall's position among its external interactions.
  void attach(particles& p, std::size_t index) { attach(p, "plane_wall." + std::to_string(index) + ".history"); }
  void attach(particles& p, std::string name) {
    name_ = std::move(name);
    if constexpr (history_size > 0) {
      const std::ptrdiff_t h = p.find_attached(name_);
      handle_ = h >= 0 ? std::size_t(h) : p.attach(name_, history_size);
    }
  }

  // Lists the particles within reach of the wall: distance <= R + skin. A
  // particle outside the list has moved less than skin/2 since, so it cannot
  // touch the wall before the next rebuild.
  void rebuild(particles& p, const material_table& m, double skin) {
    m.check_range(p_.type);
    near_.clear();
    const double* xa = p[static_cast<field>(axis_index())];
    const double* rad = p[field::radius];
    double* h = history_size > 0 ? p.attached(handle_) : nullptr;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double dist = std::fabs(xa[i] - p_.position);
      if (dist <= rad[i] + skin) near_.push_back(static_cast<std::uint32_t>(i));
      else if (h) for (std::size_t c = 0; c < history_size; ++c) h[i * history_size + c] = 0.0;
    }
  }

  // Adds the wall's forces; returns the number of particles touching it.
  std::size_t add_forces(force_context& ctx) {
    particles& p = ctx.p;
    const material_table& m = ctx.materials;
    const double dt = ctx.dt;
    const bool update_history = ctx.update_history;
    const int a = axis_index();
    const double* xa = p[static_cast<field>(a)];
    const double* rad = p[field::radius];
    const double* mass = p[field::mass];
    const int* type = p.type();
    double* h = history_size > 0 ? p.attached(handle_) : nullptr;
    std::size_t touching = 0;
    const long nn = long(near_.size());
    GRAINDEM_OMP(parallel for num_threads(thread_count(ctx.threads)) schedule(static) reduction(+ : touching))
    for (long q = 0; q < nn; ++q) {
      const std::uint32_t i = near_[std::size_t(q)];
      // The overlap and normal exactly as LIGGGHTS' primitive wall resolves them.
      const double pos = xa[i];
      const double wall = p_.position;
      const double gap = pos > wall ? pos - wall - rad[i] : wall - pos - rad[i];
      if (!(gap <= 0)) {
        if (h) for (std::size_t c = 0; c < history_size; ++c) h[i * history_size + c] = 0.0;
        continue;
      }
      ++touching;
      contact<double, particle_wall> c;
      c.dt = dt;
      c.update_history = update_history;
      c.deltan = -gap;
      vec3d delta{0.0, 0.0, 0.0};
      component(delta, a) = -(wall - pos);
      c.delta = delta;
      c.radi = rad[i];
      c.r = c.radi - c.deltan;
      c.rinv = 1.0 / c.r;
      c.en = {delta.x * c.rinv, delta.y * c.rinv, delta.z * c.rinv};
      c.reff = rad[i];
      c.mi = mass[i];
      c.meff = mass[i];
      c.omega_i = p.angular_velocity(i);
      contact_kinematics(c, p.velocity(i), vec3d{0.0, 0.0, 0.0});
      double* hi = h ? h + std::size_t(i) * history_size : nullptr;
      double scratch[1] = {0.0};
      p_.law.apply(c, m.coefficients(type[i], p_.type), hi ? hi : scratch);
      p[field::fx][i] += c.force_i.x;
      p[field::fy][i] += c.force_i.y;
      p[field::fz][i] += c.force_i.z;
      p[field::tx][i] += c.torque_i.x;
      p[field::ty][i] += c.torque_i.y;
      p[field::tz][i] += c.torque_i.z;
    }
    touching_ = touching;
    return touching;
  }

  const std::vector<std::uint32_t>& near_particles() const { return near_; }
  std::size_t touching() const { return touching_; }
  const std::string& history_name() const { return name_; }

 private:
  params p_{};
  std::string name_;
  std::size_t handle_ = 0;
  std::vector<std::uint32_t> near_;
  std::size_t touching_ = 0;
};

// Any number of plane walls sharing one contact law, chosen at run time (as a
// program reading a LIGGGHTS script does). Forces are added wall by wall in
// the order given.
template <class Law>
class plane_walls {
 public:
  plane_walls() = default;
  explicit plane_walls(std::vector<plane_wall<Law>> walls) : walls_(std::move(walls)) {}

  void attach(particles& p, std::size_t index) {
    for (std::size_t k = 0; k < walls_.size(); ++k)
      walls_[k].attach(p, "plane_walls." + std::to_string(index) + "." + std::to_string(k) + ".history");
  }
  void rebuild(particles& p, const material_table& m, double skin) {
    for (auto& w : walls_) w.rebuild(p, m, skin);
  }
  std::size_t add_forces(force_context& ctx) {
    std::size_t n = 0;
    for (auto& w : walls_) n += w.add_forces(ctx);
    return n;
  }
  std::size_t size() const { return walls_.size(); }
  const plane_wall<Law>& operator[](std::size_t k) const { return walls_[k]; }

 private:
  std::vector<plane_wall<Law>> walls_;
};

}  // namespace graindem
