#pragma once
// Catching a graindem error and inspecting its message.
#include <string>

namespace graindem::test {

// The message of the exception of type E that f throws ("" if none is thrown).
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace graindem::test
