#pragma once
// Stopping a program on a signal without losing its run. SIGTERM, SIGINT
// and SIGUSR1 (what a batch scheduler such as Slurm sends before its time
// limit, what Ctrl-C sends) are caught and remembered; the program asks
// stop_signal() between pieces of its work, finishes the piece it is in,
// writes its resumable checkpoint and ends with stopped_status(N), 128 + N,
// the status a shell gives a process ended by signal N. A second signal
// ends the process at once, as it would without this handler, for a user
// who will not wait for the checkpoint.
//
// The remembered signal is a process's one piece of global state: a signal
// handler can reach nothing else. It lives here, in the programs, not in
// the library.
#include <signal.h>

#include <csignal>
#include <stdexcept>
#include <string>

namespace graindem_programs {

namespace detail {
inline volatile std::sig_atomic_t received_stop_signal = 0;

extern "C" inline void on_stop_signal(int sig) {
  if (received_stop_signal != 0) {
    // the second one: the default action (async-signal-safe: signal and raise)
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  received_stop_signal = sig;
}
}  // namespace detail

// The signals that stop a run with its checkpoint.
inline constexpr int stop_signals[] = {SIGTERM, SIGINT, SIGUSR1};

// Installs the handler for each of stop_signals (SA_RESTART: a read or
// write in progress is resumed, not failed).
inline void catch_stop_signals() {
  struct sigaction a {};
  a.sa_handler = detail::on_stop_signal;
  // each handler runs with the others blocked, so of two signals arriving
  // together one is the first and the other the second
  sigemptyset(&a.sa_mask);
  for (const int s : stop_signals) sigaddset(&a.sa_mask, s);
  a.sa_flags = SA_RESTART;
  for (const int s : stop_signals) sigaction(s, &a, nullptr);
}

// The signal received since catch_stop_signals(), or 0.
inline int stop_signal() { return int(detail::received_stop_signal); }

// The exit status of a run stopped by signal `sig`.
inline int stopped_status(int sig) { return 128 + sig; }

inline std::string signal_name(int sig) {
  switch (sig) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGUSR1: return "SIGUSR1";
    default: return "signal " + std::to_string(sig);
  }
}

// "stopped by signal 15 (SIGTERM)": how run.log ends such a run.
inline std::string stopped_text(int sig) {
  return "stopped by signal " + std::to_string(sig) + " (" + signal_name(sig) + ")";
}

// Thrown where a stop signal arrives in a stage that has no resumable
// point (a dump's re-settling, tapping): the program ends with
// stopped_status(signal), saying what is kept and how to start again.
struct stopped_by_signal : std::runtime_error {
  int signal;
  stopped_by_signal(int sig, const std::string& what) : std::runtime_error(stopped_text(sig) + ": " + what), signal(sig) {}
};

}  // namespace graindem_programs
