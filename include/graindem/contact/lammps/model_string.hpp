#pragma once
// LAMMPS' granular model strings read at run time: the keywords of
// `pair_coeff * * ...` (pair_style granular) or of `fix ID group wall/gran
// granular ...` up to the wall style, e.g.
//
//   hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.5 rolling sds 500 200 0.3 twisting marshall
//
// become a granular_law: every model of the menu compiled once, chosen per
// slot at run time (chosen_slot), plus the material facts the string holds
// (E and nu of the material models, mu, mu_roll), which graindem keeps in its
// material table. Keywords, defaults and their order follow LAMMPS 20220106
// (docs/lammps_granular.md §1.2, §5.1): a normal and a tangential model are
// required, damping defaults to viscoelastic, rolling and twisting to none,
// and a repeated keyword's last value wins. Refused with a message naming the
// word: an unknown keyword or model, a missing or non-numeric value, NULL k_t
// outside the mindlin models or without a material normal model,
// limit_damping with dmt or jkr (as LAMMPS), and twisting marshall after
// linear_nohistory (its twisting stiffness would be 0: LAMMPS divides by it).
// `cutoff X` is read and has no effect: LAMMPS uses it only for its neighbour
// list, and graindem lists pairs as far as the law reaches.
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <graindem/contact/chosen_slot.hpp>
#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/lammps/normal.hpp>
#include <graindem/contact/lammps/rolling.hpp>
#include <graindem/contact/lammps/tangential.hpp>
#include <graindem/core/error.hpp>
#include <graindem/material/material_table.hpp>

