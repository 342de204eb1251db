#pragma once
// A progress line for long runs: stage, bar, simulated time, the throughput
// in particle-steps per second and the estimated time left. On a terminal it
// is redrawn in place at most twice a second; into a file (a Slurm or nohup
// log) carriage returns would pile up, so there it writes a plain line every
// 5 % of the run or every minute, whichever comes first. It writes to the
// stream it is given, or nowhere when given none (--quiet, or the processes
// of a distributed run other than 0).
// The work is the caller's: in a distributed run the particle-steps of the
// whole bed (simulation::total_count()), so the throughput is the run's.
// A run resumed part-way gives the fraction it starts from, so the time left
// is estimated from this piece's own pace rather than from the whole run's
// fraction over this piece's wall time.
#include <chrono>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace graindem::io {

// How the line is drawn: redrawn in place (a terminal), as plain lines (a
// file or pipe), or as the stream is (a terminal or not).
enum class progress_style { automatic, redraw, lines };

class progress_bar {
 public:
  explicit progress_bar(std::string stage, std::FILE* out = stderr, double start_fraction = 0,
                        progress_style style = progress_style::automatic)
      : stage_(std::move(stage)),
        out_(out),
        start_fraction_(clamp(start_fraction)),
        redraw_(style == progress_style::redraw ||
                (style == progress_style::automatic && out && isatty(fileno(out)))),
        start_(clock::now()),
        last_(start_ - std::chrono::seconds(1)),
        last_fraction_(start_fraction_) {}

  bool redraws() const { return redraw_; }
  // A few words drawn after the numbers from the next line on: a stage's
  // criterion and where it stands ("mean |f| 3.2e-10 N, to reach 1e-11 N").
  void set_detail(std::string detail) { detail_ = std::move(detail); }

  // fraction in [0, 1]; work = particle-steps done so far in this stage.
  void update(double fraction, double sim_time, double work, bool force = false) {
    if (!out_) return;
    const auto now = clock::now();
    if (redraw_) {
      if (!force && now - last_ < std::chrono::milliseconds(500)) return;
    } else if (!force && now - last_ < std::chrono::seconds(60) && clamp(fraction) < last_fraction_ + 0.05) {
      return;
    }
    last_ = now;
    last_fraction_ = clamp(fraction);
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double f = clamp(fraction), piece = f - start_fraction_;
    const int width = 30, filled = int(f * width + 0.5);
    std::string bar(std::size_t(filled), '#');
    bar.append(std::size_t(width - filled), '.');
    const bool known = piece > 1e-6;
    const double eta = known ? wall * (1 - f) / piece : 0;
    std::fprintf(out_, "%s%-10s [%s] %5.1f%%  t = %.4f s  %6.2f M particle-steps/s  elapsed %s  left %s%s%s%s",
                 redraw_ ? "\r" : "", stage_.c_str(), bar.c_str(), 100 * f, sim_time,
                 wall > 0 ? work / wall / 1e6 : 0.0, hms(wall).c_str(), known || f >= 1 ? hms(eta).c_str() : "?",
                 detail_.empty() ? "" : "  ", detail_.c_str(), redraw_ ? "   " : "\n");
    std::fflush(out_);
  }
  void finish(double sim_time, double work) { stop(1, sim_time, work); }
  // The last line of a run that stops part-way (a wall-time budget), drawn at
  // the fraction it reached.
  void stop(double fraction, double sim_time, double work) {
    update(fraction, sim_time, work, true);
    if (out_ && redraw_) std::fprintf(out_, "\n");
  }
  double elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

  static std::string hms(double s) {
    char b[32];
    const long t = long(s + 0.5);
    if (t >= 3600) std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    else std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
    return b;
  }

 private:
  using clock = std::chrono::steady_clock;
  static double clamp(double f) { return f < 0 ? 0 : (f > 1 ? 1 : f); }
  std::string stage_, detail_;
  std::FILE* out_;
  double start_fraction_;
  bool redraw_;
  clock::time_point start_, last_;
  double last_fraction_;
};

}  // namespace graindem::io
