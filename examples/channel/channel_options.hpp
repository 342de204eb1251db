#pragma once
// The options shock, sweep and analyze share, on the programs' one command
// line (examples/common/command_line.hpp): the analysis's windows, arrival
// rule and measurement definitions, the sensor sampling, and the run's wave,
// step, threads and stop/resume. Each group is added before parsing and
// applied after it, so a preset (--measures) and the single choices that
// change one of its definitions combine the same way in any order, and a
// value left automatic ("scaled to the channel", "from the bed") stays out of
// --write-config and is decided again when the run is read back.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "../common/command_line.hpp"
#include "../common/checkpoint_schedule.hpp"
#include "shock_run.hpp"

namespace shock_example {

namespace cli_detail {
inline std::array<double, 2> pair_of(const std::vector<double>& v) { return {v.at(0), v.at(1)}; }
}  // namespace cli_detail

// --cw-window, --cp-window, --margin, --c0, --arrival, --baseline-samples,
// --arrival-signal, --keep-floor-row, --measures and the five single choices.
struct analysis_inputs {
  std::vector<double> cw_window, cp_window;
  double margin = 0, c0 = 0;
  std::size_t baseline_samples = 5;
  std::string arrival = "initial", arrival_signal = "force", measures = "paper";
  std::string bins, overlap, vm, maxima, fit;  // empty: as --measures says
  bool keep_floor_row = false;
  CLI::Option *margin_opt = nullptr, *c0_opt = nullptr;

  void add(graindem_programs::command_line& cli) {
    const std::string g = "Analysis";
    cli.list("--cw-window", cw_window, "y range [m] of the initial speed fit (default: the paper's, scaled)", "A,B", 2)
        ->group(g);
    cli.list("--cp-window", cp_window, "y range [m] of the propagating speed fit (default: the paper's, scaled)",
             "A,B", 2)
        ->group(g);
    margin_opt = cli.optional_number("--margin", margin, "margin near each end wall left out of Delta z "
                                                          "(default: a quarter of the length)", "m")
                     ->check(cli.non_negative)
                     ->group(g);
    c0_opt = cli.optional_number("--c0", c0, "sound speed for the Mach number (default: the acoustic prediction)",
                                 "m/s")
                 ->check(cli.positive)
                 ->group(g);
    cli.choice("--arrival", arrival, {"initial", "baseline", "front"},
               "a bin's arrival: the first maximum >= 10x its t = 0 value (initial, the paper's text), > 10x "
               "above its mean over the first --baseline-samples (baseline, the authors' MATLAB), or the time it "
               "first reaches 10x its t = 0 value, interpolated between samples (front, the leading edge)")
        ->group(g);
    cli.count("--baseline-samples", baseline_samples, "samples of the baseline rule's mean")
        ->check(CLI::Range(std::size_t(1), std::size_t(1000000)))
        ->group(g);
    cli.choice("--arrival-signal", arrival_signal, {"force", "force_y"},
               "the arrival's signal: a bin's mean |F| (force) or |mean F_y| (force_y, the authors')")
        ->group(g);
    cli.flag("--keep-floor-row", keep_floor_row, "keep the frozen floor sheet's row (z < 2R) in the depth means")
        ->group(g);
    cli.choice("--measures", measures, {"paper", "centre"},
               "the measurement's definitions: paper (particles wholly inside a bin, overlap per particle, "
               "|mean v|, maxima over the whole series, y fitted against t) or centre (graindem's first: every "
               "centre in a bin, overlap per contact, mean |v|, maxima after the arrival, t fitted against y)")
        ->group(g);
    auto one = [&](const char* flag, std::string& v, std::vector<std::string> words, const char* what) {
      graindem_programs::command_line::without_default(
          cli.choice(flag, v, std::move(words), std::string(what) + " (default: as --measures)"))
          ->group(g);
    };
    one("--bins", bins, {"inside", "centre"}, "a bin's particles: wholly inside it, or every centre in it");
    one("--overlap", overlap, {"particle", "contact"}, "overlap: per-particle means (none: 0), or per contact");
    one("--vm", vm, {"velocity", "speed"}, "v_m: |mean v| of a bin, or its mean |v|");
    one("--maxima", maxima, {"whole", "after-arrival"}, "delta_m and v_m: over the whole series, or from the arrival");
    one("--fit", fit, {"position", "time"}, "the speed fit: y against t, or t against y");
  }

  void apply(ga::shock_analysis_params& p) const {
    if (!cw_window.empty()) p.cw_window = cli_detail::pair_of(cw_window);
    if (!cp_window.empty()) p.cp_window = cli_detail::pair_of(cp_window);
    if (graindem_programs::command_line::given(margin_opt)) p.margin = margin;
    if (graindem_programs::command_line::given(c0_opt)) p.c0 = c0;
    p.arrival = arrival == "baseline" ? ga::arrival_rule::baseline
                : arrival == "front"  ? ga::arrival_rule::front
                                      : ga::arrival_rule::initial_sample;
    p.baseline_samples = baseline_samples;
    p.arrival_on_force_y = arrival_signal == "force_y";
    if (keep_floor_row) p.floor_sheet = -1;  // resolved to 0 where the floor is known
    p.measures = measures == "paper" ? ga::measure_choices{} : ga::centre_binned_measures();
    if (!bins.empty()) p.measures.wholly_inside = bins == "inside";
    if (!overlap.empty()) p.measures.overlap_per_particle = overlap == "particle";
    if (!vm.empty()) p.measures.speed_of_mean_velocity = vm == "velocity";
    if (!maxima.empty()) p.measures.whole_series = maxima == "whole";
    if (!fit.empty())
      p.measures.fit = fit == "position" ? ga::speed_fit_axis::position_on_time : ga::speed_fit_axis::time_on_position;
  }
};

// --fine-every, --fine-until, --coarse-every: given, they replace the
// paper's 1 ms / 10 ms sampling scaled to the channel length.
struct sampling_inputs {
  ga::sampling when{};
  CLI::Option *fine_every = nullptr, *fine_until = nullptr, *coarse_every = nullptr;

