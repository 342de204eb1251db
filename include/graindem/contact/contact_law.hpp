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
#include <algorithm>
#include <array>
#include <cstddef>
#include <utility>

#include <xsimd/xsimd.hpp>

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

namespace detail {
// Makes the compiler instantiate every apply a force loop will call, so an
// error in a slot's body is reported where the law is composed.
template <class S>
struct instantiate_apply {
  using B = xsimd::batch<double>;
  using K = typename S::template coefficients<double>;
  using KB = typename S::template coefficients<B>;
  static constexpr void (S::*pair)(contact<double, particle_pair>&, const K&, double*) const =
      &S::template apply<double, particle_pair>;
  static constexpr void (S::*wall)(contact<double, particle_wall>&, const K&, double*) const =
      &S::template apply<double, particle_wall>;
  static constexpr void (S::*batch_pair)(contact<B, particle_pair>&, const KB&, B*) const =
      &S::template apply<B, particle_pair>;
  static constexpr void (S::*batch_wall)(contact<B, particle_wall>&, const KB&, B*) const =
      &S::template apply<B, particle_wall>;
};

// Refuses a slot that reads a result the normal slot does not set; the
// compiler's "required from" line names both slots and the missing flags.
template <contact_fields Missing, class Slot, class Normal>
constexpr bool normal_sets_what_slot_reads() {
  static_assert(Missing == 0,
                "[graindem] contact_law: the slot `Slot` reads a result of the normal slot `Normal` that it does not "
                "set (Slot::needs against Normal::provides; the missing flags `Missing`: Fn 1, kn 2, kt 4, gamman 8, "
                "gammat 16, contact_radius 32, damping_prefactor 64, see contact/slot.hpp); compose it with a normal slot that sets them");
  return true;
}
template <class Slot, class Normal>
constexpr bool needs_met = normal_sets_what_slot_reads<needs_of<Slot>() & ~provides_of<Normal>(), Slot, Normal>();
// The rolling slot runs after the tangential one and may read what it sets too.
template <contact_fields Missing, class Slot, class Normal, class Tangential>
constexpr bool earlier_slots_set_what_slot_reads() {
  static_assert(Missing == 0,
                "[graindem] contact_law: the rolling slot `Slot` reads a result that neither the normal slot `Normal` "
                "nor the tangential slot `Tangential` sets (Slot::needs against their provides; the missing flags "
                "`Missing`: Fn 1, kn 2, kt 4, gamman 8, gammat 16, contact_radius 32, damping_prefactor 64, see "
                "contact/slot.hpp)");
  return true;
}
template <class Slot, class Normal, class Tangential>
constexpr bool rolling_needs_met =
    earlier_slots_set_what_slot_reads<needs_of<Slot>() & ~(provides_of<Normal>() | provides_of<Tangential>()), Slot,
                                      Normal, Tangential>();
}  // namespace detail

template <class Normal, class Tangential = none, class Cohesion = none, class Rolling = none,
          class Lifetime = keep_until_rebuild>
struct contact_law {
  static_assert(contact_slot<Normal> && contact_slot<Tangential> && contact_slot<Cohesion> &&
                    contact_slot<Rolling>,
                "[graindem] contact_law: every slot needs a slot_kind, a name, a history_size, coefficients<T> with "
                "each_coefficient and derive(const material_table&, int, int), and apply(contact<T, K>&, const "
                "coefficients<T>&, T* history) for T = double and the SIMD batch, pairs and walls (see "
                "contact/slot.hpp)");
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
  static_assert(detail::needs_met<Tangential, Normal> && detail::needs_met<Cohesion, Normal> &&
                detail::rolling_needs_met<Rolling, Normal, Tangential>);
  static_assert(detail::instantiate_apply<Normal>::pair && detail::instantiate_apply<Tangential>::pair &&
                detail::instantiate_apply<Cohesion>::pair && detail::instantiate_apply<Rolling>::pair &&
                detail::instantiate_apply<Normal>::batch_pair && detail::instantiate_apply<Tangential>::batch_pair &&
                detail::instantiate_apply<Cohesion>::batch_pair && detail::instantiate_apply<Rolling>::batch_pair &&
                detail::instantiate_apply<Normal>::batch_wall && detail::instantiate_apply<Tangential>::batch_wall &&
                detail::instantiate_apply<Cohesion>::batch_wall && detail::instantiate_apply<Rolling>::batch_wall &&
                detail::instantiate_apply<Normal>::wall && detail::instantiate_apply<Tangential>::wall &&
                detail::instantiate_apply<Cohesion>::wall && detail::instantiate_apply<Rolling>::wall);

