#pragma once
// Text helpers of the channel programs beside their command line
// (examples/common/command_line.hpp): comma-separated lists, and numbers that
// must parse completely and be finite (shock --compare's tolerance).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace channel_cli {

[[noreturn]] inline void usage(const char* program, const std::string& why) {
  std::fprintf(stderr, "%s: %s\n(%s --help lists the options)\n", program, why.c_str(), program);
  std::exit(2);
}

inline std::vector<std::string> split(const std::string& t) {
  std::vector<std::string> v;
  std::size_t s = 0;
  while (true) {
    const std::size_t e = t.find(',', s);
    v.push_back(t.substr(s, e == std::string::npos ? std::string::npos : e - s));
    if (e == std::string::npos) break;
    s = e + 1;
  }
  return v;
}

inline double to_number(const char* program, const std::string& option, const std::string& t) {
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != '\0' || !std::isfinite(v)) usage(program, option + ": '" + t + "' is not a number");
  return v;
}

}  // namespace channel_cli