  void add(graindem_programs::command_line& cli) {
    const std::string g = "Sensors";
    const std::string scaled = " (default: the paper's 1 ms to 0.25 s, then 10 ms, finer in proportion to the "
                               "channel length)";
    fine_every = cli.optional_number("--fine-every", when.fine_every, "sampling interval early on" + scaled, "s")
                     ->check(cli.positive)
                     ->group(g);
    fine_until = cli.optional_number("--fine-until", when.fine_until, "end of the fine sampling", "s")
                     ->check(cli.non_negative)
                     ->group(g);
    coarse_every = cli.optional_number("--coarse-every", when.coarse_every, "sampling interval after it", "s")
                       ->check(cli.positive)
                       ->group(g);
  }
  bool given() const {
    using graindem_programs::command_line;
    return command_line::given(fine_every) || command_line::given(fine_until) || command_line::given(coarse_every);
  }
  void apply(shock_options& o) const {
    o.when = when;
    o.scale_sampling = !given();
  }
};

// The run options shock and sweep share.
struct run_inputs {
  std::string wave = "P";
  std::vector<int> grid_list;  // MPI: processes along x, y, z (empty: slabs along y)
  std::string bins_from = "floor";

  void add(graindem_programs::command_line& cli, shock_options& o) {
    const std::string g = "Run";
    cli.choice("--wave", wave, {"P", "S"}, "P (virtual piston) or S (virtual bender)")->group(g);
    cli.number("--duration", o.duration, "simulated time after the shock starts", "s")->check(cli.positive)->group(g);
    cli.number("--dt", o.dt, "the shock's time step (a bed prepared with another goes on with this one)", "s")
        ->check(cli.positive)
        ->group(g);
    cli.count("--threads", o.threads, "threads (0: all the machine's)")->group(g);
    cli.number("--relist-share", o.relist_share,
               "a neighbour rebuild lists again only the particles that moved while they are at most this share "
               "of the bed (0: every rebuild a full one); the same bits either way, faster where few grains move "
               "fast (a plough, a front); serial runs only")
        ->check(CLI::Range(0.0, 1.0))
        ->group(g);
    cli.choice("--bins-from", bins_from, {"floor", "grain-line"},
               "the sensor rows: up from the floor (graindem's), or down from the grain line in whole bins, the "
               "partial bin at the floor dropped (the authors' MATLAB; analyze/grain_line.hpp)")
        ->group(g);
    cli.flag("--zero-velocities", o.zero_velocities,
             "set every translational velocity to 0 and take one step before the wave (the authors' script)")
        ->group(g);
    cli.flag("--torsion-torque", o.torsion_torque,
             "the rolling spring resists twisting about the contact normal between grains too (LIGGGHTS "
             "torsionTorque on, the authors' scripts; not at the walls)")
        ->group(g);
    graindem_programs::command_line::without_default(
        cli.choice("--coulomb", o.coulomb, {"liggghts", "total_force"},
                   "the Coulomb limit: the tangential spring capped (liggghts, LIGGGHTS 3.8.0 and the paper's runs) "
                   "or the whole tangential force (total_force, the corrected limit) (default: the bed's, else "
                   "liggghts)"))
        ->group(g);
    cli.text("--pair-granular", o.pair_granular,
             "LAMMPS' granular models in place of the paper's stack, the words after `pair_coeff * *` (default: "
             "the bed's, if it was prepared with them)",
             "WORDS")
        ->group(g);
    cli.text("--wall-granular", o.wall_granular,
             "the walls' LAMMPS models, the words after `fix ID group wall/gran granular` (default: the bed's, else "
             "the grains' material and models)",
             "WORDS")
        ->group(g);
    cli.number("--frozen-floor-height", o.source.floor_height,
               "the frozen floor sheet is z below this (0: 2R, the paper's; the authors' script: 0.002)", "m")
        ->group(g);
    cli.flag("--floor-in-piston", o.source.floor_in_piston,
             "the frozen floor's particles inside the piston sheet get v_p too and plough on (the authors' "
             "script; docs/metre.md)")
        ->group(g);
    cli.optional_number("--stop-after", o.stop_after,
                        "stop after this much wall time with DIR/resume.gdck (continue with --resume)", "s")
        ->check(cli.positive)
        ->group(g);
    graindem_programs::add_checkpoint_options(cli, o.checkpoint_every, o.checkpoint_every_wall, "DIR/resume.gdck",
                                              "resume.previous.gdck; --resume continues from it after any stop",
                                              "after the start", g);
    cli.flag("--resume", o.resume,
             "continue a stopped run from its resume.gdck, or resume.previous.gdck where that one cannot be read "
             "(the same options)")
        ->group(g);
#if defined(GRAINDEM_EXAMPLE_MPI)
    cli.list("--grid", grid_list, "MPI processes along x, y and z (0,0,0: slabs along y)", "PX,PY,PZ", 3)->group(g);
#endif
  }
  void apply(shock_options& o) const {
    o.wave = wave[0];
    o.bins_from_grain_line = bins_from == "grain-line";
  }
  std::array<int, 3> grid() const {
    return grid_list.size() == 3 ? std::array<int, 3>{grid_list[0], grid_list[1], grid_list[2]}
                                 : std::array<int, 3>{0, 0, 0};
  }
};

}  // namespace shock_example