  // A normal slot acting beyond touching (JKR), or a cohesion slot (a liquid
  // bridge): see contact/slot.hpp.
  static constexpr bool normal_reaches = detail::beyond_contact_of<Normal>();
  static constexpr bool cohesion_reaches = detail::beyond_contact_of<Cohesion>();
  static constexpr bool beyond_contact = normal_reaches || cohesion_reaches;
  static_assert((!normal_reaches || reaching_slot<Normal>) && (!cohesion_reaches || reaching_slot<Cohesion>),
                "[graindem] contact_law: a normal slot with beyond_contact = true needs reach(const "
                "coefficients<double>&, double reff) and acts(const contact<T, K>&, const coefficients<T>&, const T* "
                "history) for T = double and the SIMD batch, pairs and walls (see contact/slot.hpp)");
  static_assert(!(normal_reaches && cohesion_reaches),
                "[graindem] contact_law: only one slot may act beyond touching, the normal or the cohesion slot");
  static_assert(!beyond_contact || std::is_same_v<Lifetime, reset_on_separation>,
                "[graindem] contact_law: a normal slot acting beyond touching (beyond_contact) needs the history "
                "lifetime reset_on_separation: a pair out of its reach must start afresh");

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

  // The coefficients of one pair of types: each slot's own.
  template <class T>
  struct coefficients {
    typename Normal::template coefficients<T> normal;
    typename Tangential::template coefficients<T> tangential;
    typename Cohesion::template coefficients<T> cohesion;
    typename Rolling::template coefficients<T> rolling;
  };

  coefficients<double> derive(const material_table& m, int ti, int tj) const {
    return {normal.derive(m, ti, tj), tangential.derive(m, ti, tj), cohesion.derive(m, ti, tj),
            rolling.derive(m, ti, tj)};
  }

  // f(slot name, field name, fields...) for every field of every slot, in
  // slot order.
  template <class F, class... C>
  static void each_coefficient(F&& f, C&... c) {
    Normal::each_coefficient([&](const char* n, auto&... v) { f(Normal::name, n, v...); }, c.normal...);
    Tangential::each_coefficient([&](const char* n, auto&... v) { f(Tangential::name, n, v...); }, c.tangential...);
    Cohesion::each_coefficient([&](const char* n, auto&... v) { f(Cohesion::name, n, v...); }, c.cohesion...);
    Rolling::each_coefficient([&](const char* n, auto&... v) { f(Rolling::name, n, v...); }, c.rolling...);
  }

  // Whether the law acts on a contact: within touching, or (beyond_contact)
  // where its normal slot says, from the history before this step's apply.
  template <class T, class K>
  GRAINDEM_INLINE auto acts(const contact<T, K>& c, const coefficients<T>& k, const T* history) const {
    if constexpr (normal_reaches) return normal.acts(c, k.normal, history + normal_offset);
    else if constexpr (cohesion_reaches)
      return (c.deltan > T(0.0)) || cohesion.acts(c, k.cohesion, history + cohesion_offset);
    else return c.deltan > T(0.0);
  }
  // The largest gap at which the law acts for an effective radius R* (0
  // without beyond_contact).
  double reach(const coefficients<double>& k, double reff) const {
    if constexpr (normal_reaches) return normal.reach(k.normal, reff);
    else if constexpr (cohesion_reaches) return cohesion.reach(k.cohesion, reff);
    else return 0.0;
  }
  // The largest reach for radii in [lo, hi] (a reach may grow or shrink with R).
  double reach(const coefficients<double>& k, std::pair<double, double> radii) const {
    return std::max(reach(k, radii.first), reach(k, radii.second));
  }

