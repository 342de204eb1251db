// continue_dump: continues a LIGGGHTS/LAMMPS `dump custom` frame as a graindem
// run. Options mirror the LIGGGHTS properties and model keywords, so a
// LIGGGHTS script translates option by option; the output is `dump custom`
// text that LIGGGHTS' tools, OVITO and Pizza.py read. Run with --help.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {

const char* usage = R"(usage: continue_dump --dump FILE --steps N [options]

Input
  --dump FILE                     LIGGGHTS/LAMMPS dump custom file (id, radius|diameter,
                                  mass|density, x y z required; v, omega optional)
  --frame last|first|K            which frame to continue (default last; K = timestep)
  --density RHO                   density [kg/m^3] when the dump has no mass column

Material (LIGGGHTS fix property/global, one type; walls use the same type)
  --youngsModulus Y               [Pa]                          (default 5e6)
  --poissonsRatio NU                                            (default 0.2)
  --coefficientRestitution E                                    (default 0.5)
  --coefficientFriction MU                                      (default 1.0)
  --coefficientRollingFriction MU_R                             (default 0.8)
  --coefficientRollingViscousDamping ETA_R                      (default 2)
  --cohesionEnergyDensity K_C     [J/m^3]                       (default 1000)
  --coefficientRollingStiffness K_RS   for rolling epsd3        (default 0)

Models (pair_style gran model hertz tangential ... cohesion ... rolling_friction ...)
  --tangential history|none                                     (default history)
  --coulomb liggghts|total_force  Coulomb limit: LIGGGHTS 3.8.0 (spring only) or the
                                  corrected model capping spring + dashpot (default liggghts)
  --cohesion sjkr|none                                          (default sjkr)
  --rolling epsd|epsd2|epsd3|none                               (default epsd)
  --limitForce on|off  --tangential_damping on|off  --tangential_reduce on|off
  --torsionTorque on|off
  Walls (fix wall/gran) use the same models.

Geometry
  --boundary B B B                p (periodic), f (fixed: particles leaving stop the run)
                                  or s (open); default: the dump's flags
  --box XLO XHI YLO YHI ZLO ZHI   override the dump's box bounds
  --wall xplane|yplane|zplane POS a plane wall (repeatable)
  --gravity G DX DY DZ            fix gravity G vector DX DY DZ
  --lost stop|remove              particles leaving a fixed axis (default stop)

Run
  --dt DT                         [s] (default 1e-6)
  --skin S                        [m] neighbour skin (default 0.0005)
  --steps N                       steps to run
  --velocity XLO XHI YLO YHI ZLO ZHI VX VY VZ
                                  set the velocity of particles whose centre is in the box
                                  region (repeatable, applied in order)
  --freeze XLO XHI YLO YHI ZLO ZHI  freeze particles in the region (fix freeze)
  --dump-every K                  write a frame every K steps (default: first and last only)
  --output FILE                   output dump file (default continue.dump)
  --allow-unsafe-dt               run even if dt exceeds 0.2 of the Rayleigh or Hertz time
)";

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "continue_dump: " << what << "\n(run with --help for the options)\n";
  std::exit(2);
}

struct region {
  double lo[3], hi[3];
  bool contains(const gd::vec3d& x) const {
    for (int a = 0; a < 3; ++a)
      if (gd::component(x, a) < lo[a] || gd::component(x, a) > hi[a]) return false;
    return true;
  }
};

struct options {
  std::string dump, frame = "last", output = "continue.dump", boundary[3];
  std::optional<double> density;
  double Y = 5e6, nu = 0.2, e = 0.5, mu = 1.0, mu_r = 0.8, eta_r = 2.0, k_c = 1000.0, k_rs = 0.0;
  std::string tangential = "history", coulomb = "liggghts", cohesion = "sjkr", rolling = "epsd";
  bool limit_force = false, tangential_damping = true, tangential_reduce = false, torsion = false;
  std::optional<std::vector<double>> box;
  std::vector<std::pair<int, double>> walls;
  std::optional<std::vector<double>> gravity;
  std::string lost = "stop";
  double dt = 1e-6, skin = 0.0005;
  long steps = -1, dump_every = 0;
  std::vector<std::pair<region, gd::vec3d>> velocities;
  std::vector<region> freezes;
  bool allow_unsafe = false;
};

