#pragma once
// The material and the world of a channel run as options: the grains'
// elastic constants, density, restitution (and while pouring), friction,
// rolling friction, rolling damping (and while pouring), cohesion, their
// sizes (one radius, discrete radii by mass, or log-normal), and gravity's
// magnitude and direction. The seed paper's values are the defaults.
//
// A run keeps its world in the meta text of what it writes ("world.<key>
// <value>" lines, every double written so that it reads back exactly), so
// shock restores the world a bed was prepared in, analyze applies the run's
// material to the theory, and a figure can be traced to the material that
// made it. Options given explicitly replace the recorded value, and the
// report says which did.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <graindem/analyze/sensor_record.hpp>
#include <graindem/analyze/shock_analysis.hpp>
#include <graindem/io/checkpoint.hpp>
#include <graindem/material/paper_material.hpp>
#include <graindem/material/time_step.hpp>
#include <graindem/prepare/size_distribution.hpp>

#include "../common/command_line.hpp"

namespace channel_example {

namespace gd = graindem;

// The shortest text that reads back as the same double ("nan" for NaN):
// meta lines and summary tables rebuilt from text equal what was computed.
inline std::string exact(double v) {
  if (std::isnan(v)) return "nan";
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

// A size distribution chosen at run time; satisfies graindem::size_distribution.
class any_sizes {
 public:
  template <gd::size_distribution D>
  explicit any_sizes(D d) : d_(std::move(d)) {}
  double sample(gd::random_stream& rng) const {
    return std::visit([&](const auto& d) { return d.sample(rng); }, d_);
  }
  double max_radius() const {
    return std::visit([](const auto& d) { return d.max_radius(); }, d_);
  }
  double mean_volume() const {
    return std::visit([](const auto& d) { return d.mean_volume(); }, d_);
  }

 private:
  std::variant<gd::monodisperse, gd::discrete_sizes, gd::lognormal_sizes> d_;
};

struct world {
  // grains
  std::string sizes = "mono";   // mono | discrete | lognormal
  double radius = gd::paper::radius;       // [m] mono
  std::vector<double> radii, mass_fractions;  // discrete: radii [m], fractions by mass
  std::vector<double> lognormal;              // median [m], sigma (of ln r), min [m], max [m]
  double density = gd::paper::density;
  double youngs_modulus = gd::paper::youngs_modulus, poisson_ratio = gd::paper::poisson_ratio;
  // the interactions (the paper's table; pouring: e = 0, no rolling damping)
  double restitution = 0.5, friction = 1.0, rolling_friction = 0.8, rolling_damping = 2.0, cohesion = 1000.0;
  double pour_restitution = 0.0, pour_rolling_damping = 0.0;
  // gravity along a direction (the paper's: lunar, -z)
  double gravity = gd::paper::lunar_gravity;
  std::array<double, 3> gravity_direction{0.0, 0.0, -1.0};

  any_sizes size_distribution() const {
    if (sizes == "discrete") return any_sizes(gd::discrete_sizes(radii, mass_fractions, gd::fraction_basis::mass));
    if (sizes == "lognormal") {
      if (lognormal.size() != 4)
        throw gd::configuration_error(gd::message("--lognormal takes MEDIAN,SIGMA,MIN,MAX (", lognormal.size(),
                                                          " values given)"));
      return any_sizes(gd::lognormal_sizes(lognormal[0], lognormal[1], lognormal[2], lognormal[3]));
    }
    return any_sizes(gd::monodisperse(radius));
  }
  double largest_radius() const { return size_distribution().max_radius(); }

  gd::interaction_properties interaction(bool pouring = false) const {
    return {.restitution = pouring ? pour_restitution : restitution,
            .friction = friction,
            .rolling_friction = rolling_friction,
            .rolling_damping = pouring ? pour_rolling_damping : rolling_damping,
            .cohesion_energy_density = cohesion};
  }
  gd::material_table materials(bool pouring = false) const {
    return gd::material_table({{.youngs_modulus = youngs_modulus, .poisson_ratio = poisson_ratio}},
                              interaction(pouring));
  }
  gd::vec3d gravity_vector_direction() const {
    return {gravity_direction[0], gravity_direction[1], gravity_direction[2]};
  }
  // The gravity component along -z, the one that loads the bed (the
  // theory's g and the pouring's fall time).
  double vertical_gravity() const {
    const auto& d = gravity_direction;
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    return n > 0 ? -gravity * d[2] / n : 0.0;
  }

  // The theory's material (analyze/theory.hpp) for a bed of this mean radius.
  gd::analyze::bed_material bed_material(double mean_radius) const {
    return {.youngs_modulus = youngs_modulus,
            .poisson_ratio = poisson_ratio,
            .radius = mean_radius,
            .density = density,
            .restitution = restitution,
            .cohesion_energy_density = cohesion,
            .gravity = vertical_gravity()};
  }

  // The checks a run needs before it starts, with the value named.
  void check() const {
    (void)materials(false);  // the material table checks E, nu, e, mu, mu_r, eta_r, k_c
    (void)materials(true);
    (void)size_distribution();
    if (!(density > 0) || !std::isfinite(density))
      throw gd::configuration_error(gd::message("--density ", density, " kg/m^3 must be positive"));
    if (!(gravity >= 0) || !std::isfinite(gravity))
      throw gd::configuration_error(gd::message("--gravity ", gravity, " m/s^2 must be finite and >= 0"));
    const auto& d = gravity_direction;
    if (!(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 0))
      throw gd::configuration_error(gd::message("--gravity-direction ", d[0], ",", d[1], ",", d[2],
                                                        " has no direction"));
  }

  double smallest_radius() const {
    if (sizes == "discrete" && !radii.empty()) return *std::min_element(radii.begin(), radii.end());
    if (sizes == "lognormal" && lognormal.size() == 4) return lognormal[2];
    return radius;
  }

  // The time-step guard (material/time_step.hpp) for grains of this world
  // meeting at up to twice `expected_speed`, before any particle exists
  // (a pour): the smallest grain sets both limits.
  void check_time_step(double dt, double expected_speed) const {
    const double r = smallest_radius(), m = density * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
    const double rayleigh = gd::rayleigh_time(r, density, youngs_modulus, poisson_ratio);
    const double youngs_effective = youngs_modulus / (2 * (1 - poisson_ratio * poisson_ratio));
    const double hertz = gd::hertz_time(m, r, youngs_effective, 2 * expected_speed);
    const double limit = gd::time_step_guard{}.max_fraction * std::min(rayleigh, hertz);
    if (!(dt <= limit))
      throw gd::configuration_error(gd::message(
          "--dt ", dt, " s exceeds ", gd::time_step_guard{}.max_fraction, " of the Rayleigh time ", rayleigh,
          " s or of the Hertz time ", hertz, " s of the smallest grain (R = ", r, " m, E = ", youngs_modulus,
          " Pa, rho = ", density, " kg/m^3) meeting at ", 2 * expected_speed, " m/s; use --dt <= ", limit, " s"));
  }

  // "world.<key> <value>" lines, each double as the shortest text that
  // reads back equal.
  std::string meta() const {
    std::ostringstream m;
    auto put = [&](const char* k, double v) { m << "world." << k << ' ' << exact(v) << '\n'; };
    auto put_list = [&](const char* k, const std::vector<double>& v) {
      m << "world." << k << ' ';
      for (std::size_t i = 0; i < v.size(); ++i) m << (i ? "," : "") << exact(v[i]);
      m << '\n';
    };
    m << "world.sizes " << sizes << '\n';
    put("radius", radius);
    put_list("radii", radii);
    put_list("mass_fractions", mass_fractions);
    put_list("lognormal", lognormal);
    put("density", density);
    put("youngs_modulus", youngs_modulus);
    put("poisson_ratio", poisson_ratio);
    put("restitution", restitution);
    put("friction", friction);
    put("rolling_friction", rolling_friction);
    put("rolling_damping", rolling_damping);
    put("cohesion", cohesion);
    put("pour_restitution", pour_restitution);
    put("pour_rolling_damping", pour_rolling_damping);
    put("gravity", gravity);
    put_list("gravity_direction", {gravity_direction.begin(), gravity_direction.end()});
    return m.str();
  }

  // The world recorded in meta lines; nullptr when the meta has none (a
  // bed or record written before worlds were recorded).
  static std::unique_ptr<world> from_meta(const std::map<std::string, std::string>& meta) {
    if (!meta.count("world.sizes")) return nullptr;
    auto w = std::make_unique<world>();
    auto num = [&](const char* k, double& v) {
      const auto it = meta.find(std::string("world.") + k);
      if (it != meta.end()) v = number_of(it->second, k);
    };
    auto list = [&](const char* k, std::vector<double>& v) {
      const auto it = meta.find(std::string("world.") + k);
      if (it == meta.end()) return;
      v.clear();
      std::stringstream s(it->second);
      for (std::string item; std::getline(s, item, ',');)
        if (!item.empty()) v.push_back(number_of(item, k));
    };
    w->sizes = meta.at("world.sizes");
    num("radius", w->radius);
    list("radii", w->radii);
    list("mass_fractions", w->mass_fractions);
    list("lognormal", w->lognormal);
    num("density", w->density);
    num("youngs_modulus", w->youngs_modulus);
    num("poisson_ratio", w->poisson_ratio);
    num("restitution", w->restitution);
    num("friction", w->friction);
    num("rolling_friction", w->rolling_friction);
    num("rolling_damping", w->rolling_damping);
    num("cohesion", w->cohesion);
    num("pour_restitution", w->pour_restitution);
    num("pour_rolling_damping", w->pour_rolling_damping);
    num("gravity", w->gravity);
    std::vector<double> dir;
    list("gravity_direction", dir);
    if (dir.size() == 3) w->gravity_direction = {dir[0], dir[1], dir[2]};
    return w;
  }

  // One report line.
  std::string describe() const {
    std::ostringstream s;
    s << "grains ";
    if (sizes == "discrete") {
      s << "discrete radii";
      for (std::size_t k = 0; k < radii.size(); ++k)
        s << (k ? ", " : " ") << radii[k] * 1e3 << " mm (" << (k < mass_fractions.size() ? mass_fractions[k] : 0)
          << " by mass)";
    } else if (sizes == "lognormal" && lognormal.size() == 4) {
      s << "log-normal radius, median " << lognormal[0] * 1e3 << " mm, sigma " << lognormal[1] << ", in ["
        << lognormal[2] * 1e3 << ", " << lognormal[3] * 1e3 << "] mm";
    } else {
      s << "R = " << radius * 1e3 << " mm";
    }
    s << ", rho = " << density << " kg/m^3, E = " << youngs_modulus << " Pa, nu = " << poisson_ratio
      << ", e = " << restitution << ", mu = " << friction << ", mu_r = " << rolling_friction
      << ", eta_r = " << rolling_damping << ", k_c = " << cohesion << " J/m^3; gravity " << gravity << " m/s^2 along ("
      << gravity_direction[0] << ", " << gravity_direction[1] << ", " << gravity_direction[2] << ")";
    return s.str();
  }


 private:
  static double number_of(const std::string& t, const char* key) {
    double v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v))
      throw gd::configuration_error(gd::message("the recorded world.", key, " '", t, "' is not a number"));
    return v;
  }
};

