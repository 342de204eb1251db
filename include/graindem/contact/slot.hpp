#pragma once
// What a contact slot is. A slot is a small aggregate with a `params` member
// (set with designated initialisers), a compile-time history size, a kind
// saying which position of contact_law it fills, and
//   template <class T, class K> void apply(contact<T, K>&, const pair_coefficients<T>&, T* history) const;
// which adds its force and torque contributions. `none` fills any position.
#include <concepts>
#include <cstddef>

#include <graindem/core/lanes.hpp>
#include <graindem/contact/contact.hpp>
#include <graindem/material/material_table.hpp>

namespace graindem {

namespace slot_kind {
struct normal {};
struct tangential {};
struct cohesion {};
struct rolling {};
struct any {};  // `none`
}  // namespace slot_kind

template <class S>
concept contact_slot = requires(const S s, contact<double, particle_pair>& cp,
                                contact<double, particle_wall>& cw,
                                const pair_coefficients<double>& k, double* h) {
  typename S::slot_kind;
  { S::history_size } -> std::convertible_to<std::size_t>;
  s.apply(cp, k, h);
  s.apply(cw, k, h);
};

template <class S, class Kind>
concept slot_of_kind = contact_slot<S> && (std::same_as<typename S::slot_kind, Kind> ||
                                           std::same_as<typename S::slot_kind, slot_kind::any>);

// The empty slot: contributes nothing, keeps no history.
struct none {
  using slot_kind = graindem::slot_kind::any;
  static constexpr std::size_t history_size = 0;
  struct params {};
  params p{};
  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>&, const pair_coefficients<T>&, T*) const {}
};

}  // namespace graindem