double number(const std::string& flag, const char* s) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0') fail(flag + ": '" + s + "' is not a number");
  return v;
}

bool on_off(const std::string& flag, const std::string& v) {
  if (v == "on" || v == "yes") return true;
  if (v == "off" || v == "no") return false;
  fail(flag + ": expected on or off, got '" + v + "'");
}

options parse(int argc, char** argv) {
  options o;
  auto need = [&](int& i, int n, const std::string& flag) {
    if (i + n >= argc) fail(flag + " needs " + std::to_string(n) + " value" + (n > 1 ? "s" : ""));
    std::vector<const char*> v(argv + i + 1, argv + i + 1 + n);
    i += n;
    return v;
  };
  auto numbers = [&](int& i, int n, const std::string& flag) {
    std::vector<double> v;
    for (const char* s : need(i, n, flag)) v.push_back(number(flag, s));
    return v;
  };
  const std::map<std::string, double*> scalars = {
      {"--youngsModulus", &o.Y}, {"--poissonsRatio", &o.nu}, {"--coefficientRestitution", &o.e},
      {"--coefficientFriction", &o.mu}, {"--coefficientRollingFriction", &o.mu_r},
      {"--coefficientRollingViscousDamping", &o.eta_r}, {"--cohesionEnergyDensity", &o.k_c},
      {"--coefficientRollingStiffness", &o.k_rs}, {"--dt", &o.dt}, {"--skin", &o.skin}};
  const std::map<std::string, bool*> switches = {{"--limitForce", &o.limit_force},
                                                 {"--tangential_damping", &o.tangential_damping},
                                                 {"--tangential_reduce", &o.tangential_reduce},
                                                 {"--torsionTorque", &o.torsion}};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      std::exit(0);
    } else if (auto s = scalars.find(a); s != scalars.end()) {
      *s->second = numbers(i, 1, a)[0];
    } else if (auto w = switches.find(a); w != switches.end()) {
      *w->second = on_off(a, need(i, 1, a)[0]);
    } else if (a == "--dump") o.dump = need(i, 1, a)[0];
    else if (a == "--frame") o.frame = need(i, 1, a)[0];
    else if (a == "--density") o.density = numbers(i, 1, a)[0];
    else if (a == "--output") o.output = need(i, 1, a)[0];
    else if (a == "--tangential") o.tangential = need(i, 1, a)[0];
    else if (a == "--coulomb") o.coulomb = need(i, 1, a)[0];
    else if (a == "--cohesion") o.cohesion = need(i, 1, a)[0];
    else if (a == "--rolling") o.rolling = need(i, 1, a)[0];
    else if (a == "--lost") o.lost = need(i, 1, a)[0];
    else if (a == "--boundary") {
      auto v = need(i, 3, a);
      for (int k = 0; k < 3; ++k) o.boundary[k] = v[std::size_t(k)];
    } else if (a == "--box") o.box = numbers(i, 6, a);
    else if (a == "--gravity") o.gravity = numbers(i, 4, a);
    else if (a == "--wall") {
      auto v = need(i, 2, a);
      const std::string kind = v[0];
      const int axis = kind == "xplane" ? 0 : kind == "yplane" ? 1 : kind == "zplane" ? 2 : -1;
      if (axis < 0) fail("--wall: expected xplane, yplane or zplane, got '" + kind + "'");
      o.walls.emplace_back(axis, number(a, v[1]));
    } else if (a == "--steps") o.steps = long(numbers(i, 1, a)[0]);
    else if (a == "--dump-every") o.dump_every = long(numbers(i, 1, a)[0]);
    else if (a == "--velocity") {
      auto v = numbers(i, 9, a);
      o.velocities.push_back({region{{v[0], v[2], v[4]}, {v[1], v[3], v[5]}}, gd::vec3d{v[6], v[7], v[8]}});
    } else if (a == "--freeze") {
      auto v = numbers(i, 6, a);
      o.freezes.push_back(region{{v[0], v[2], v[4]}, {v[1], v[3], v[5]}});
    } else if (a == "--allow-unsafe-dt") o.allow_unsafe = true;
    else fail("unknown option '" + a + "'");
  }
  if (o.dump.empty()) fail("--dump FILE is required");
  if (o.steps < 0) fail("--steps N is required (N >= 0)");
  if (o.dump_every < 0) fail("--dump-every must be positive");
  return o;
}