namespace graindem::lammps {

// Every normal model with every damping model (20 alternatives).
using any_normal = chosen_slot<
    normal<normal_model::hooke, damping_model::velocity>, normal<normal_model::hooke, damping_model::mass_velocity>,
    normal<normal_model::hooke, damping_model::viscoelastic>, normal<normal_model::hooke, damping_model::tsuji>,
    normal<normal_model::hertz, damping_model::velocity>, normal<normal_model::hertz, damping_model::mass_velocity>,
    normal<normal_model::hertz, damping_model::viscoelastic>, normal<normal_model::hertz, damping_model::tsuji>,
    normal<normal_model::hertz_material, damping_model::velocity>,
    normal<normal_model::hertz_material, damping_model::mass_velocity>,
    normal<normal_model::hertz_material, damping_model::viscoelastic>,
    normal<normal_model::hertz_material, damping_model::tsuji>, normal<normal_model::dmt, damping_model::velocity>,
    normal<normal_model::dmt, damping_model::mass_velocity>, normal<normal_model::dmt, damping_model::viscoelastic>,
    normal<normal_model::dmt, damping_model::tsuji>, normal<normal_model::jkr, damping_model::velocity>,
    normal<normal_model::jkr, damping_model::mass_velocity>, normal<normal_model::jkr, damping_model::viscoelastic>,
    normal<normal_model::jkr, damping_model::tsuji>>;
using any_tangential =
    chosen_slot<tangential<tangential_model::linear_nohistory>, tangential<tangential_model::linear_history>,
                tangential<tangential_model::mindlin>, tangential<tangential_model::mindlin_rescale>,
                tangential<tangential_model::mindlin_force>, tangential<tangential_model::mindlin_rescale_force>>;
using any_roll_twist = chosen_slot<
    roll_twist<rolling_model::none, twisting_model::none>, roll_twist<rolling_model::none, twisting_model::marshall>,
    roll_twist<rolling_model::none, twisting_model::sds>, roll_twist<rolling_model::sds, twisting_model::none>,
    roll_twist<rolling_model::sds, twisting_model::marshall>, roll_twist<rolling_model::sds, twisting_model::sds>>;

// LAMMPS' whole granular menu as one law.
using granular_law = contact_law<any_normal, any_tangential, none, any_roll_twist, reset_on_separation>;

// What a model string says.
struct granular_model {
  granular_law law;
  std::optional<double> youngs_modulus, poisson_ratio;  // E and nu (hertz/material, dmt, jkr)
  double friction = 0.0;                                // mu
  double rolling_friction = 0.0;                        // mu_roll (rolling sds)
  std::string normal, damping = "viscoelastic", tangential, rolling = "none", twisting = "none";
  // the models as a model string in LAMMPS' words (for reports)
  std::string describe() const {
    return normal + " damping " + damping + " tangential " + tangential + " rolling " + rolling + " twisting " +
           twisting;
  }
};

namespace detail {
struct words {
  std::vector<std::string> w;
  std::size_t at = 0;
  const char* what;  // "pair_coeff" or "fix wall/gran"
  bool more() const { return at < w.size(); }
  [[noreturn]] void fail(const std::string& why) const {
    throw configuration_error(graindem::message("LAMMPS ", what, " model string: ", why));
  }
  const std::string& next(const std::string& for_what) {
    if (!more()) fail("'" + for_what + "' needs more values: the string ends");
    return w[at++];
  }
  double number(const std::string& for_what) {
    const std::string& s = next(for_what);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) fail("'" + s + "' after '" + for_what + "' is not a number");
    return v;
  }
};

template <class M, class D>
normal<M, D> make_normal(double kn, double damp, double gamma, bool limit, bool wall) {
  normal<M, D> n;
  n.p.stiffness = kn;
  n.p.damping = damp;
  n.p.surface_energy = gamma;
  n.p.limit_damping = limit;
  n.p.wall = wall;
  return n;
}
template <class M>
void choose_normal(any_normal& slot, const std::string& damping, double kn, double damp, double gamma, bool limit,
                   bool wall, words& in) {
  if (damping == "velocity") slot.choice = make_normal<M, damping_model::velocity>(kn, damp, gamma, limit, wall);
  else if (damping == "mass_velocity")
    slot.choice = make_normal<M, damping_model::mass_velocity>(kn, damp, gamma, limit, wall);
  else if (damping == "viscoelastic")
    slot.choice = make_normal<M, damping_model::viscoelastic>(kn, damp, gamma, limit, wall);
  else if (damping == "tsuji") slot.choice = make_normal<M, damping_model::tsuji>(kn, damp, gamma, limit, wall);
  else in.fail("unknown damping model '" + damping + "' (velocity, mass_velocity, viscoelastic or tsuji)");
}
template <class M>
tangential<M> make_tangential(std::optional<double> kt, double x, bool wall) {
  tangential<M> t;
  t.p.stiffness = kt;
  t.p.damping_ratio = x;
  t.p.wall = wall;
  return t;
}
template <class R, class W>
roll_twist<R, W> make_roll_twist(const double (&r)[3], const double (&w)[3]) {
  roll_twist<R, W> s;
  s.p = {.rolling_stiffness = r[0], .rolling_damping = r[1], .twisting_stiffness = w[0], .twisting_damping = w[1],
         .twisting_friction = w[2]};
  return s;
}
template <class R>
void choose_twist(any_roll_twist& slot, const std::string& twist, const double (&r)[3], const double (&w)[3]) {
  if (twist == "none") slot.choice = make_roll_twist<R, twisting_model::none>(r, w);
  else if (twist == "marshall") slot.choice = make_roll_twist<R, twisting_model::marshall>(r, w);
  else slot.choice = make_roll_twist<R, twisting_model::sds>(r, w);
}
}  // namespace detail

