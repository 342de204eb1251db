#pragma once
// The error hierarchy. Every message starts with "[graindem]" and names the
// offending value and, where one exists, the particle id and the step, so a
// failure in an hours-long run can be traced without rerunning it.
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace graindem {

class error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A parameter, policy or input combination that cannot describe a valid run.
class configuration_error : public error {
 public:
  using error::error;
};

// The state of a running simulation became unphysical (NaN, lost particle, ...).
class instability_error : public error {
 public:
  using error::error;
};

// A file could not be read or written, or its content is malformed.
class io_error : public error {
 public:
  using error::error;
};

namespace detail {

// Concatenates values into one message; doubles keep enough digits that the
// printed value identifies the offending number exactly.
template <class... Args>
std::string concat(Args&&... args) {
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<double>::max_digits10 - 2);
  (out << ... << std::forward<Args>(args));
  return out.str();
}

}  // namespace detail

// The text of an error graindem raises: "[graindem] " and the values
// concatenated, doubles with enough digits to name the offending number
// exactly. Public, so that a user's own policies and programs word their
// errors as the library does:
//   throw graindem::configuration_error(graindem::message("wall ", k, ": stiffness ", kn, " N/m"));
template <class... Args>
std::string message(Args&&... args) {
  return detail::concat("[graindem] ", std::forward<Args>(args)...);
}

}  // namespace graindem