// "a, b and c"
inline std::string joined(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i) s += (i == 0 ? "" : i + 1 == words.size() ? " and " : ", ") + words[i];
  return s;
}

// The world of a run: the one `meta` records (the paper's when it records
// none) with `overrides` (world_inputs::overrides) over it; `source` says
// which, naming `what` (the bed, the record) and the options given.
inline world resolved_world(const std::map<std::string, std::string>& meta,
                            const std::map<std::string, std::string>& overrides, const std::string& what,
                            std::string* source = nullptr) {
  const bool recorded = meta.count("world.sizes") != 0;
  std::map<std::string, std::string> m = recorded ? meta : gd::analyze::parse_meta(world{}.meta());
  std::vector<std::string> given;
  for (const auto& [k, v] : overrides) {
    m[k] = v;
    std::string flag = "--" + k.substr(6);
    std::replace(flag.begin(), flag.end(), '_', '-');
    given.push_back(flag);
  }
  const std::unique_ptr<world> w = world::from_meta(m);
  w->check();
  if (source) {
    *source = recorded ? "from " + what : what + " records none: the paper's";
    if (!given.empty()) *source += ", with " + joined(given) + " as given";
  }
  return *w;
}

// The world's options on a program's command line. `prepare` shows the
// paper's values as their defaults; shock and analyze (`from_record`) leave
// each one out of --write-config unless given. Over a recorded world (a bed's,
// a run's) only the options given apply, and apply() names them.
enum class world_use {
  preparation,  // every option, the paper's values as defaults (prepare)
  // a run over a recorded world (shock, sweep, analyze): no grain sizes or
  // density (the bed's particles carry theirs), nothing of the pouring
  recorded_bed,
};

