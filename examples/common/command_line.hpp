#pragma once
// The command line of graindem's programs, on CLI11 (Debian's libcli11-dev):
// one parser for all of them, so every program answers --help (usage with
// units and defaults, on stdout, exit 0) and --version (graindem's version
// and the commit it was built from), reads its options from a TOML file
// (--config FILE; the command line overrides the file), writes the options a
// run used (--write-config FILE, read back by --config), and refuses an
// unknown option, a malformed or non-finite number, a negative or fractional
// count and a choice outside its list, naming the option, with exit status 2.
// A --config file is checked line by line before it is read: a key this
// program does not have (with the nearest one it has), a key given twice, a
// value of the wrong kind (text for a number, a word for a flag) and a
// syntax error (an unterminated string or list, a line without `=`) are
// refused naming the file, the line and the key, so a misspelt option can
// never run on silently with its default.
//
//   graindem_programs::command_line cli("settle_channel", "The quick-start run ...");
//   cli.number("--length", length, "channel length along y", "m")->check(cli.positive);
//   cli.count("--seed", seed, "random seed");
//   if (const auto done = cli.parse(argc, argv)) return *done;
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include <graindem/version.hpp>

namespace graindem_programs {

// The commit the programs were built from (`git describe --always --dirty`),
// "unknown" outside a checkout: build_info.cpp, written at build time.
const char* git_commit();

inline std::string version_text(const std::string& program) {
  return program + " (graindem " + std::string(graindem::version.text) + ", commit " + git_commit() + ")";
}

namespace detail {
// The whole text is one finite number in decimal or exponent notation
// (strtod alone would take "nan", "inf", hexadecimal and a trailing word).
inline bool finite_text(const std::string& t) {
  if (t.empty()) return false;
  for (const char c : t)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-'))
      return false;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  return end != t.c_str() && *end == '\0' && std::isfinite(v);
}
}  // namespace detail

class command_line {
 public:
  command_line(std::string program, std::string description) : app_(std::move(description), program), name_(program) {
    app_.set_help_flag("-h,--help", "print this help (the options, their units and defaults) and exit");
    app_.set_version_flag("--version", version_text(program), "print the graindem version and commit, and exit");
    app_.set_config("--config", "", "read options from this TOML file (the command line overrides it)")
        ->type_name("FILE");
    app_.add_option("--write-config", write_config_,
                    "write the options of this run, every default included, to this TOML file (read back "
                    "with --config)")
        ->configurable(false)
        ->type_name("FILE");
    // an option given twice takes its last value, as a later option
    // overrides an earlier one (a script's defaults, then the case's)
    app_.option_defaults()->always_capture_default()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app_.failure_message([](const CLI::App* app, const CLI::Error& e) {
      return app->get_name() + ": " + e.what() + "\n(" + app->get_name() + " --help lists the options)\n";
    });
  }

  CLI::App& app() { return app_; }
  // Under MPI every process parses and only process 0 prints and writes.
  void set_root(bool root) { root_ = root; }

