#pragma once
// What a contact slot is: one part of a contact law (normal, tangential,
// cohesion, rolling), composed at compile time by contact_law. A slot is a
// small aggregate declaring
//
//   using slot_kind = graindem::slot_kind::normal;   // the position it fills
//   static constexpr const char* name = "hertz";     // in messages and checkpoints
//   static constexpr std::size_t history_size = 0;   // values kept per contact
//   struct params { ... };  params p{};              // set with designated initialisers
//
//   // its coefficients for one pair of types; T is double, or a SIMD batch
//   // holding the coefficients of several contacts
//   template <class T> struct coefficients { T a, b; };
//   // calls f(field name, c.field...) for every field, always in one order:
//   // the SIMD lane copies and the checkpoint use it, so a new field is
//   // declared here and nowhere else
//   template <class F, class... C> static void each_coefficient(F&& f, C&... c);
//   // the coefficients of types ti and tj, from the material table's
//   // properties and the slot's own parameters
//   coefficients<double> derive(const material_table&, int ti, int tj) const;
//
//   // what the slot reads of the other slots' results, and (a normal slot)
//   // what it provides them (contact_field flags)
//   static constexpr contact_fields needs = contact_field::Fn | ...;
//   static constexpr contact_fields provides = ...;       // normal slots only
//
//   // adds its force and torque contributions to the contact
//   template <class T, class K>
//   void apply(contact<T, K>&, const coefficients<T>&, T* history) const;
//
// A normal slot that acts beyond touching (JKR's pull-off), or a cohesion
// slot (a liquid bridge), also declares
//
//   static constexpr bool beyond_contact = true;
//   // the largest gap (>= 0) at which it can act, for an effective radius R*
//   // (the pair search and the walls' near lists reach that far)
//   double reach(const coefficients<double>&, double reff) const;
//   // whether it acts on this contact (deltan may be negative), from its
//   // history before this step's apply: true, or a SIMD mask
//   template <class T, class K>
//   auto acts(const contact<T, K>&, const coefficients<T>&, const T* history) const;
//
// and the law then evaluates every pair within reach, and where `acts` is
// false drops the slots' forces and clears the pair's history. A cohesion
// slot's gap is its own: where the bodies do not touch it acts alone (the
// other slots' forces dropped, their history cleared). Such a law must reset
// history on separation (a pair out of reach has to start afresh); one slot
// at most may reach beyond touching.
//
// `apply` must compile for double and for the SIMD batch, for a pair and for
// a wall contact: the concept below checks all four, so a slot that cannot
// run on SIMD lanes is refused where the law is composed, not deep inside
// the force loop. `none` fills any position.
#include <concepts>
#include <cstddef>
#include <cstdint>

#include <xsimd/xsimd.hpp>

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

// The results of the normal slot that the other slots may read (see
// contact.hpp). A normal slot says which it sets; every other slot says
// which it reads, and contact_law refuses a composition where a slot reads a
// field the slots before it do not set: the normal slot for the cohesion and
// tangential slots; the normal and tangential slots for the rolling slot (a
// tangential slot with a stiffness of its own, as LAMMPS' are, may provide kt
// and gammat to a twisting model).
using contact_fields = std::uint32_t;
namespace contact_field {
inline constexpr contact_fields Fn = 1;        // the normal force bounding friction and rolling
inline constexpr contact_fields kn = 2;        // normal stiffness
inline constexpr contact_fields kt = 4;        // tangential stiffness
inline constexpr contact_fields gamman = 8;    // normal damping coefficient
inline constexpr contact_fields gammat = 16;   // tangential damping coefficient
inline constexpr contact_fields all = Fn | kn | kt | gamman | gammat;
inline constexpr contact_fields contact_radius = 32;     // a, the contact patch's radius
inline constexpr contact_fields damping_prefactor = 64;  // the normal dashpot's coefficient
}  // namespace contact_field

namespace detail {
template <class S>
constexpr contact_fields needs_of() {
  if constexpr (requires { S::needs; }) return contact_fields(S::needs);
  else return 0;
}
template <class S>
constexpr contact_fields provides_of() {
  if constexpr (requires { S::provides; }) return contact_fields(S::provides);
  else return 0;
}

template <class S>
constexpr bool beyond_contact_of() {
  if constexpr (requires { S::beyond_contact; }) return bool(S::beyond_contact);
  else return false;
}

// A stand-in for a field callback, to check each_coefficient's shape.
struct coefficient_probe {
  template <class... V>
  void operator()(const char*, V&...) const {}
};
}  // namespace detail

template <class S>
concept contact_slot = requires(const S s, contact<double, particle_pair>& cp, contact<double, particle_wall>& cw,
                                contact<xsimd::batch<double>, particle_pair>& bp,
                                contact<xsimd::batch<double>, particle_wall>& bw,
                                typename S::template coefficients<double>& k,
                                typename S::template coefficients<xsimd::batch<double>>& kb, double* h,
                                xsimd::batch<double>* hb, const material_table& m) {
  typename S::slot_kind;
  { S::name } -> std::convertible_to<const char*>;
  { S::history_size } -> std::convertible_to<std::size_t>;
  { s.derive(m, 1, 1) } -> std::same_as<typename S::template coefficients<double>>;
  S::each_coefficient(detail::coefficient_probe{}, k);
  S::each_coefficient(detail::coefficient_probe{}, kb, k);
  s.apply(cp, k, h);
  s.apply(cw, k, h);
  s.apply(bp, kb, hb);
  s.apply(bw, kb, hb);
};

// What a slot acting beyond touching adds to the contract.
template <class S>
concept reaching_slot = requires(const S s, const contact<double, particle_pair>& cp,
                                 const contact<double, particle_wall>& cw,
                                 const contact<xsimd::batch<double>, particle_pair>& bp,
                                 const contact<xsimd::batch<double>, particle_wall>& bw,
                                 const typename S::template coefficients<double>& k,
                                 const typename S::template coefficients<xsimd::batch<double>>& kb, const double* h,
                                 const xsimd::batch<double>* hb) {
  { s.reach(k, 1.0) } -> std::convertible_to<double>;
  { s.acts(cp, k, h) } -> std::convertible_to<bool>;
  { s.acts(cw, k, h) } -> std::convertible_to<bool>;
  { s.acts(bp, kb, hb) } -> std::convertible_to<xsimd::batch_bool<double>>;
  { s.acts(bw, kb, hb) } -> std::convertible_to<xsimd::batch_bool<double>>;
};

template <class S, class Kind>
concept slot_of_kind = contact_slot<S> && (std::same_as<typename S::slot_kind, Kind> ||
                                           std::same_as<typename S::slot_kind, slot_kind::any>);

// The empty slot: contributes nothing, keeps no history, has no coefficients.
struct none {
  using slot_kind = graindem::slot_kind::any;
  static constexpr const char* name = "none";
  static constexpr std::size_t history_size = 0;
  struct params {};
  params p{};
  template <class T>
  struct coefficients {};
  template <class F, class... C>
  static void each_coefficient(F&&, C&...) {}
  coefficients<double> derive(const material_table&, int, int) const { return {}; }
  template <class T, class K>
  GRAINDEM_INLINE void apply(contact<T, K>&, const coefficients<T>&, T*) const {}
};

}  // namespace graindem
