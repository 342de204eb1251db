// continue_dump: continues a LIGGGHTS/LAMMPS `dump custom` frame as a graindem
// run. Options mirror the LIGGGHTS properties and model keywords, so a
// LIGGGHTS script translates option by option; a LAMMPS script's granular
// model words (pair_coeff * * ..., fix wall/gran granular ...) are taken as
// they are (--pair-granular, --wall-granular). The output is `dump custom`
// text that LIGGGHTS' tools, OVITO and Pizza.py read. Run with --help.
#include <algorithm>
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

#include "../common/command_line.hpp"
#include "../common/run_log.hpp"

namespace gd = graindem;

namespace {

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "continue_dump: " << what << "\n(continue_dump --help lists the options)\n";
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
  double density = 0;  // 0: the dump has a mass or density column
  double Y = 5e6, nu = 0.2, e = 0.5, mu = 1.0, mu_r = 0.8, eta_r = 2.0, k_c = 1000.0, k_rs = 0.0;
  std::string model = "hertz", tangential = "history", coulomb = "liggghts", cohesion = "sjkr", rolling = "epsd";
  double characteristic_velocity = 0;  // model hooke
  std::string pair_granular, wall_granular;  // LAMMPS' model words (empty: the LIGGGHTS options)
  bool limit_force = false, tangential_damping = true, tangential_reduce = false, torsion = false;
  std::vector<double> box;                   // empty: the dump's
  std::vector<std::pair<int, double>> walls;
  std::vector<double> gravity;               // empty: none
  std::string lost = "stop";
  double dt = 1e-6, skin = 0.0005;
  long steps = 0, dump_every = 0;
  std::vector<std::pair<region, gd::vec3d>> velocities;
  std::vector<region> freezes, unintegrated;
  bool allow_unsafe = false;
  double max_start_overlap = 0.1;  // of the smaller radius of a pair
  bool allow_start_overlap = false;
};

