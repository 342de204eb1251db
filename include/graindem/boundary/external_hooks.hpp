#pragma once
// The hooks an external interaction (a wall, gravity, a body force) declares
// beyond add_forces(force_context&), which every one has. A declared hook
// group must be implemented with the signatures below, and a hook that is
// implemented must be declared: either mistake (a misspelt or mistyped hook,
// a hook forgotten in the declaration) is an error where the simulation is
// composed, never a hook silently left uncalled.
//
//   struct wind {
//     static constexpr graindem::external_hooks hooks{.ranges = true};
//     void add_forces(graindem::force_context&);
//     void add_forces_range(graindem::force_context&, std::size_t begin, std::size_t end, int thread);
//   };
//
// Without a `hooks` member an interaction has add_forces alone (the default:
// every group off).
#include <cstddef>

#include <graindem/boundary/force_context.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

// The checkpoint hooks' archive types, named here but defined in
// io/binary_archive.hpp: an interaction that saves state includes it, and
// the hooks' contract does not pull io/ under boundary/.
namespace io {
class binary_writer;
class binary_reader;
}  // namespace io

struct external_hooks {
  // add_forces_range(force_context&, size_t begin, size_t end, int thread):
  // the forces a range of particles at a time, inside the pair loop's
  // threads (see range_external below)
  bool ranges = false;
  // begin_ranges(force_context&, int threads) and end_ranges(), around the
  // ranges of one step (needs `ranges`)
  bool range_setup = false;
  // attach(particles&, size_t k) once, as the k-th external interaction;
  // rebuild(particles&, const material_table&, double skin) at every
  // neighbour rebuild
  bool near_list = false;
  // park_history(particles&) and unpark_history(): state that travels with
  // the particles between processes
  bool carried_history = false;
  // save_state(io::binary_writer&) const and
  // load_state(io::binary_reader&, const particles&, bool list_current):
  // state a checkpoint holds
  bool checkpointed = false;
};

template <class E>
constexpr external_hooks hooks_of() {
  if constexpr (requires { E::hooks; }) return E::hooks;
  else return {};
}

