#pragma once
// The contact model of a channel run, chosen on the command line among the
// compiled ones: the seed paper's stack (with LIGGGHTS' Coulomb limit or the
// corrected one, twisting resisted between grains or not), or LAMMPS'
// `pair_style granular` models given in LAMMPS' own words (--pair-granular,
// and --wall-granular for the walls, converted as LAMMPS' fix wall/gran
// converts them; without it the walls are of the grains' own material and
// models, as a pair with a grain of infinite mass and radius would be). A bed
// records the choice in its meta and shock goes on with it unless told
// otherwise. (fix wall/gran's conversions are LAMMPS', quirks included: its
// JKR pull-off takes R where R^2 belongs, so in SI units a 1.25 mm grain's
// reaches 15 um, past where JKR's contact exists; docs/lammps_granular.md Q7.)
//
// Each composition is compiled once and the program runs the one chosen, so
// the paper's stack runs the same code it runs alone (no dispatch per contact).
#include <map>
#include <string>

#include <graindem/contact/lammps/model_string.hpp>
#include <graindem/core/error.hpp>
#include <graindem/prepare/channel.hpp>

#include "coulomb_choice.hpp"
#include "world_options.hpp"

namespace channel_example {

struct contact_choice {
  std::string coulomb = "liggghts";  // the paper's stack: its Coulomb limit (coulomb_choice.hpp)
  bool torsion_torque = false;       // the paper's stack: twisting resisted between grains
  std::string pair_granular;         // LAMMPS' words after `pair_coeff * *` (empty: the paper's stack)
  std::string wall_granular;         // LAMMPS' words after `fix ID group wall/gran granular`

  bool lammps() const { return !pair_granular.empty(); }

  void check() const {
    if (!wall_granular.empty() && !lammps())
      throw graindem::configuration_error("--wall-granular needs --pair-granular (the grains' own LAMMPS models)");
    if (lammps() && torsion_torque)
      throw graindem::configuration_error(
          "--torsion-torque is the paper's stack's (LIGGGHTS torsionTorque); LAMMPS' models twist as --pair-granular "
          "says (twisting marshall|sds)");
    if (lammps()) {
      std::vector<std::string> rest;
      (void)graindem::lammps::parse_granular(pair_granular, false, &rest);
      if (!rest.empty())
        throw graindem::configuration_error("--pair-granular: '" + rest.front() +
                                            "' is a wall style; the channel's walls are its own");
      (void)graindem::lammps::parse_granular(wall_words(), wall_conversions(), &rest);
      if (!rest.empty())
        throw graindem::configuration_error("--wall-granular: '" + rest.front() +
                                            "' is a wall style; the channel's floor and end walls are fixed");
    } else {
      check_coulomb(coulomb);
    }
  }
  const std::string& wall_words() const { return wall_granular.empty() ? pair_granular : wall_granular; }
  // fix wall/gran's conversions apply to walls given their own words
  bool wall_conversions() const { return !wall_granular.empty(); }

  // A report's lines (its own "Coulomb limit:" line for the paper's stack),
  // each after `indent`.
  std::string report_lines(const std::string& indent) const {
    if (!lammps())
      return indent + "contact model: " + text() + "\n" + indent + "Coulomb limit: " + coulomb_text(coulomb) + "\n";
    return indent + "contact model: " + text() + "\n";
  }
  // The model in a line.
  std::string text() const {
    if (!lammps()) return "the seed paper's stack (LIGGGHTS' hertz, tangential history, sjkr, epsd)";
    return "LAMMPS pair_style granular: pair_coeff * * " + pair_granular + "; walls: " +
           (wall_conversions() ? "fix wall/gran granular " + wall_granular
                               : std::string("the grains' material and models"));
  }
  // The meta lines a bed or run records.
  std::string meta() const {
    std::string m = "coulomb " + coulomb + "\n";
    if (lammps()) m += "pair_granular " + pair_granular + "\n";
    if (wall_conversions()) m += "wall_granular " + wall_granular + "\n";
    return m;
  }
  // The choice a bed recorded (a bed without LAMMPS words: the paper's stack).
  void take_meta(const std::map<std::string, std::string>& meta, bool coulomb_given, bool lammps_given) {
    if (!coulomb_given)
      if (const auto it = meta.find("coulomb"); it != meta.end()) coulomb = it->second;
    if (!lammps_given) {
      if (const auto it = meta.find("pair_granular"); it != meta.end()) pair_granular = it->second;
      if (const auto it = meta.find("wall_granular"); it != meta.end()) wall_granular = it->second;
    }
  }
};

// f(laws, materials) with the chosen composition: laws a
// graindem::channel::laws_of<Law>, materials(world, pouring) the material
// table it runs with (the world's for the paper's stack; for LAMMPS' models
// the E, nu, mu and mu_roll their words give, grains type 1, walls type 2).
// The world still gives the grains' size and density, gravity, and the
// theory's material.
template <class F>
decltype(auto) with_laws(const contact_choice& c, F&& f) {
  c.check();
  if (c.lammps()) {
    const auto pair = graindem::lammps::parse_granular(c.pair_granular);
    const auto wall = graindem::lammps::parse_granular(c.wall_words(), c.wall_conversions());
    return f(graindem::channel::lammps_laws(pair, wall),
             [pair, wall](const world&, bool) { return graindem::lammps::granular_materials(pair, 1, &wall); });
  }
  return with_coulomb(c.coulomb, [&](auto limit) {
    return f(graindem::channel::laws_for<decltype(limit)>(c.torsion_torque),
             [](const world& w, bool pouring) { return w.materials(pouring); });
  });
}

}  // namespace channel_example
