#pragma once
// The Coulomb limit of a channel run, chosen on the command line: LIGGGHTS'
// (only the tangential spring is capped at mu |F_n|, as in LIGGGHTS 3.8.0
// and so in the seed paper's runs) or the corrected limit the paper proposes
// (the whole tangential force, spring and damping, capped). The limit is a
// compile-time policy of the contact law (contact/tangential_history.hpp),
// so a program holds both compositions and runs the one chosen.
#include <string>

#include <graindem/contact/tangential_history.hpp>
#include <graindem/core/error.hpp>

namespace channel_example {

inline const char* coulomb_words() { return "liggghts or total_force"; }

inline void check_coulomb(const std::string& word) {
  if (word != "liggghts" && word != "total_force")
    throw graindem::configuration_error("Coulomb limit '" + word + "': expected " + coulomb_words());
}

// f(graindem::coulomb::spring_only{}) or f(graindem::coulomb::total_force{}).
template <class F>
decltype(auto) with_coulomb(const std::string& word, F&& f) {
  check_coulomb(word);
  if (word == "total_force") return f(graindem::coulomb::total_force{});
  return f(graindem::coulomb::spring_only{});
}

inline std::string coulomb_text(const std::string& word) {
  return word == "total_force" ? "the total tangential force capped at mu |F_n| (total_force, the corrected limit)"
                               : "the tangential spring capped at mu |F_n| (liggghts, as LIGGGHTS 3.8.0 and the "
                                 "paper's runs)";
}

}  // namespace channel_example