  // A real number: finite, in decimal or exponent notation; `unit` is shown
  // in --help before the default ("--length [m]=0.08"; empty for a pure number).
  template <class T>
  CLI::Option* number(const std::string& flags, T& value, const std::string& what, const std::string& unit = "") {
    static_assert(std::is_floating_point_v<T>);
    return kind(app_.add_option(flags, value, what)->check(finite)->type_name(unit.empty() ? "X" : "[" + unit + "]"),
                value_kind::number);
  }
  // A whole number >= 0, written in decimal (no sign, no fraction, no hexadecimal).
  template <class T>
  CLI::Option* count(const std::string& flags, T& value, const std::string& what) {
    static_assert(std::is_integral_v<T>);
    return kind(app_.add_option(flags, value, what)->check(whole)->type_name("N"), value_kind::count);
  }
  // One of a list of words.
  CLI::Option* choice(const std::string& flags, std::string& value, const std::vector<std::string>& words,
                      const std::string& what) {
    return app_.add_option(flags, value, what)->check(CLI::IsMember(words))->type_name("WORD");
  }
  // Text; an empty default means "not given" and stays out of --write-config.
  CLI::Option* text(const std::string& flags, std::string& value, const std::string& what,
                    const std::string& type = "TEXT") {
    CLI::Option* o = app_.add_option(flags, value, what)->type_name(type);
    return value.empty() ? without_default(o) : o;
  }
  // A number with no fixed default ("from the bed", "scaled to the channel"):
  // `value` keeps what the program set when it is not given, and --write-config
  // leaves it out, so a run read back from its file decides the same way.
  // given(option) tells whether it was given (on the command line or in a file).
  template <class T>
  CLI::Option* optional_number(const std::string& flags, T& value, const std::string& what,
                               const std::string& unit = "") {
    return without_default(number(flags, value, what, unit));
  }
  // An option left out of --write-config unless given: its "default" is a
  // rule ("from the bed"), not a value.
  static CLI::Option* without_default(CLI::Option* o) {
    return o->always_capture_default(false)->default_str("")->run_callback_for_default(false);
  }
  static bool given(const CLI::Option* o) { return o && o->count() > 0; }

  // A comma-separated list (--speeds 1,3.16,10); `n` > 0: exactly n values
  // (given twice, the last n), otherwise given twice the lists are joined.
  // Unset, it has no default (nothing in --write-config).
  template <class T>
  CLI::Option* list(const std::string& flags, std::vector<T>& v, const std::string& what, const std::string& type,
                    int n = 0) {
    CLI::Option* o = app_.add_option(flags, v, what)->delimiter(',')->type_name(type);
    if (n > 0) o->expected(n);
    else o->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    if constexpr (std::is_floating_point_v<T>) o->check(finite);
    if constexpr (std::is_integral_v<T>) o->check(whole);
    if constexpr (std::is_arithmetic_v<T>) kind(o, value_kind::numbers);
    return without_default(o);
  }

  // `n` values at a time (`--box XLO XHI ...`); `repeatable`: the option may
  // come again, each time with n more (`--wall zplane 0 --wall yplane 0.1`).
  // Numbers are checked finite. Unset, it has no default (nothing in --write-config).
  template <class T>
  CLI::Option* values(const std::string& flags, std::vector<T>& v, int n, bool repeatable, const std::string& what,
                      const std::string& type) {
    CLI::Option* o = app_.add_option(flags, v, what)->expected(n)->type_name(type);
    if (repeatable) o->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    if constexpr (std::is_floating_point_v<T>) o->check(finite);
    return without_default(o);
  }
  CLI::Option* flag(const std::string& flags, bool& value, const std::string& what) {
    return kind(app_.add_flag(flags, value, what), value_kind::flag);
  }

  // Parses the command line. Returns the exit status when the program is to
  // stop here (--help, --version, a refused option; with a `bare_hint`, no
  // arguments at all: a program whose defaults start a long run shows what it
  // does and how to start it instead), or nothing when it is to run. With
  // --write-config the options are written before the run starts.
  std::optional<int> parse(int argc, char** argv, const std::string& bare_hint = "") {
    if (!bare_hint.empty() && argc <= 1) {
      if (!root_) return 0;
      std::cout << app_.help() << "\n" << name_ << " with no arguments shows this; to run with every default: "
                << bare_hint << "\n";
      return 0;
    }
    for (int k = 1; k < argc; ++k) {
      const std::string a = argv[k];
      std::string file;
      if (a == "--config" && k + 1 < argc) file = argv[k + 1];
      else if (a.rfind("--config=", 0) == 0) file = a.substr(9);
      if (file.empty()) continue;
      const std::string why = config_problem(file);
      if (why.empty()) continue;
      if (root_) std::cerr << name_ << ": " << why << "\n(" << name_ << " --help lists the options)\n";
      return 2;
    }
    try {
      app_.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      std::ostringstream quiet;
      const int status = root_ ? app_.exit(e) : app_.exit(e, quiet, quiet);
      return status == 0 ? 0 : 2;
    }
    if (!write_config_.empty() && root_) {
      std::ofstream out(write_config_);
      out << provenance();
      if (!out) {
        std::cerr << name_ << ": --write-config: cannot write '" << write_config_ << "'\n";
        return 2;
      }
    }
    return std::nullopt;
  }