gd::io::dump_frame select_frame(const options& o) {
  const auto frames = gd::io::read_dump(o.dump);
  if (frames.empty()) fail("'" + o.dump + "' holds no frame");
  if (o.frame == "last") return frames.back();
  if (o.frame == "first") return frames.front();
  const long step = long(number("--frame", o.frame.c_str()));
  for (const auto& f : frames)
    if (f.timestep == step) return f;
  fail("'" + o.dump + "' has no frame at timestep " + o.frame);
}

using tangential_choice = std::variant<gd::tangential_history<gd::coulomb::spring_only>,
                                       gd::tangential_history<gd::coulomb::total_force>, gd::none>;
using cohesion_choice = std::variant<gd::sjkr, gd::none>;
using rolling_choice = std::variant<gd::epsd, gd::epsd2, gd::epsd3, gd::none>;

template <class Law>
int run(const options& o, const gd::io::dump_frame& frame, gd::particles p, gd::domain d, Law law) {
  const gd::material_table materials({{.youngs_modulus = o.Y, .poisson_ratio = o.nu}},
                                     {.restitution = o.e, .friction = o.mu, .rolling_friction = o.mu_r,
                                      .rolling_damping = o.eta_r, .cohesion_energy_density = o.k_c});
  std::vector<gd::plane_wall<Law>> walls;
  for (const auto& [axis, pos] : o.walls)
    walls.emplace_back(typename gd::plane_wall<Law>::params{static_cast<gd::axis>(axis), pos, 1, law});
  const gd::gravity g = o.gravity ? gd::gravity::from_direction((*o.gravity)[0], {(*o.gravity)[1], (*o.gravity)[2],
                                                                                  (*o.gravity)[3]})
                                  : gd::gravity{{0, 0, 0}};
  std::size_t set_v = 0;
  for (const auto& [r, v] : o.velocities)
    for (std::size_t i = 0; i < p.size(); ++i)
      if (r.contains(p.position(i))) {
        p.set_velocity(i, v);
        ++set_v;
      }
  const std::uint32_t frozen = p.define_group("frozen");
  std::size_t n_frozen = 0;
  for (const region& r : o.freezes) n_frozen += p.add_to_group(frozen, [&](std::size_t i) { return r.contains(p.position(i)); });

  gd::simulation_options so{.dt = o.dt, .skin = o.skin};
  so.guard.allow_unsafe = o.allow_unsafe;
  auto sim = gd::make_simulation(std::move(p), d, materials, law, gd::velocity_verlet{}, so, g,
                                 gd::plane_walls<Law>(std::move(walls)));
  sim.set_clock(frame.timestep, double(frame.timestep) * o.dt);
  if (n_frozen) sim.drive(frozen, gd::frozen{});

  gd::io::dump_writer out(o.output, {"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "omegax",
                                     "omegay", "omegaz", "fx", "fy", "fz"});
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(0);
  out.write(sim.state(), sim.box(), sim.step_count());
  std::size_t frames_written = 1;
  const long chunk = o.dump_every > 0 ? o.dump_every : o.steps;
  for (long done = 0; done < o.steps;) {
    const long n = std::min(chunk, o.steps - done);
    sim.run(n);
    done += n;
    out.write(sim.state(), sim.box(), sim.step_count());
    ++frames_written;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& q = sim.state();
  std::printf("continue_dump: %zu particles from '%s' (timestep %lld), %zu given a velocity, %zu frozen\n",
              q.size(), o.dump.c_str(), static_cast<long long>(frame.timestep), set_v, n_frozen);
  std::printf("  ran %ld steps of %g s to timestep %lld (t = %.9g s)\n", o.steps, o.dt,
              static_cast<long long>(sim.step_count()), sim.time());
  std::printf("  kinetic energy %.9g J (rotational %.9g J), %zu pair contacts, %zu neighbour builds\n",
              sim.translational_kinetic_energy(), sim.rotational_kinetic_energy(), sim.contact_count(),
              sim.rebuild_count());
  if (!sim.lost().empty()) std::printf("  %zu particles left the domain and were removed\n", sim.lost().size());
  for (const auto& l : sim.lost())
    std::printf("    id %lld at step %lld, last position (%g, %g, %g)\n", static_cast<long long>(l.last_state.id),
                static_cast<long long>(l.step), l.last_state.position.x, l.last_state.position.y,
                l.last_state.position.z);
  std::printf("  %zu frames written to '%s'; %.3g s wall clock, %.3g million particle-steps/s\n", frames_written,
              o.output.c_str(), wall, wall > 0 ? double(q.size()) * double(o.steps) / wall / 1e6 : 0.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const options o = parse(argc, argv);
  try {
    const gd::io::dump_frame frame = select_frame(o);
    gd::particles p = gd::io::to_particles(frame, {.density = o.density, .radius = std::nullopt});
    gd::domain d = frame.box();
    if (o.box)
      for (std::size_t a = 0; a < 3; ++a) {
        d.axes[a].lo = (*o.box)[2 * a];
        d.axes[a].hi = (*o.box)[2 * a + 1];
      }
    for (std::size_t a = 0; a < 3; ++a) {
      const std::string& b = o.boundary[a];
      if (b.empty()) continue;
      if (b == "p") d.axes[a].kind = gd::axis_kind::periodic;
      else if (b == "f") d.axes[a].kind = gd::axis_kind::bounded;
      else if (b == "s" || b == "m") d.axes[a].kind = gd::axis_kind::open;
      else fail("--boundary: expected p, f or s, got '" + b + "'");
    }
    if (o.lost == "remove") d.on_lost = gd::lost_particle_policy::remove_and_report;
    else if (o.lost != "stop") fail("--lost: expected stop or remove, got '" + o.lost + "'");

    tangential_choice tan;
    if (o.tangential == "none") tan = gd::none{};
    else if (o.tangential != "history") fail("--tangential: expected history or none");
    else if (o.coulomb == "total_force") tan = gd::tangential_history<gd::coulomb::total_force>{};
    else if (o.coulomb != "liggghts") fail("--coulomb: expected liggghts or total_force");
    cohesion_choice coh;
    if (o.cohesion == "none") coh = gd::none{};
    else if (o.cohesion == "sjkr") coh = gd::sjkr{{.tangential_reduce = o.tangential_reduce}};
    else fail("--cohesion: expected sjkr or none");
    rolling_choice rol;
    const gd::epsd::params rp{.torsion = o.torsion, .stiffness_factor = o.k_rs};
    if (o.rolling == "epsd") rol = gd::epsd{rp};
    else if (o.rolling == "epsd2") rol = gd::epsd2{{.torsion = o.torsion, .stiffness_factor = 0}};
    else if (o.rolling == "epsd3") rol = gd::epsd3{{.torsion = o.torsion, .stiffness_factor = o.k_rs}};
    else if (o.rolling == "none") rol = gd::none{};
    else fail("--rolling: expected epsd, epsd2, epsd3 or none");
    const gd::hertz normal{{.limit_force = o.limit_force, .tangential_damping = o.tangential_damping}};

    return std::visit(
        [&](auto t, auto c, auto r) {
          using law = gd::contact_law<gd::hertz, decltype(t), decltype(c), decltype(r)>;
          return run(o, frame, std::move(p), d, law{normal, t, c, r});
        },
        tan, coh, rol);
  } catch (const gd::error& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
