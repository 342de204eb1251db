#pragma once
// Per-type material properties and their per-pair mixing, as LIGGGHTS defines
// them (fix property/global youngsModulus, poissonsRatio peratomtype;
// coefficientRestitution, coefficientFriction, coefficientRollingFriction,
// coefficientRollingViscousDamping, cohesionEnergyDensity peratomtypepair).
// Walls carry a material type too, so a wall is mixed with a particle exactly
// as a particle is mixed with another.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <graindem/core/error.hpp>

namespace graindem {

// Properties of one material type.
struct type_properties {
  double youngs_modulus = 0;  // Y [Pa]
  double poisson_ratio = 0;   // nu, in [0, 0.5]
};

// Properties of the interaction of two types.
struct interaction_properties {
  double restitution = 0.5;              // e, in [0, 1]; 0 is the limit beta = -1
  double friction = 0.0;                 // mu_s, Coulomb sliding friction
  double rolling_friction = 0.0;         // mu_r
  double rolling_damping = 0.0;          // eta_r, fraction of critical rolling damping
  double cohesion_energy_density = 0.0;  // k_c [J/m^3]
};

// The properties of one pair of types mixed by LIGGGHTS' formulas, once per
// table change. Contact slots derive their own coefficients from them
// (contact/slot.hpp); the time-step estimate and the theory read them too.
struct mixed_properties {
  double youngs_effective;   // Y* = [(1-nu_i^2)/Y_i + (1-nu_j^2)/Y_j]^-1
  double shear_effective;    // G* = [2(2-nu_i)(1+nu_i)/Y_i + 2(2-nu_j)(1+nu_j)/Y_j]^-1
  double beta;               // ln e / sqrt(ln^2 e + pi^2), <= 0
  double friction;
  double rolling_friction;
  double rolling_damping;
  double cohesion_energy_density;
};

namespace detail {
inline void check_type(const type_properties& t, int type) {
  if (!(t.youngs_modulus > 0) || !std::isfinite(t.youngs_modulus))
    throw configuration_error(message("material type ", type, ": Young's modulus ",
                                      t.youngs_modulus, " Pa must be positive and finite"));
  if (!(t.poisson_ratio >= 0 && t.poisson_ratio <= 0.5))
    throw configuration_error(message("material type ", type, ": Poisson ratio ",
                                      t.poisson_ratio, " is outside [0, 0.5]"));
}
inline void check_interaction(const interaction_properties& p, int ti, int tj) {
  if (!(p.restitution >= 0 && p.restitution <= 1))
    throw configuration_error(message("interaction of types ", ti, " and ", tj,
                                      ": coefficient of restitution ", p.restitution,
                                      " is outside [0, 1]"));
  auto non_negative = [&](double v, const char* what) {
    if (!(v >= 0) || !std::isfinite(v))
      throw configuration_error(message("interaction of types ", ti, " and ", tj, ": ", what, " ",
                                        v, " must be non-negative and finite"));
  };
  non_negative(p.friction, "friction coefficient");
  non_negative(p.rolling_friction, "rolling friction coefficient");
  non_negative(p.rolling_damping, "rolling viscous damping");
  non_negative(p.cohesion_energy_density, "cohesion energy density");
}
}  // namespace detail

class material_table {
 public:
  material_table() = default;

  // Every pair of the given types interacts with the same properties.
  material_table(std::vector<type_properties> types, const interaction_properties& all_pairs)
      : types_(std::move(types)) {
    if (types_.empty())
      throw configuration_error(message("a material table needs at least one type"));
    for (std::size_t t = 0; t < types_.size(); ++t) detail::check_type(types_[t], int(t) + 1);
    interactions_.assign(types_.size() * types_.size(), all_pairs);
    detail::check_interaction(all_pairs, 1, 1);
    mix();
  }

  // Sets the interaction of types ti and tj (both orders).
  void set_interaction(int ti, int tj, const interaction_properties& p) {
    check_range(ti);
    check_range(tj);
    detail::check_interaction(p, ti, tj);
    interactions_[slot(ti, tj)] = p;
    interactions_[slot(tj, ti)] = p;
    mix();
  }

  int type_count() const { return static_cast<int>(types_.size()); }
  const type_properties& type(int t) const {
    check_range(t);
    return types_[std::size_t(t - 1)];
  }
  const interaction_properties& interaction(int ti, int tj) const {
    check_range(ti);
    check_range(tj);
    return interactions_[slot(ti, tj)];
  }
  // The mixed properties of types ti and tj (checked).
  const mixed_properties& mixed(int ti, int tj) const {
    check_range(ti);
    check_range(tj);
    return mixed_[slot(ti, tj)];
  }

  void check_range(int t) const {
    if (t < 1 || t > type_count())
      throw configuration_error(message("material type ", t, " is not defined (the table has ",
                                                type_count(), " type", type_count() == 1 ? "" : "s", ")"));
  }

 private:
  std::size_t slot(int ti, int tj) const { return std::size_t(ti - 1) * types_.size() + std::size_t(tj - 1); }

  // The formulas and their evaluation order are those of LIGGGHTS 3.8.0
  // (global_properties.cpp), so mixed values agree bit for bit.
  void mix() {
    const double pi = 3.14159265358979323846;
    const std::size_t n = types_.size();
    mixed_.resize(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const double Yi = types_[i].youngs_modulus, Yj = types_[j].youngs_modulus;
        const double vi = types_[i].poisson_ratio, vj = types_[j].poisson_ratio;
        const interaction_properties& p = interactions_[i * n + j];
        const double log_e = std::log(p.restitution);
        mixed_properties& c = mixed_[i * n + j];
        c.youngs_effective = 1. / ((1. - std::pow(vi, 2.)) / Yi + (1. - std::pow(vj, 2.)) / Yj);
        c.shear_effective = 1. / (2. * (2. - vi) * (1. + vi) / Yi + 2. * (2. - vj) * (1. + vj) / Yj);
        // e = 0 (the paper's pouring) is the limit of ln e / sqrt(ln^2 e + pi^2)
        c.beta = p.restitution == 0 ? -1.0 : log_e / std::sqrt(std::pow(log_e, 2.) + std::pow(pi, 2.));
        c.friction = p.friction;
        c.rolling_friction = p.rolling_friction;
        c.rolling_damping = p.rolling_damping;
        c.cohesion_energy_density = p.cohesion_energy_density;
      }
  }

  std::vector<type_properties> types_;
  std::vector<interaction_properties> interactions_;
  std::vector<mixed_properties> mixed_;
};

}  // namespace graindem