namespace detail {

template <class E>
constexpr bool has_ranges = requires(E e, force_context& ctx, std::size_t b, int t) { e.add_forces_range(ctx, b, b, t); };
template <class E>
constexpr bool has_range_setup = requires(E e, force_context& ctx, int t) {
  e.begin_ranges(ctx, t);
  e.end_ranges();
};
template <class E>
constexpr bool has_near_list = requires(E e, particles& p, const material_table& m, std::size_t k, double skin) {
  e.attach(p, k);
  e.rebuild(p, m, skin);
};
template <class E>
constexpr bool has_carried_history = requires(E e, particles& p) {
  e.park_history(p);
  e.unpark_history();
};
template <class E>
constexpr bool has_checkpoint = requires(E e, const E& ce, io::binary_writer& w, io::binary_reader& r,
                                         const particles& p) {
  ce.save_state(w);
  e.load_state(r, p, true);
};

// A member of a hook's name, whatever its signature (for a hook left out of
// the declaration).
template <class E>
constexpr bool names_ranges = requires { &E::add_forces_range; } || has_ranges<E>;
template <class E>
constexpr bool names_range_setup = requires { &E::begin_ranges; } || requires { &E::end_ranges; } || has_range_setup<E>;
template <class E>
constexpr bool names_near_list = requires { &E::attach; } || requires { &E::rebuild; } || has_near_list<E>;
template <class E>
constexpr bool names_carried_history =
    requires { &E::park_history; } || requires { &E::unpark_history; } || has_carried_history<E>;
template <class E>
constexpr bool names_checkpoint = requires { &E::save_state; } || requires { &E::load_state; } || has_checkpoint<E>;

// Checks E's declaration against its members; the compiler's "required
// from" line names E.
template <class E>
constexpr bool external_hooks_match() {
  constexpr external_hooks h = hooks_of<E>();
  static_assert(!h.ranges || has_ranges<E>,
                "[graindem] external interaction declares hooks.ranges but has no "
                "add_forces_range(graindem::force_context&, std::size_t begin, std::size_t end, int thread)");
  static_assert(h.ranges || !names_ranges<E>,
                "[graindem] external interaction has add_forces_range but does not declare it: "
                "static constexpr graindem::external_hooks hooks{.ranges = true}");
  static_assert(!h.range_setup || (h.ranges && has_range_setup<E>),
                "[graindem] external interaction declares hooks.range_setup but has no "
                "begin_ranges(graindem::force_context&, int threads) and end_ranges(), or does not declare "
                "hooks.ranges");
  static_assert(h.range_setup || !names_range_setup<E>,
                "[graindem] external interaction has begin_ranges or end_ranges but does not declare "
                "hooks.range_setup");
  static_assert(!h.near_list || has_near_list<E>,
                "[graindem] external interaction declares hooks.near_list but has no attach(graindem::particles&, "
                "std::size_t) and rebuild(graindem::particles&, const graindem::material_table&, double skin)");
  static_assert(h.near_list || !names_near_list<E>,
                "[graindem] external interaction has attach or rebuild but does not declare hooks.near_list");
  static_assert(!h.carried_history || has_carried_history<E>,
                "[graindem] external interaction declares hooks.carried_history but has no "
                "park_history(graindem::particles&) and unpark_history()");
  static_assert(h.carried_history || !names_carried_history<E>,
                "[graindem] external interaction has park_history or unpark_history but does not declare "
                "hooks.carried_history");
  static_assert(!h.checkpointed || has_checkpoint<E>,
                "[graindem] external interaction declares hooks.checkpointed but has no "
                "save_state(graindem::io::binary_writer&) const and load_state(graindem::io::binary_reader&, "
                "const graindem::particles&, bool list_current)");
  static_assert(h.checkpointed || !names_checkpoint<E>,
                "[graindem] external interaction has save_state or load_state but does not declare "
                "hooks.checkpointed");
  return true;
}

// The calls the simulation makes, each only where the hook is declared.
template <class E>
void begin_ranges(E& e, force_context& ctx, int threads) {
  if constexpr (hooks_of<E>().range_setup) e.begin_ranges(ctx, threads);
}
template <class E>
void end_ranges(E& e) {
  if constexpr (hooks_of<E>().range_setup) e.end_ranges();
}
template <class E>
void attach_external(E& e, particles& p, std::size_t k) {
  if constexpr (hooks_of<E>().near_list) e.attach(p, k);
}
template <class E>
void rebuild_near(E& e, particles& p, const material_table& m, double skin) {
  if constexpr (hooks_of<E>().near_list) e.rebuild(p, m, skin);
}
template <class E>
void park_history(E& e, particles& p) {
  if constexpr (hooks_of<E>().carried_history) e.park_history(p);
}
template <class E>
void unpark_history(E& e) {
  if constexpr (hooks_of<E>().carried_history) e.unpark_history();
}

}  // namespace detail

// An external interaction that adds its forces a range of particles at a
// time (hooks.ranges), so a step adds them inside the pair-force loop's
// threads, each thread for the particles whose pair forces it has just
// summed (no thread start of its own, no second pass over the forces):
//   begin_ranges(ctx, threads)                 once, before the ranges (hooks.range_setup)
//   add_forces_range(ctx, begin, end, thread)  for disjoint ranges covering
//                                              [0, size), concurrently, `thread`
//                                              in [0, threads)
//   end_ranges()                               once, after them (hooks.range_setup)
// A particle's forces must come out the same whatever the split, so results
// do not depend on the thread count; add_forces(ctx) must equal one range.
template <class E>
concept range_external = external_interaction<E> && (hooks_of<E>().ranges);

}  // namespace graindem
