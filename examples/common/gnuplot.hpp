#pragma once
// Plotting without a shell, and the files a program ships found beside it.
//
// The programs' figures are gnuplot scripts fed the run's folder, title and
// sizes as gnuplot variables. gnuplot is started with posix_spawnp and an
// argument vector, never through a shell, and every text value is written
// as a gnuplot string literal (a single quote doubled), so a folder named
// with spaces, quotes, `$` or `;` reaches the script unchanged.
//
// The scripts and the paper's tables are looked up in share/graindem/ next
// to the program's own folder (PREFIX/bin/shock reads PREFIX/share/graindem/;
// the build tree has the same layout, build/examples/shock and
// build/share/graindem/), found from /proc/self/exe, so an installed or moved
// tree keeps its figures; a folder given on the command line comes first.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

extern char** environ;

namespace graindem_programs {

// The running program's file, or empty where /proc is not mounted.
inline std::filesystem::path program_file() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : p;
}

// share/graindem/ beside the program's folder (see above).
inline std::filesystem::path shared_folder() {
  const auto exe = program_file();
  if (exe.empty()) return {};
  return exe.parent_path().parent_path() / "share" / "graindem";
}

// `relative` (e.g. "plots/plot_shock.gp") in `first` if given, else in
// shared_folder(); nullopt if it is in neither. `searched` lists where it
// looked, for the message.
inline std::optional<std::filesystem::path> find_shared_file(const std::string& relative, const std::string& first,
                                                             std::string* searched = nullptr) {
  std::vector<std::filesystem::path> where;
  if (!first.empty()) where.push_back(std::filesystem::path(first) / std::filesystem::path(relative).filename());
  if (const auto s = shared_folder(); !s.empty()) where.push_back(s / relative);
  for (const auto& w : where) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(w, ec)) return w;
  }
  if (searched) {
    searched->clear();
    for (const auto& w : where) *searched += (searched->empty() ? "" : ", ") + w.string();
    if (where.empty()) *searched = "(no folder: /proc/self/exe unreadable and no folder given)";
  }
  return std::nullopt;
}

// A gnuplot string literal holding s exactly: single-quoted, a quote
// doubled. gnuplot's single-quoted strings expand nothing else. A line break
// would end the -e command, so a value holding one is refused (nullopt).
inline std::optional<std::string> gnuplot_string(const std::string& s) {
  if (s.find_first_of("\n\r") != std::string::npos) return std::nullopt;
  std::string q = "'";
  for (const char c : s) {
    q += c;
    if (c == '\'') q += '\'';
  }
  return q + "'";
}

// One variable handed to a script: a text value is quoted, a number is not.
struct gnuplot_variable {
  std::string name, value;
  bool text = true;
};

// Runs `gnuplot -e "NAME=VALUE; ..." SCRIPT` without a shell and waits.
// Returns an empty string on success, else why it failed (gnuplot missing,
// its exit status, a value that cannot be quoted).
inline std::string run_gnuplot(const std::vector<gnuplot_variable>& vars, const std::filesystem::path& script) {
  std::string assignments;
  for (const auto& v : vars) {
    std::string value = v.value;
    if (v.text) {
      const auto q = gnuplot_string(v.value);
      if (!q) return "the value of '" + v.name + "' holds a line break";
      value = *q;
    }
    assignments += v.name + "=" + value + "; ";
  }
  std::string prog = "gnuplot", e = "-e", path = script.string();
  std::vector<char*> argv = {prog.data()};
  if (!vars.empty()) {
    argv.push_back(e.data());
    argv.push_back(assignments.data());
  }
  argv.push_back(path.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv.data(), environ);
  if (err != 0) return std::string("gnuplot could not be started: ") + std::strerror(err);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return std::string("waiting for gnuplot: ") + std::strerror(errno);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return "gnuplot is not installed";
  return WIFEXITED(status) ? "gnuplot exited with status " + std::to_string(WEXITSTATUS(status))
                           : "gnuplot was stopped by signal " + std::to_string(WTERMSIG(status));
}

// Finds share/graindem/plots/NAME (or NAME in `folder`) and runs it; returns
// why not, or an empty string when the figure was made.
inline std::string plot_with(const std::string& name, const std::string& folder,
                             const std::vector<gnuplot_variable>& vars) {
  std::string searched;
  const auto script = find_shared_file("plots/" + name, folder, &searched);
  if (!script) return name + " was not found (looked in " + searched + "; give --plot-scripts DIR)";
  return run_gnuplot(vars, *script);
}

}  // namespace graindem_programs
