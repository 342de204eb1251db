#pragma once
// A contact law: four slots composed at compile time, applied in LIGGGHTS'
// order (normal, cohesion, tangential, rolling; cohesion comes before friction
// so that `tangential_reduce` can lower the friction limit), plus the policy
// for how long a pair's history lives.
//
//   using law = contact_law<hertz, tangential_history<coulomb::total_force>, sjkr, epsd>;
//   law l{{.p = {.limit_force = false}}, {}, {.p = {.tangential_reduce = false}}, {}};
//
// Each slot's history occupies its own consecutive range of the pair's
// history record, in slot order (normal, tangential, cohesion, rolling).
#include <cstddef>

#include <graindem/core/lanes.hpp>
#include <graindem/contact/hertz.hpp>
#include <graindem/contact/rolling_epsd.hpp>
#include <graindem/contact/sjkr.hpp>
#include <graindem/contact/slot.hpp>
#include <graindem/contact/tangential_history.hpp>

namespace graindem {

// History lifetime policies.
// keep_until_rebuild: LIGGGHTS with contact_distance_factor 1. A pair's history
//   survives separation and is reused on re-contact, until the next neighbour
//   rebuild keeps it only for pairs that touched since the previous rebuild and
//   overlap at the rebuild.
// reset_on_separation: history is cleared on the first step a pair is apart.
struct keep_until_rebuild {};
struct reset_on_separation {};

template <class L>
concept history_lifetime = std::same_as<L, keep_until_rebuild> || std::same_as<L, reset_on_separation>;

template <class Normal, class Tangential = none, class Cohesion = none, class Rolling = none,
          class Lifetime = keep_until_rebuild>
struct contact_law {
  static_assert(contact_slot<Normal> && contact_slot<Tangential> && contact_slot<Cohesion> &&
                    contact_slot<Rolling>,
                "[graindem] contact_law: every slot needs a slot_kind, a history_size and "
                "apply(contact&, const pair_coefficients&, history*) (see contact/slot.hpp)");
  static_assert(slot_of_kind<Normal, slot_kind::normal>,
                "[graindem] contact_law: the first slot must be a normal model "
                "(graindem::hertz or graindem::none)");
  static_assert(slot_of_kind<Tangential, slot_kind::tangential>,
                "[graindem] contact_law: the second slot must be a tangential model "
                "(graindem::tangential_history<...> or graindem::none)");
  static_assert(slot_of_kind<Cohesion, slot_kind::cohesion>,
                "[graindem] contact_law: the third slot must be a cohesion model "
                "(graindem::sjkr or graindem::none)");
  static_assert(slot_of_kind<Rolling, slot_kind::rolling>,
                "[graindem] contact_law: the fourth slot must be a rolling model "
                "(graindem::epsd, epsd2, epsd3 or graindem::none)");
  static_assert(history_lifetime<Lifetime>,
                "[graindem] contact_law: the fifth parameter must be keep_until_rebuild "
                "or reset_on_separation");

  using normal_type = Normal;
  using tangential_type = Tangential;
  using cohesion_type = Cohesion;
  using rolling_type = Rolling;
  using lifetime = Lifetime;

  static constexpr std::size_t normal_offset = 0;
  static constexpr std::size_t tangential_offset = normal_offset + Normal::history_size;
  static constexpr std::size_t cohesion_offset = tangential_offset + Tangential::history_size;
  static constexpr std::size_t rolling_offset = cohesion_offset + Cohesion::history_size;
  static constexpr std::size_t history_size = rolling_offset + Rolling::history_size;

  Normal normal{};
  Tangential tangential{};
  Cohesion cohesion{};
  Rolling rolling{};

  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const pair_coefficients<T>& k, T* history) const {
    normal.apply(c, k, history + normal_offset);
    cohesion.apply(c, k, history + cohesion_offset);
    tangential.apply(c, k, history + tangential_offset);
    rolling.apply(c, k, history + rolling_offset);
  }
};

template <class L>
concept contact_law_type = requires {
  typename L::lifetime;
  { L::history_size } -> std::convertible_to<std::size_t>;
} && requires(const L l, contact<double, particle_pair>& c, const pair_coefficients<double>& k,
              double* h) { l.apply(c, k, h); };

// The stack of the seed paper, with LIGGGHTS' Coulomb limit or the corrected one.
template <class Limit = coulomb::spring_only>
using paper_law = contact_law<hertz, tangential_history<Limit>, sjkr, epsd>;

}  // namespace graindem