struct world_inputs {
  world w;
  bool from_record = false;
  bool grains = true;   // the grains' sizes and density
  bool pouring = true;  // e and eta_r while pouring
  explicit world_inputs(world_use use = world_use::preparation)
      : from_record(use == world_use::recorded_bed), grains(!from_record), pouring(!from_record) {}
  std::vector<std::pair<std::string, CLI::Option*>> options;

  void add(graindem_programs::command_line& cli) {
    using graindem_programs::command_line;
    const std::string g = "Material and world";
    auto num = [&](const char* flag, double& v, const std::string& what, const char* unit, const CLI::Validator& c) {
      CLI::Option* o = cli.number(flag, v, what, unit)->check(c)->group(g);
      if (from_record) command_line::without_default(o);
      options.emplace_back(flag, o);
    };
    if (grains) {
      CLI::Option* s = cli.choice("--sizes", w.sizes, {"mono", "discrete", "lognormal"},
                                  "grain sizes: one radius (--radius), discrete radii by mass (--radii, "
                                  "--mass-fractions), or log-normal (--lognormal)")
                           ->group(g);
      options.emplace_back("--sizes", s);
      num("--radius", w.radius, "grain radius (--sizes mono)", "m", cli.positive);
      options.emplace_back("--radii", cli.list("--radii", w.radii, "radii of --sizes discrete", "R1,R2,...")->group(g));
      options.emplace_back("--mass-fractions", cli.list("--mass-fractions", w.mass_fractions,
                                                        "their fractions by mass (normalised)", "F1,F2,...")
                                                   ->group(g));
      options.emplace_back("--lognormal", cli.list("--lognormal", w.lognormal,
                                                   "--sizes lognormal: median radius [m], sigma of ln r, smallest "
                                                   "and largest radius [m]",
                                                   "MEDIAN,SIGMA,MIN,MAX", 4)
                                              ->group(g));
      num("--density", w.density, "grain density", "kg/m^3", cli.positive);
    }
    num("--youngs-modulus", w.youngs_modulus, "Young's modulus E", "Pa", cli.positive);
    num("--poisson-ratio", w.poisson_ratio, "Poisson's ratio nu", "", CLI::Range(0.0, 0.5));
    num("--restitution", w.restitution, "coefficient of restitution e", "", CLI::Range(0.0, 1.0));
    if (pouring)
      num("--pour-restitution", w.pour_restitution, "e while pouring (0, the paper's text; its authors' script has "
                                                    "0.06)", "", CLI::Range(0.0, 1.0));
    num("--friction", w.friction, "Coulomb sliding friction mu", "", cli.non_negative);
    num("--rolling-friction", w.rolling_friction, "rolling friction mu_r (EPSD)", "", cli.non_negative);
    num("--rolling-damping", w.rolling_damping, "rolling viscous damping eta_r", "", cli.non_negative);
    if (pouring)
      num("--pour-rolling-damping", w.pour_rolling_damping, "eta_r while pouring (the paper: 0)", "", cli.non_negative);
    num("--cohesion", w.cohesion, "cohesion energy density k_c (SJKR)", "J/m^3", cli.non_negative);
    num("--gravity", w.gravity, "gravity's magnitude (the Moon's 1.625; Earth 9.81)", "m/s^2", cli.non_negative);
    CLI::Option* dir = cli.list("--gravity-direction", gravity_direction_list, "gravity's direction (default 0,0,-1)",
                                "X,Y,Z", 3)
                           ->group(g);
    options.emplace_back("--gravity-direction", dir);
  }