  // Adds the slots' forces. With beyond_contact, lanes where the law does
  // not act (out of reach) get no force and a cleared history. A cohesion
  // slot acting beyond touching acts alone where the bodies do not touch:
  // the other slots' forces are dropped there and their history cleared.
  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>& c, const coefficients<T>& k, T* history) const {
    if constexpr (beyond_contact) {
      const auto on = acts(c, k, history);
      const T zero(0.0);
      if constexpr (cohesion_reaches) {
        const auto touching = c.deltan > T(0.0);
        if (!lanes::all(touching)) {
          // the gap alone: a copy of the contact that only the cohesion slot sees
          contact<T, K> gap = c;
          gap.force_i = {};
          gap.torque_i = {};
          gap.torque_j = {};
          std::array<T, history_size == 0 ? 1 : history_size> h{};
          for (std::size_t q = 0; q < history_size; ++q) h[q] = history[q];
          cohesion.apply(gap, k.cohesion, h.data() + cohesion_offset);
          if (lanes::any(touching)) apply_slots(c, k, history);
          const auto pick = [&](T& v, const T& alone) {
            v = lanes::select(touching, v, lanes::select(on, alone, zero));
          };
          pick(c.force_i.x, gap.force_i.x), pick(c.force_i.y, gap.force_i.y), pick(c.force_i.z, gap.force_i.z);
          pick(c.torque_i.x, gap.torque_i.x), pick(c.torque_i.y, gap.torque_i.y), pick(c.torque_i.z, gap.torque_i.z);
          pick(c.torque_j.x, gap.torque_j.x), pick(c.torque_j.y, gap.torque_j.y), pick(c.torque_j.z, gap.torque_j.z);
          for (std::size_t q = 0; q < history_size; ++q) {
            const bool own = q >= cohesion_offset && q < cohesion_offset + Cohesion::history_size;
            pick(history[q], own ? h[q] : zero);
          }
          return;
        }
        apply_slots(c, k, history);
        return;
      }
      apply_slots(c, k, history);
      const auto keep = [&](T& v) { v = lanes::select(on, v, zero); };
      keep(c.force_i.x), keep(c.force_i.y), keep(c.force_i.z);
      keep(c.torque_i.x), keep(c.torque_i.y), keep(c.torque_i.z);
      keep(c.torque_j.x), keep(c.torque_j.y), keep(c.torque_j.z);
      for (std::size_t q = 0; q < history_size; ++q) keep(history[q]);
    } else {
      apply_slots(c, k, history);
    }
  }

 private:
  template <class T, class K>
  GRAINDEM_INLINE void apply_slots(contact<T, K>& c, const coefficients<T>& k, T* history) const {
    normal.apply(c, k.normal, history + normal_offset);
    cohesion.apply(c, k.cohesion, history + cohesion_offset);
    tangential.apply(c, k.tangential, history + tangential_offset);
    rolling.apply(c, k.rolling, history + rolling_offset);
  }
};

// What the force loops need of a law: its history, its coefficients per
// pair of types (derived from the material table, copied into SIMD lanes
// field by field) and its apply.
template <class L>
concept contact_law_type = requires {
  typename L::lifetime;
  { L::history_size } -> std::convertible_to<std::size_t>;
} && requires(const L l, contact<double, particle_pair>& c, typename L::template coefficients<double>& k,
              double* h, const material_table& m) {
  { l.derive(m, 1, 1) } -> std::same_as<typename L::template coefficients<double>>;
  L::each_coefficient([](const char*, const char*, auto&...) {}, k);
  l.apply(c, k, h);
};

// The stack of the seed paper, with LIGGGHTS' Coulomb limit or the corrected one.
template <class Limit = coulomb::spring_only>
using paper_law = contact_law<hertz, tangential_history<Limit>, sjkr, epsd>;

}  // namespace graindem
