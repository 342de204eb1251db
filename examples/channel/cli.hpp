#pragma once
// Command-line helpers shared by the channel programs: a usage error names
// the program and the option, numbers must parse completely and be finite,
// lists are comma-separated.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace channel_cli {

[[noreturn]] inline void usage(const char* program, const std::string& why) {
  std::fprintf(stderr, "%s: %s\n(see the comment at the top of examples/channel/%s.cpp)\n", program, why.c_str(),
               program);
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

inline std::vector<double> to_list(const char* program, const std::string& option, const std::string& t) {
  std::vector<double> v;
  for (const std::string& s : split(t)) v.push_back(to_number(program, option, s));
  return v;
}

// The options of a command line, one at a time:
//   channel_cli::arguments args("shock", argc, argv);
//   while (args.next())
//     if (args.option() == "--speed") speed = args.number(); ...
class arguments {
 public:
  arguments(const char* program, int argc, char** argv) : program_(program), argc_(argc), argv_(argv) {}
  bool next() {
    if (++i_ >= argc_) return false;
    option_ = argv_[i_];
    return true;
  }
  const std::string& option() const { return option_; }
  std::string text() {
    if (i_ + 1 >= argc_) usage(program_, option_ + " needs a value");
    return argv_[++i_];
  }
  double number() { return to_number(program_, option_, text()); }
  // A usage error about the current option ("--arrival is initial or baseline ...").
  [[noreturn]] void refuse(const std::string& why) const { usage(program_, option_ + " " + why); }
  std::vector<double> list() { return to_list(program_, option_, text()); }
  std::array<double, 2> window() {
    const std::vector<double> v = list();
    if (v.size() != 2) usage(program_, option_ + " takes two numbers, A,B");
    return {v[0], v[1]};
  }
  // Processes along x, y and z, PX,PY,PZ (0,0,0: slabs along y).
  std::array<int, 3> process_grid() {
    const std::vector<double> v = list();
    if (v.size() != 3) usage(program_, option_ + " takes three process counts, PX,PY,PZ");
    std::array<int, 3> g{};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!(v[k] >= 0) || v[k] != std::floor(v[k])) usage(program_, option_ + ": process counts are whole numbers");
      g[k] = int(v[k]);
    }
    return g;
  }

 private:
  const char* program_;
  int argc_;
  char** argv_;
  int i_ = 0;
  std::string option_;
};

}  // namespace channel_cli