// Reads a model string; `wall` for fix wall/gran's (its own conversions,
// docs/lammps_granular.md §5.2). Words after the models (a wall style such
// as `zplane`) end the models, as in LAMMPS; `rest`, if given, receives them.
inline granular_model parse_granular(std::string_view text, bool wall = false,
                                     std::vector<std::string>* rest = nullptr) {
  detail::words in{{}, 0, wall ? "fix wall/gran granular" : "pair_coeff"};
  {
    std::istringstream s{std::string(text)};
    for (std::string w; s >> w;) in.w.push_back(w);
  }
  granular_model m;
  double kn = 0, damp = 0, gamma = 0;
  bool limit = false, normal_seen = false, tangential_seen = false;
  std::optional<double> kt;
  double xgt = 0;
  double roll[3] = {0, 0, 0}, twist[3] = {0, 0, 0};
  while (in.more()) {
    const std::string k = in.w[in.at];
    if (k == "hooke" || k == "hertz") {
      ++in.at;
      m.normal = k;
      kn = in.number(k);
      damp = in.number(k);
      m.youngs_modulus.reset();
      m.poisson_ratio.reset();
      normal_seen = true;
    } else if (k == "hertz/material" || k == "dmt" || k == "jkr") {
      ++in.at;
      m.normal = k;
      m.youngs_modulus = in.number(k);
      damp = in.number(k);
      m.poisson_ratio = in.number(k);
      if (k != "hertz/material") gamma = in.number(k);
      normal_seen = true;
    } else if (k == "damping") {
      ++in.at;
      m.damping = in.next(k);
    } else if (k == "tangential") {
      ++in.at;
      m.tangential = in.next(k);
      tangential_seen = true;
      if (m.tangential == "linear_nohistory") {
        kt.reset();
        xgt = in.number(m.tangential);
        m.friction = in.number(m.tangential);
      } else if (m.tangential == "linear_history" || m.tangential == "mindlin" ||
                 m.tangential == "mindlin_rescale" || m.tangential == "mindlin/force" ||
                 m.tangential == "mindlin_rescale/force") {
        if (in.more() && in.w[in.at] == "NULL") {
          ++in.at;
          if (m.tangential == "linear_history") in.fail("k_t NULL is for the mindlin models only, not linear_history");
          kt.reset();
        } else {
          kt = in.number(m.tangential);
        }
        xgt = in.number(m.tangential);
        m.friction = in.number(m.tangential);
      } else {
        in.fail("unknown tangential model '" + m.tangential +
                "' (linear_nohistory, linear_history, mindlin, mindlin_rescale, mindlin/force or "
                "mindlin_rescale/force)");
      }
    } else if (k == "rolling") {
      ++in.at;
      m.rolling = in.next(k);
      if (m.rolling == "sds") {
        roll[0] = in.number("rolling sds");
        roll[1] = in.number("rolling sds");
        m.rolling_friction = in.number("rolling sds");
      } else if (m.rolling == "none") {
        m.rolling_friction = 0;
      } else {
        in.fail("unknown rolling model '" + m.rolling + "' (none or sds)");
      }
    } else if (k == "twisting") {
      ++in.at;
      m.twisting = in.next(k);
      if (m.twisting == "sds") {
        for (double& v : twist) v = in.number("twisting sds");
      } else if (m.twisting != "none" && m.twisting != "marshall") {
        in.fail("unknown twisting model '" + m.twisting + "' (none, marshall or sds)");
      }
    } else if (k == "limit_damping") {
      ++in.at;
      limit = true;
    } else if (k == "cutoff" && !wall) {
      ++in.at;
      in.number(k);
    } else if (k == "xplane" || k == "yplane" || k == "zplane" || k == "zcylinder" || k == "region") {
      break;
    } else {
      in.fail("unknown keyword '" + k + "' (models: hooke, hertz, hertz/material, dmt, jkr; keywords: damping, "
              "tangential, rolling, twisting, limit_damping" + std::string(wall ? "" : ", cutoff") + ")");
    }
  }
  if (rest) rest->assign(in.w.begin() + std::ptrdiff_t(in.at), in.w.end());
  if (!normal_seen) in.fail("no normal model (hooke, hertz, hertz/material, dmt or jkr)");
  if (!tangential_seen) in.fail("no tangential model (tangential MODEL ...)");
  // (LAMMPS refuses only a NULL after hooke or hertz; before them it reads unset memory)
  if (!kt && m.tangential != "linear_nohistory" && !m.youngs_modulus)
    in.fail("tangential " + m.tangential + " NULL needs a normal model with material properties (hertz/material, "
            "dmt or jkr), not " + m.normal);
  if (limit && (m.normal == "dmt" || m.normal == "jkr"))
    in.fail("limit_damping cannot be used with " + m.normal + " (as in LAMMPS)");
  if (m.twisting == "marshall" && m.tangential == "linear_nohistory")
    in.fail("twisting marshall takes its stiffness from the tangential model, and linear_nohistory has none");

  using namespace normal_model;
  auto& nslot = m.law.normal;
  if (m.normal == "hooke") detail::choose_normal<hooke>(nslot, m.damping, kn, damp, gamma, limit, wall, in);
  else if (m.normal == "hertz") detail::choose_normal<hertz>(nslot, m.damping, kn, damp, gamma, limit, wall, in);
  else if (m.normal == "hertz/material")
    detail::choose_normal<hertz_material>(nslot, m.damping, kn, damp, gamma, limit, wall, in);
  else if (m.normal == "dmt") detail::choose_normal<dmt>(nslot, m.damping, kn, damp, gamma, limit, wall, in);
  else detail::choose_normal<jkr>(nslot, m.damping, kn, damp, gamma, limit, wall, in);

  using namespace tangential_model;
  auto& tslot = m.law.tangential;
  if (m.tangential == "linear_nohistory") tslot.choice = detail::make_tangential<linear_nohistory>(kt, xgt, wall);
  else if (m.tangential == "linear_history") tslot.choice = detail::make_tangential<linear_history>(kt, xgt, wall);
  else if (m.tangential == "mindlin") tslot.choice = detail::make_tangential<mindlin>(kt, xgt, wall);
  else if (m.tangential == "mindlin_rescale") tslot.choice = detail::make_tangential<mindlin_rescale>(kt, xgt, wall);
  else if (m.tangential == "mindlin/force") tslot.choice = detail::make_tangential<mindlin_force>(kt, xgt, wall);
  else tslot.choice = detail::make_tangential<mindlin_rescale_force>(kt, xgt, wall);

  if (m.rolling == "sds") detail::choose_twist<rolling_model::sds>(m.law.rolling, m.twisting, roll, twist);
  else detail::choose_twist<rolling_model::none>(m.law.rolling, m.twisting, roll, twist);
  return m;
}

// The material table a pair's model string implies for `types` particle
// types, all alike (as `pair_coeff * *`), and, with a wall's string, one more
// type for the wall: E and nu of the material models, mu and mu_roll of each
// interaction. hooke and hertz give their stiffness themselves; their types
// get E = `placeholder_youngs` (and nu 0.3), which only graindem's time-step
// check reads (1 Pa: the check then cannot object; it cannot judge a given
// k_n from E anyway).
inline material_table granular_materials(const granular_model& pair, int types,
                                         const granular_model* wall = nullptr, double placeholder_youngs = 1.0) {
  const auto type_of = [&](const granular_model& g) {
    return type_properties{.youngs_modulus = g.youngs_modulus.value_or(placeholder_youngs),
                           .poisson_ratio = g.poisson_ratio.value_or(0.3)};
  };
  std::vector<type_properties> t(std::size_t(types), type_of(pair));
  if (wall) t.push_back(type_of(*wall));
  material_table m(t, {.friction = pair.friction, .rolling_friction = pair.rolling_friction});
  if (wall)
    for (int i = 1; i <= types; ++i)
      m.set_interaction(i, types + 1, {.friction = wall->friction, .rolling_friction = wall->rolling_friction});
  return m;
}

}  // namespace graindem::lammps