  // The world to run: the recorded one (or the paper's, when nothing is
  // recorded), with the options given over it; `changed` names them.
  world apply(const world* recorded, std::vector<std::string>* changed = nullptr) {
    if (changed)
      for (const auto& [flag, o] : options)
        if (graindem_programs::command_line::given(o)) changed->push_back(flag);
    return resolved_world(recorded ? gd::analyze::parse_meta(recorded->meta()) : std::map<std::string, std::string>{},
                          overrides(), "");
  }

  // The options given, as the meta lines they replace ("world.<key>" ->
  // value): plain data a run keeps in its options and applies over the
  // world its bed records (resolved_world).
  std::map<std::string, std::string> overrides() {
    if (gravity_direction_list.size() == 3)
      w.gravity_direction = {gravity_direction_list[0], gravity_direction_list[1], gravity_direction_list[2]};
    const auto all = gd::analyze::parse_meta(w.meta());
    std::map<std::string, std::string> out;
    for (const auto& [flag, o] : options) {
      if (!graindem_programs::command_line::given(o)) continue;
      std::string key = "world." + flag.substr(2);
      std::replace(key.begin(), key.end(), '-', '_');
      out[key] = all.at(key);
    }
    return out;
  }

  std::vector<double> gravity_direction_list;  // --gravity-direction as given
};


}  // namespace channel_example