  // The options this run uses, every default included, as TOML.
  std::string effective_config() const { return app_.config_to_str(true, true); }
  // What made a run's outputs: the program, graindem's version and commit
  // as a comment, then the effective options (the file --write-config
  // writes and --config reads back).
  std::string provenance() const { return "# " + version_text(name_) + "\n" + effective_config(); }
  const std::string& program() const { return name_; }

  // Validators, also for options a program adds through app().
  const CLI::Validator finite{[](std::string& t) {
                                return detail::finite_text(t) ? std::string{}
                                                              : "'" + t + "' is not a finite number";
                              },
                              "", "finite"};
  const CLI::Validator whole{[](std::string& t) {
                               if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos)
                                 return "'" + t + "' is not a whole number >= 0";
                               // leading zeros would make CLI11 read it as octal
                               const auto first = t.find_first_not_of('0');
                               t = first == std::string::npos ? "0" : t.substr(first);
                               return std::string{};
                             },
                             "", "whole"};
  const CLI::Validator positive{[](std::string& t) {
                                  return detail::finite_text(t) && std::strtod(t.c_str(), nullptr) > 0
                                             ? std::string{}
                                             : "'" + t + "' is not a positive number";
                                },
                                "", "positive"};
  const CLI::Validator non_negative{[](std::string& t) {
                                      return detail::finite_text(t) && std::strtod(t.c_str(), nullptr) >= 0
                                                 ? std::string{}
                                                 : "'" + t + "' is not a number >= 0";
                                    },
                                    "", "non-negative"};

 private:
  // What a --config value must be, for the options made by the helpers above.
  enum class value_kind { number, count, numbers, flag };
  CLI::Option* kind(CLI::Option* o, value_kind k) {
    for (const std::string& n : o->get_lnames()) kinds_[n] = k;
    return o;
  }

  static std::string trimmed(const std::string& t) {
    const auto a = t.find_first_not_of(" \t\r"), b = t.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string{} : t.substr(a, b - a + 1);
  }
  // The number of single-character edits between two names.
  static std::size_t edits(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    return row[b.size()];
  }