// The options, or the exit status when the program is to stop here.
std::variant<options, int> parse(int argc, char** argv) {
  options o;
  graindem_programs::command_line cli(
      "continue_dump",
      "Continues a LIGGGHTS/LAMMPS `dump custom` frame as a graindem run. The options mirror the LIGGGHTS "
      "properties and model keywords, so a LIGGGHTS script translates option by option; the output is `dump "
      "custom` text that LIGGGHTS' tools, OVITO and Pizza.py read.");
  cli.text("--dump", o.dump, "LIGGGHTS/LAMMPS dump custom file (id, radius|diameter, mass|density, x y z; v, omega "
                             "optional; .gz read through gzip)", "FILE")->required()->check(CLI::ExistingFile)->group("Input");
  cli.text("--frame", o.frame, "which frame to continue: last, first or the timestep K", "last|first|K")
      ->check(CLI::IsMember({"last", "first"}) | cli.whole)
      ->group("Input");
  cli.number("--density", o.density, "density when the dump has no mass column (0: it has one)", "kg/m^3")
      ->check(cli.non_negative)->group("Input");

  const std::string m = "Material (fix property/global, one type; walls use the same type)";
  cli.number("--youngsModulus", o.Y, "Young's modulus Y", "Pa")->check(cli.positive)->group(m);
  cli.number("--poissonsRatio", o.nu, "Poisson's ratio nu")->check(CLI::Range(-1.0, 0.5))->group(m);
  cli.number("--coefficientRestitution", o.e, "coefficient of restitution e")->check(CLI::Range(0.0, 1.0))->group(m);
  cli.number("--coefficientFriction", o.mu, "sliding friction mu")->check(cli.non_negative)->group(m);
  cli.number("--coefficientRollingFriction", o.mu_r, "rolling friction mu_r")->check(cli.non_negative)->group(m);
  cli.number("--coefficientRollingViscousDamping", o.eta_r, "rolling viscous damping eta_r")
      ->check(cli.non_negative)->group(m);
  cli.number("--cohesionEnergyDensity", o.k_c, "SJKR cohesion energy density k_c", "J/m^3")
      ->check(cli.non_negative)->group(m);
  cli.number("--coefficientRollingStiffness", o.k_rs, "rolling stiffness factor, for rolling epsd3")
      ->check(cli.non_negative)->group(m);
  cli.number("--characteristicVelocity", o.characteristic_velocity,
             "the impact speed whose Hertz stiffness model hooke takes (fix property/global characteristicVelocity)",
             "m/s")->check(cli.non_negative)->group(m);

  const std::string k = "Models (pair_style gran model hertz tangential ... cohesion ... rolling_friction ...; "
                        "walls (fix wall/gran) use the same)";
  const std::string lg = "LAMMPS granular models (pair_style granular; these replace the LIGGGHTS models and "
                        "material options above, except --density)";
  cli.text("--pair-granular", o.pair_granular,
           "the words after `pair_coeff * *` of a LAMMPS granular script, e.g. \"hertz/material 1e5 0.3 0.3 "
           "tangential mindlin NULL 1.0 0.5 rolling sds 500 200 0.3 twisting marshall\" (every type alike)",
           "WORDS")->group(lg);
  cli.text("--wall-granular", o.wall_granular,
           "the words after `fix ID group wall/gran granular`: the wall's models, then optionally its style "
           "(xplane|yplane|zplane LO HI, NULL for none) as in LAMMPS; --wall adds more planes with the same models",
           "WORDS")->group(lg);
  cli.choice("--model", o.model, {"hertz", "hooke"},
             "normal model: hertz, or hooke (its stiffness from --characteristicVelocity)")->group(k);
  cli.choice("--tangential", o.tangential, {"history", "none"}, "tangential model")->group(k);
  cli.choice("--coulomb", o.coulomb, {"liggghts", "total_force"},
             "Coulomb limit: LIGGGHTS 3.8.0's (the spring only) or the corrected one capping spring + dashpot")
      ->group(k);
  cli.choice("--cohesion", o.cohesion, {"sjkr", "none"}, "cohesion model")->group(k);
  cli.choice("--rolling", o.rolling, {"epsd", "epsd2", "epsd3", "none"}, "rolling friction model")->group(k);
  const std::vector<std::string> on_off = {"on", "off", "yes", "no"};
  std::string limit_force = "off", tangential_damping = "on", tangential_reduce = "off", torsion = "off";
  cli.choice("--limitForce", limit_force, on_off, "limitForce")->group(k);
  cli.choice("--tangential_damping", tangential_damping, on_off, "tangential_damping")->group(k);
  cli.choice("--tangential_reduce", tangential_reduce, on_off, "tangential_reduce")->group(k);
  cli.choice("--torsionTorque", torsion, on_off, "torsionTorque")->group(k);

  const std::string g = "Geometry";
  std::vector<std::string> boundary;
  cli.values("--boundary", boundary, 3, false,
             "boundary flags of x y z: p (periodic), f (fixed: a particle leaving stops the run) or s (open); "
             "default: the dump's", "B B B")
      ->check(CLI::IsMember({"p", "f", "s", "m"}))->group(g);
  cli.values("--box", o.box, 6, false, "override the dump's box bounds [m]", "XLO XHI YLO YHI ZLO ZHI")->group(g);
  std::vector<std::string> walls;
  cli.values("--wall", walls, 2, true, "a plane wall at POS [m] (repeatable)", "xplane|yplane|zplane POS")->group(g);
  cli.values("--gravity", o.gravity, 4, false, "fix gravity G [m/s^2] along the vector DX DY DZ", "G DX DY DZ")
      ->group(g);
  cli.choice("--lost", o.lost, {"stop", "remove"}, "a particle leaving a fixed axis stops the run, or is removed "
                                                   "and reported")->group(g);

  const std::string r = "Run";
  cli.number("--dt", o.dt, "time step", "s")->check(cli.positive)->group(r);
  cli.number("--skin", o.skin, "neighbour skin", "m")->check(cli.non_negative)->group(r);
  cli.count("--steps", o.steps, "steps to run")->required()->group(r);
  std::vector<double> velocities, freezes, unintegrated;
  cli.values("--velocity", velocities, 9, true,
             "set the velocity [m/s] of the particles whose centre is in the box region [m] (repeatable, applied in "
             "order)", "XLO XHI YLO YHI ZLO ZHI VX VY VZ")->group(r);
  cli.values("--freeze", freezes, 6, true, "freeze the particles in the region [m] (fix freeze; repeatable)",
             "XLO XHI YLO YHI ZLO ZHI")->group(r);
  cli.values("--unintegrated", unintegrated, 6, true,
             "leave the particles in the region [m] out of the integration, as LIGGGHTS leaves those outside every "
             "fix nve/sphere group: they keep their place, velocity and spin, feel forces and keep their own mass "
             "in contacts (repeatable)",
             "XLO XHI YLO YHI ZLO ZHI")
      ->group(r);
  cli.count("--dump-every", o.dump_every, "write a frame every K steps (0: the first and last only)")->group(r);
  cli.text("--output", o.output, "output dump file (gzip-compressed when its name ends in .gz)", "FILE")->group(r);
  cli.flag("--allow-unsafe-dt", o.allow_unsafe, "run even if dt exceeds 0.2 of the Rayleigh or Hertz time")->group(r);
  cli.number("--max-start-overlap", o.max_start_overlap,
             "refuse a start state in which two particles overlap by more than this fraction of the smaller radius")
      ->check(cli.non_negative)
      ->group(r);
  cli.flag("--allow-start-overlap", o.allow_start_overlap,
           "run a start state beyond --max-start-overlap anyway (its largest overlap is reported either way)")
      ->group(r);
  if (const auto done = cli.parse(argc, argv, "continue_dump --dump FILE --steps N")) return *done;

  auto yes = [](const std::string& v) { return v == "on" || v == "yes"; };
  o.limit_force = yes(limit_force);
  o.tangential_damping = yes(tangential_damping);
  o.tangential_reduce = yes(tangential_reduce);
  o.torsion = yes(torsion);
  for (std::size_t a = 0; a < boundary.size() && a < 3; ++a) o.boundary[a] = boundary[a];
  for (std::size_t i = 0; i + 1 < walls.size(); i += 2) {
    const std::string& kind = walls[i];
    const int axis = kind == "xplane" ? 0 : kind == "yplane" ? 1 : kind == "zplane" ? 2 : -1;
    if (axis < 0) fail("--wall: expected xplane, yplane or zplane, got '" + kind + "'");
    if (!graindem_programs::detail::finite_text(walls[i + 1]))
      fail("--wall " + kind + ": '" + walls[i + 1] + "' is not a finite number");
    o.walls.emplace_back(axis, std::strtod(walls[i + 1].c_str(), nullptr));
  }
  for (std::size_t i = 0; i + 9 <= velocities.size(); i += 9) {
    const double* v = &velocities[i];
    o.velocities.push_back({region{{v[0], v[2], v[4]}, {v[1], v[3], v[5]}}, gd::vec3d{v[6], v[7], v[8]}});
  }
  for (std::size_t i = 0; i + 6 <= freezes.size(); i += 6) {
    const double* v = &freezes[i];
    o.freezes.push_back(region{{v[0], v[2], v[4]}, {v[1], v[3], v[5]}});
  }
  for (std::size_t i = 0; i + 6 <= unintegrated.size(); i += 6) {
    const double* v = &unintegrated[i];
    o.unintegrated.push_back(region{{v[0], v[2], v[4]}, {v[1], v[3], v[5]}});
  }
  return o;
}

