#pragma once
// The log a program leaves beside its outputs (DIR/run.log): the command as
// it was typed (each argument quoted for a POSIX shell where it needs it, so
// the line can be pasted back), the program's version and commit, the
// working folder, the host, when it started, the lines the program notes on
// the way (stages, throughput), and when it ended with its exit status, wall
// and CPU time and peak memory. A resumed run appends its piece to the same
// file, so the log of a run made in pieces tells every piece. The options a
// run used, in full, are beside it in run.toml.
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include "stop_signals.hpp"

namespace graindem_programs {

// One argument as a POSIX shell reads it back: unchanged when it holds only
// safe characters, else single-quoted with each ' written as '\''.
inline std::string shell_quoted(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789@%+=:,./-_") ==
                        std::string::npos)
    return a;
  std::string q = "'";
  for (const char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// "W particle-steps in T s of wall time, R million particle-steps/s": the
// throughput line of every program's log.
inline std::string throughput_text(double work, double wall) {
  char b[160];
  std::snprintf(b, sizeof b, "%.4g particle-steps in %.1f s of wall time, %.2f million particle-steps/s", work, wall,
                wall > 0 ? work / wall / 1e6 : 0.0);
  return b;
}

// A line for the log and the error output when more threads are asked for
// than the machine has (they would share its cores), else empty.
inline std::string threads_note(int threads) {
  const unsigned have = std::thread::hardware_concurrency();
  if (threads <= 0 || have == 0 || unsigned(threads) <= have) return {};
  return "--threads " + std::to_string(threads) + " on a machine with " + std::to_string(have) +
         " hardware threads: the threads share its cores, and the run is no faster for the extra ones";
}

inline std::string typed_command(int argc, char** argv) {
  std::string s;
  for (int k = 0; k < argc; ++k) s += (k ? " " : "") + shell_quoted(argv[k]);
  return s;
}

class run_log {
 public:
  // Opens (appending) `file`; `command` as typed_command gives it, `made_by`
  // the program's version line. A log that cannot be written is said once on
  // stderr and the run goes on: the log must not cost a run its results.
  run_log(const std::filesystem::path& file, const std::string& command, const std::string& made_by)
      : start_(clock::now()), exceptions_(std::uncaught_exceptions()) {
    const bool before = std::filesystem::exists(file);
    out_.open(file, std::ios::app);
    if (!out_) {
      std::fprintf(stderr, "note: cannot write the run log '%s'; the run goes on\n", file.string().c_str());
      return;
    }
    char host[256] = "unknown";
    gethostname(host, sizeof host - 1);
    std::error_code ec;
    const auto cwd = std::filesystem::current_path(ec);
    if (before) out_ << "\n";
    out_ << (before ? "# the same run, resumed (a further piece)\n" : "# run log: the command, what made it, where the time went\n")
         << "command: " << command << "\n"
         << "program: " << made_by << "\n"
         << "working folder: " << (ec ? std::string("unknown") : cwd.string()) << "\n"
         << "host: " << host << ", " << std::thread::hardware_concurrency() << " hardware threads\n"
         << "started: " << utc_now() << "\n";
    out_.flush();
  }
  run_log(const run_log&) = delete;
  run_log& operator=(const run_log&) = delete;
  ~run_log() {
    // left without finish(): an error is on its way out (run_main prints it)
    if (!finished_)
      finish(std::uncaught_exceptions() <= exceptions_ ? "ended without an exit status"
             : stop_signal() ? stopped_text(stop_signal()) + " in a stage without a resumable point (the program's error output says what was kept)"
                             : "stopped by an error (the program's error output says which)");
  }

  // A line, stamped with the wall time since the start.
  void note(const std::string& line) {
    if (!out_) return;
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "[%9.1f s] ", elapsed());
    out_ << stamp << line << "\n";
    out_.flush();
  }
  void finish(int status) { finish("exit status " + std::to_string(status)); }
  // Ended with `how` said first ("stopped by signal 15 (SIGTERM)"), then the status.
  void finish(const std::string& how, int status) { finish(how + ", exit status " + std::to_string(status)); }

 private:
  using clock = std::chrono::steady_clock;
  double elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }
  static std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char b[32];
    std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return b;
  }
  void finish(const std::string& how) {
    finished_ = true;
    if (!out_) return;
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const double user = double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec);
    const double sys = double(u.ru_stime.tv_sec) + 1e-6 * double(u.ru_stime.tv_usec);
    char b[256];
    std::snprintf(b, sizeof b, "wall %.1f s, CPU %.1f s (user %.1f, system %.1f), peak memory %.1f MiB", elapsed(),
                  user + sys, user, sys, double(u.ru_maxrss) / 1024.0);
    out_ << "ended: " << utc_now() << ", " << how << "; " << b << "\n";
    out_.flush();
  }

  std::ofstream out_;
  clock::time_point start_;
  int exceptions_;
  bool finished_ = false;
};

}  // namespace graindem_programs

namespace graindem_programs {

// Opens DIR/run.log into `log` for a program writing into DIR (created
// here), or leaves it empty on a process that writes no files (a distributed
// run's processes other than 0).
inline void open_run_log(std::optional<run_log>& log, bool writes, const std::filesystem::path& dir, int argc,
                         char** argv, const std::string& made_by) {
  if (!writes) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // a folder that cannot be made: the run says so itself
  log.emplace(dir / "run.log", typed_command(argc, argv), made_by);
}

}  // namespace graindem_programs