  // The first problem of the --config file `path`, as "FILE:LINE: ...", or
  // empty. The values CLI11 reads: `key = value`, a value a number, a word,
  // a "string" or a [list, of, them], `#` starting a comment.
  std::string config_problem(const std::string& path) const {
    std::ifstream in(path);
    if (!in) return "--config: cannot read '" + path + "'";
    std::map<std::string, const CLI::Option*> known;
    for (const CLI::Option* o : app_.get_options()) {
      if (!o->get_configurable()) continue;
      for (const std::string& n : o->get_lnames()) known[n] = o;
      if (o->get_lnames().empty() && !o->get_single_name().empty()) known[o->get_single_name()] = o;  // a positional
    }
    std::map<std::string, std::size_t> seen;
    std::string raw;
    for (std::size_t line = 1; std::getline(in, raw); ++line) {
      const std::string at = path + ":" + std::to_string(line) + ": ";
      const std::string l = trimmed(raw);
      if (l.empty() || l[0] == '#' || l[0] == ';') continue;
      if (l[0] == '[') return at + "'" + l + "': sections are not options of " + name_ + " (its options are all at the top level)";
      const auto eq = l.find('=');
      if (eq == std::string::npos) return at + "'" + l + "' is not `key = value`";
      const std::string key = trimmed(l.substr(0, eq));
      std::string value = trimmed(l.substr(eq + 1));
      if (key.empty()) return at + "a value without a key";
      // the value's text, its comment cut off; strings and lists closed
      std::vector<std::string> items;
      bool quoted = false;
      auto read_item = [&](std::size_t& i, const std::string& enders) -> std::string {
        while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
        if (i < value.size() && (value[i] == '"' || value[i] == '\'')) {
          const char q = value[i];
          std::string t;
          for (++i; i < value.size() && value[i] != q; ++i) {
            if (value[i] == '\\' && i + 1 < value.size()) ++i;
            t += value[i];
          }
          if (i >= value.size()) throw std::string("the string of '" + key + "' is not closed (a " + std::string(1, q) + " is missing)");
          ++i;
          quoted = true;
          return t;
        }
        const std::size_t start = i;
        while (i < value.size() && enders.find(value[i]) == std::string::npos && value[i] != '#') ++i;
        return trimmed(value.substr(start, i - start));
      };
      try {
        std::size_t i = 0;
        if (!value.empty() && value[0] == '[') {
          ++i;
          while (true) {
            while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
            if (i < value.size() && value[i] == ']') break;
            items.push_back(read_item(i, ",]"));
            while (i < value.size() && (value[i] == ' ' || value[i] == '\t')) ++i;
            if (i < value.size() && value[i] == ',') {
              ++i;
              continue;
            }
            if (i < value.size() && value[i] == ']') break;
            throw std::string("the list of '" + key + "' is not closed (a ] is missing)");
          }
          ++i;
        } else {
          items.push_back(read_item(i, ""));
        }
        const std::string rest = trimmed(value.substr(std::min(i, value.size())));
        if (!rest.empty() && rest[0] != '#')
          throw std::string("'" + rest + "' after the value of '" + key + "' (one value per line; a comment starts with #)");
      } catch (const std::string& why) {
        return at + why;
      }
      const auto found = known.find(key);
      if (found == known.end()) {
        std::string nearest;
        std::size_t best = 4;  // at most three edits away counts as a misspelling
        for (const auto& [n, o] : known)
          if (const std::size_t d = edits(key, n); d < best) {
            best = d;
            nearest = n;
          }
        return at + "'" + key + "' is not an option of " + name_ +
               (nearest.empty() ? std::string(" (") + name_ + " --help lists them)" : "; did you mean '" + nearest + "'?");
      }
      const std::string& name =
          found->second->get_lnames().empty() ? found->second->get_single_name() : found->second->get_lnames().front();
      if (const auto first = seen.find(name); first != seen.end())
        return at + "'" + key + "' is given twice (first on line " + std::to_string(first->second) + ")";
      seen[name] = line;
      const auto k = kinds_.find(name);
      if (k == kinds_.end()) continue;
      auto wrong = [&](const std::string& what) {
        return at + "'" + key + "' takes " + what + ", not '" + value + "'";
      };
      if (k->second == value_kind::flag) {
        if (items.size() != 1 || quoted || !(items[0] == "true" || items[0] == "false" || items[0] == "1" || items[0] == "0"))
          return wrong("true or false");
        continue;
      }
      if (quoted) return wrong(k->second == value_kind::numbers ? "numbers (a [list] of them)" : "a number, unquoted");
      if (k->second != value_kind::numbers && items.size() != 1) return wrong("one number");
      for (const std::string& item : items) {
        // a list option may also be written "0.1,0.2" as on the command line
        std::stringstream parts(item);
        for (std::string part; std::getline(parts, part, k->second == value_kind::numbers ? ',' : '\0');) {
          part = trimmed(part);
          const bool ok = k->second == value_kind::count
                              ? !part.empty() && part.find_first_not_of("0123456789") == std::string::npos
                              : detail::finite_text(part);
          if (!ok) return wrong(k->second == value_kind::count ? "a whole number >= 0" : "a finite number");
        }
      }
    }
    return {};
  }

  CLI::App app_;
  std::string name_;
  std::string write_config_;
  bool root_ = true;
  std::map<std::string, value_kind> kinds_;
};

}  // namespace graindem_programs