// One frame at a time: a long dump's other frames are read past, not kept.
gd::io::dump_frame select_frame(const options& o) {
  if (o.frame == "last") return gd::io::read_last_frame(o.dump);
  gd::io::dump_reader r(o.dump);
  const bool first = o.frame == "first";
  const long step = first ? 0 : std::stol(o.frame);  // a whole number: checked when parsed
  bool any = false;
  while (auto f = r.next()) {
    any = true;
    if (first || f->timestep == step) return std::move(*f);
  }
  if (!any) fail("'" + o.dump + "' holds no frame");
  fail("'" + o.dump + "' has no frame at timestep " + o.frame);
}

using normal_choice = std::variant<gd::hertz, gd::hooke>;
using tangential_choice = std::variant<gd::tangential_history<gd::coulomb::spring_only>,
                                       gd::tangential_history<gd::coulomb::total_force>, gd::none>;
using cohesion_choice = std::variant<gd::sjkr, gd::none>;
using rolling_choice = std::variant<gd::epsd, gd::epsd2, gd::epsd3, gd::none>;

// The walls: planes at o.walls (and, for LAMMPS' models, those of the
// --wall-granular style), of material type wall_type, with wall_law.
template <class Law>
int run(const options& o, const gd::io::dump_frame& frame, gd::particles p, gd::domain d, Law law,
        const gd::material_table& materials, const std::vector<std::pair<int, double>>& planes, const Law& wall_law,
        int wall_type, graindem_programs::run_log& log) {
  std::vector<gd::plane_wall<Law>> walls;
  for (const auto& [axis, pos] : planes)
    walls.emplace_back(typename gd::plane_wall<Law>::params{static_cast<gd::axis>(axis), pos, wall_type, wall_law});
  const gd::gravity g = !o.gravity.empty() ? gd::gravity::from_direction(o.gravity[0], {o.gravity[1], o.gravity[2],
                                                                                      o.gravity[3]})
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
  const std::uint32_t held = p.define_group("unintegrated");
  for (const region& r : o.unintegrated) p.add_to_group(held, [&](std::size_t i) { return r.contains(p.position(i)); });

  const gd::start_overlap start = gd::check_start_overlap(
      p, d, o.max_start_overlap, o.allow_start_overlap,
      "give --allow-start-overlap to run it anyway, or --max-start-overlap to change the limit");
  // before the run, so that it is read whatever the run then does
  std::printf("continue_dump: start state: %s%s\n", gd::describe(start).c_str(),
              start.fraction > o.max_start_overlap ? " (beyond --max-start-overlap, run as --allow-start-overlap asked)"
                                                   : "");
  log.note("start state: " + gd::describe(start));
  gd::simulation_options so{.dt = o.dt, .skin = o.skin};
  so.guard.allow_unsafe = o.allow_unsafe;
  auto sim = gd::make_simulation(std::move(p), d, materials, law, gd::velocity_verlet{}, so, g,
                                 gd::plane_walls<Law>(std::move(walls)));
  sim.set_clock(frame.timestep, double(frame.timestep) * o.dt);
  if (n_frozen) sim.drive(frozen, gd::frozen{});
  const std::size_t n_held = sim.leave_unintegrated(held);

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
  out.close();  // a .gz output: gzip has finished it
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& q = sim.state();
  std::printf("continue_dump: %zu particles from '%s' (timestep %lld), %zu given a velocity, %zu frozen, %zu left "
              "unintegrated\n",
              q.size(), o.dump.c_str(), static_cast<long long>(frame.timestep), set_v, n_frozen, n_held);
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
  const double work = double(q.size()) * double(o.steps);
  std::printf("  %zu frames written to '%s'; %.3g s wall clock, %.3g million particle-steps/s\n", frames_written,
              o.output.c_str(), wall, wall > 0 ? work / wall / 1e6 : 0.0);
  log.note(std::to_string(q.size()) + " particles (" + std::to_string(n_frozen) + " frozen, " +
           std::to_string(n_held) + " left unintegrated), " + std::to_string(o.steps) + " steps: " +
           graindem_programs::throughput_text(work, wall) + "; " + std::to_string(frames_written) +
           " frames written, " + std::to_string(sim.lost().size()) + " particles lost");
  return 0;
}

