#pragma once
// A slot chosen at run time among compiled ones: chosen_slot<A, B, C> holds
// one of them (a std::variant) and passes every call to it, so a program can
// read a model name and still run compiled slot code. The alternatives fill
// one position and share one coefficient layout (LAMMPS' normal models, for
// instance, all keep stiffness, damping and surface energy); the coefficients
// carry the choice too, so a checkpoint written with one alternative is not
// loaded into another. The history is the largest alternative's.
//
// The price is a dispatch per contact (per SIMD batch in the vectorised
// loop); a program choosing a whole law at run time instead (std::visit over
// contact_law types, as continue_dump does for the LIGGGHTS models) pays
// nothing per contact but compiles every composition.
#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <variant>

#include <graindem/contact/slot.hpp>

namespace graindem {

namespace detail {
template <class First, class... Rest>
struct first_of {
  using type = First;
};
template <class S, class T>
constexpr auto acts_of(const S& s, const auto& c, const auto& k, const T* h) {
  using mask = decltype(c.deltan > T(0.0));
  if constexpr (beyond_contact_of<S>()) return mask(s.acts(c, k, h));
  else return mask(true);  // the loop has found it touching
}
}  // namespace detail

template <class... S>
struct chosen_slot {
  static_assert(sizeof...(S) > 0, "[graindem] chosen_slot<S...>: needs at least one slot");
  static_assert((contact_slot<S> && ...),
                "[graindem] chosen_slot<S...>: every alternative must be a contact slot (see contact/slot.hpp)");
  using first = typename detail::first_of<S...>::type;
  static_assert((std::is_same_v<typename S::slot_kind, typename first::slot_kind> && ...),
                "[graindem] chosen_slot<S...>: the alternatives must fill the same position (slot_kind)");
  static_assert((std::is_same_v<typename S::template coefficients<double>,
                                typename first::template coefficients<double>> &&
                 ...),
                "[graindem] chosen_slot<S...>: the alternatives must share one coefficients<T> type");

  using slot_kind = typename first::slot_kind;
  // (named by position, so that the law's checkpoint fields stay distinct)
  static constexpr const char* name = std::is_same_v<slot_kind, graindem::slot_kind::normal>       ? "chosen_normal"
                                      : std::is_same_v<slot_kind, graindem::slot_kind::tangential> ? "chosen_tangential"
                                      : std::is_same_v<slot_kind, graindem::slot_kind::cohesion>   ? "chosen_cohesion"
                                                                                                   : "chosen_rolling";
  static constexpr std::size_t history_size = std::max({S::history_size...});
  static constexpr contact_fields needs = (detail::needs_of<S>() | ...);
  // what any alternative sets; a program choosing them checks the rest
  static constexpr contact_fields provides = (detail::provides_of<S>() | ...);
  static constexpr bool beyond_contact = (detail::beyond_contact_of<S>() || ...);

  std::variant<S...> choice{};

  template <class T>
  struct coefficients {
    T choice;  // the alternative's index
    typename first::template coefficients<T> of;
  };
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    f("choice", c.choice...);
    first::each_coefficient(f, c.of...);
  }
  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    return {double(choice.index()), std::visit([&](const auto& s) { return s.derive(m, ti, tj); }, choice)};
  }

  double reach(const coefficients<double>& k, double reff) const {
    return std::visit(
        [&](const auto& s) {
          if constexpr (detail::beyond_contact_of<std::decay_t<decltype(s)>>()) return s.reach(k.of, reff);
          else return 0.0;
        },
        choice);
  }
  template <class T, class K>
  GRAINDEM_INLINE auto acts(const contact<T, K>& c, const coefficients<T>& k, const T* h) const {
    return std::visit([&](const auto& s) { return detail::acts_of(s, c, k.of, h); }, choice);
  }
  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T* h) const {
    std::visit([&](const auto& s) { s.apply(c, k.of, h); }, choice);
  }
};

}  // namespace graindem
