// minimal: the seed paper's experiment composed from graindem's policies in
// a few lines: pour a 5 cm slice of the channel, settle it, send a P wave
// through it from a virtual piston, record the in-situ sensors, analyse.
#include <cstdio>

#include <graindem/graindem.hpp>

namespace gd = graindem;

int main() {
  using law = gd::paper_law<gd::coulomb::spring_only>;  // Hertz + Mindlin history + SJKR + EPSD, as LIGGGHTS
  const double L = 0.05, W = 0.02, H = 0.02, R = gd::paper::radius;
  auto sim = gd::make_simulation(gd::particles{}, gd::domain::channel(W, L), gd::paper::pouring_materials(), law{},
                                 gd::velocity_verlet{}, {.dt = 1e-6, .skin = 5e-4}, gd::gravity::lunar(),
                                 gd::plane_walls<law>({gd::plane_wall<law>({.normal = gd::axis::z, .position = 0}),
                                                       gd::plane_wall<law>({.normal = gd::axis::y, .position = 0}),
                                                       gd::plane_wall<law>({.normal = gd::axis::y, .position = L})}));
  gd::stream_insertion<gd::monodisperse> pour({.x_hi = W, .y_hi = L, .z_face = H + 0.1, .extrude = 0.2,
                                               .velocity = {0, 0, -2}, .total = 1500, .rate = 20000,
                                               .density = gd::paper::density, .seed = 1}, gd::monodisperse(R));
  while (sim.time() < pour.end_time() + 0.15) sim.run(1000, [&](auto& s) { pour.step(s); });
  sim.set_materials(gd::paper::materials());  // e = 0.5 and rolling damping after pouring
  gd::trim_above(sim, H);
  gd::settle(sim, {.time_limit = 0.1});
  gd::analyze::sensor_set sensors({.grid = {.y_hi = L, .z_hi = H, .width = W}, .columns = {.y_hi = L, .width = W}},
                                  sim.state(), {.fine_every = 2e-5});
  const double t0 = sim.time();
  sensors.take(sim, t0);
  gd::wave::virtual_piston{{.speed = 1}}.start(sim, {.length = L, .surface = H, .radius = R, .width = W});
  sim.run(15000, [&](auto& s) { sensors.observe(s, t0); });
  const auto r = gd::analyze::analyze_shock(sensors.record(), {.length = L, .fill_height = H, .margin = 0.01});
  std::printf("%zu particles: c_w = %.2f +- %.2f m/s, c_p = %.2f +- %.2f m/s over %zu depths, v_m = %.1f mm/s\n",
              sim.state().size(), r.cw.mean, r.cw.sigma, r.cp.mean, r.cp.sigma, r.rows.size(), 1e3 * r.v_m_mean.mean);
  return sim.lost().empty() && r.cw.mean > 0 ? 0 : 1;
}