// LAMMPS' granular models, read from their own words: one law with the
// whole menu (graindem::lammps::granular_law), its models chosen per slot.
int run_lammps(const options& o, const gd::io::dump_frame& frame, gd::particles p, const gd::domain& d,
               graindem_programs::run_log& log) {
  namespace lm = gd::lammps;
  if (o.pair_granular.empty()) fail("--wall-granular needs --pair-granular (the particles' own models)");
  const lm::granular_model pair = lm::parse_granular(o.pair_granular);
  std::optional<lm::granular_model> wall;
  std::vector<std::pair<int, double>> planes = o.walls;
  if (!o.wall_granular.empty()) {
    std::vector<std::string> style;
    wall = lm::parse_granular(o.wall_granular, true, &style);
    if (!style.empty()) {
      const std::string& kind = style[0];
      const int axis = kind == "xplane" ? 0 : kind == "yplane" ? 1 : kind == "zplane" ? 2 : -1;
      if (axis < 0 || style.size() != 3)
        fail("--wall-granular: the wall style must be xplane|yplane|zplane LO HI (NULL for none), got '" +
             o.wall_granular.substr(o.wall_granular.find(kind)) + "'");
      for (int side = 1; side <= 2; ++side) {
        if (style[std::size_t(side)] == "NULL") continue;
        if (!graindem_programs::detail::finite_text(style[std::size_t(side)]))
          fail("--wall-granular " + kind + ": '" + style[std::size_t(side)] + "' is not a finite number or NULL");
        planes.emplace_back(axis, std::strtod(style[std::size_t(side)].c_str(), nullptr));
      }
    }
  } else if (!planes.empty()) {
    fail("--wall with --pair-granular needs the walls' own models: --wall-granular WORDS");
  }
  int types = 1;
  for (std::size_t i = 0; i < p.size(); ++i) types = std::max(types, p.type()[i]);
  const gd::material_table materials = lm::granular_materials(pair, types, wall ? &*wall : nullptr);
  std::printf("continue_dump: LAMMPS pair_style granular: %s\n", pair.describe().c_str());
  log.note("pair granular: " + pair.describe());
  if (wall) {
    std::printf("continue_dump: LAMMPS fix wall/gran granular: %s, %zu planes\n", wall->describe().c_str(),
                planes.size());
    log.note("wall granular: " + wall->describe());
  }
  return run(o, frame, std::move(p), d, pair.law, materials, planes, wall ? wall->law : pair.law, types + 1, log);
}

}  // namespace

