// A new external force: Stokes drag F = -6 pi mu R v on every particle, as
// a user adds a fluid to graindem. An external interaction is any type with
// add_forces(force_context&); one that can also work a range of particles at
// a time (inside the force loop's threads) declares it in `hooks`
// (boundary/external_hooks.hpp, docs/extending.md). Checked against its
// closed form: a sphere falling from rest reaches v(t) = v_t (1 - exp(-t/tau)),
// v_t = m g / (6 pi mu R), tau = m / (6 pi mu R).
#include <cmath>
#include <cstdio>

#include <graindem/graindem.hpp>

namespace gd = graindem;

struct stokes_drag {
  static constexpr gd::external_hooks hooks{.ranges = true};
  double viscosity = 0;  // mu [Pa s]

  void add_forces(gd::force_context& ctx) const { add_forces_range(ctx, 0, ctx.p.size(), 0); }
  // A particle's force must not depend on how the particles are split
  // among threads: here each is its own.
  void add_forces_range(gd::force_context& ctx, std::size_t begin, std::size_t end, int) const {
    gd::particles& p = ctx.p;
    const double* r = p[gd::field::radius];
    const double* v[3] = {p[gd::field::vx], p[gd::field::vy], p[gd::field::vz]};
    double* f[3] = {p[gd::field::fx], p[gd::field::fy], p[gd::field::fz]};
    for (std::size_t i = begin; i < end; ++i) {
      const double c = 6 * M_PI * viscosity * r[i];
      for (int a = 0; a < 3; ++a) f[a][i] -= c * v[a][i];
    }
  }
};

int main() {
  using law = gd::paper_law<>;
  const double R = 1e-3, rho = 2500, m = gd::sphere_mass(R, rho), mu = 0.1, g = 9.81, dt = 1e-6;
  gd::particles p;
  p.add({.radius = R, .mass = m, .position = {0, 0, 0.5}});
  gd::domain box;
  for (auto& a : box.axes) a = {gd::axis_kind::bounded, -1, 1};
  auto sim = gd::make_simulation(std::move(p), box, gd::paper::materials(), law{}, gd::velocity_verlet{},
                                 {.dt = dt}, gd::gravity::from_direction(g, {0, 0, -1}), stokes_drag{mu});
  const double tau = m / (6 * M_PI * mu * R), vt = m * g / (6 * M_PI * mu * R);
  double worst = 0;
  for (int k = 1; k <= 10; ++k) {
    sim.run(std::int64_t(0.2 * tau / dt));
    const double expected = -vt * (1 - std::exp(-sim.time() / tau));
    worst = std::max(worst, std::fabs(sim.state().velocity(0).z - expected) / vt);
  }
  std::printf("Stokes drag, mu = %g Pa s: v_t = %.4f m/s, tau = %.4f s; after %.3f s v_z = %.6f m/s, closed form "
              "%.6f (largest difference %.2e of v_t)\n",
              mu, vt, tau, sim.time(), sim.state().velocity(0).z, -vt * (1 - std::exp(-sim.time() / tau)), worst);
  // the step kicks with the drag of the velocity a half step old: an error of
  // order dt / tau in v (3.3e-5 of v_t here, 3.3e-4 at dt = 1e-5 s: first
  // order, below dt / tau = 1.8e-4)
  return worst < dt / tau ? 0 : 1;
}