int main(int argc, char** argv) {
  const auto parsed = parse(argc, argv);
  if (const int* status = std::get_if<int>(&parsed)) return *status;
  const options& o = std::get<options>(parsed);
  try {
    // beside the output: OUTPUT.log
    graindem_programs::run_log log(o.output + ".log", graindem_programs::typed_command(argc, argv),
                                   graindem_programs::version_text("continue_dump"));
    const gd::io::dump_frame frame = select_frame(o);
    const std::optional<double> density = o.density > 0 ? std::optional<double>(o.density) : std::nullopt;
    gd::particles p = gd::io::to_particles(frame, {.density = density, .radius = std::nullopt});
    gd::domain d = frame.box();
    if (!o.box.empty())
      for (std::size_t a = 0; a < 3; ++a) {
        d.axes[a].lo = o.box[2 * a];
        d.axes[a].hi = o.box[2 * a + 1];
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

    if (!o.pair_granular.empty() || !o.wall_granular.empty()) {
      const int status = run_lammps(o, frame, std::move(p), d, log);
      log.finish(status);
      return status;
    }
    const gd::material_table materials({{.youngs_modulus = o.Y, .poisson_ratio = o.nu}},
                                       {.restitution = o.e, .friction = o.mu, .rolling_friction = o.mu_r,
                                        .rolling_damping = o.eta_r, .cohesion_energy_density = o.k_c});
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
    normal_choice normal = gd::hertz{{.limit_force = o.limit_force, .tangential_damping = o.tangential_damping}};
    if (o.model == "hooke") {
      if (!(o.characteristic_velocity > 0)) fail("--model hooke needs --characteristicVelocity V (m/s, > 0)");
      normal = gd::hooke{{.characteristic_velocity = o.characteristic_velocity, .limit_force = o.limit_force,
                          .tangential_damping = o.tangential_damping}};
    } else if (o.model != "hertz") {
      fail("--model: expected hertz or hooke");
    }

    // every composition of the choices is compiled; the options pick one
    const int status = std::visit(
        [&](auto n, auto t, auto c, auto r) {
          using law = gd::contact_law<decltype(n), decltype(t), decltype(c), decltype(r)>;
          const law l{n, t, c, r};
          return run(o, frame, std::move(p), d, l, materials, o.walls, l, 1, log);
        },
        normal, tan, coh, rol);
    log.finish(status);
    return status;
  } catch (const gd::error& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
