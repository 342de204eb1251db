// shock: a single P or S wave through a prepared bed, as in the seed paper.
// The bed's end sheet 0 <= y < 2R is given v_p along +y (P, virtual piston)
// or follows z0 + A sin(2 pi f t) for one period, A = v_p / (2 pi f) (S,
// virtual bender); the floor sheet 0 <= z < 2R is frozen first. In-situ
// sensors (0.5 cm yz bins, 0.5 cm surface columns) record the run, which is
// then analysed: arrival times, c_w and c_p per depth, delta_m, v_m, the
// at-rest surface dilation Delta z, and the theory beside them.
//
// usage: shock --bed BED.gdck|BED.dump [--out DIR] [--wave P|S] [--speed V]
//              [--variant full|strip|top|bottom] [--both-ends] [--no-frozen-floor] [--floor-in-piston]
//              [--half-depth M] [--frequency HZ] [--duration S] [--resettle S] [--resettle-threshold N]
//              [--zero-velocities] [--torsion-torque]
//              [--length M] [--width M] [--height M] [--threads T] [--dt S]
//              [--max-overlap F] [--guard-every N]
//              [--fine-every S --fine-until S --coarse-every S]
//              [--cw-window A,B] [--cp-window A,B] [--margin M] [--c0 V]
//              [--arrival initial|baseline] [--baseline-samples N] [--arrival-signal force|force_y]
//              [--keep-floor-row] [--measures paper|centre] [--bins inside|centre]
//              [--overlap particle|contact] [--vm velocity|speed] [--maxima whole|after-arrival]
//              [--fit position|time]
//              [--dump-at T1,T2,...] [--vtk] [--tracers ID1,ID2,...] [--no-plot]
//              [--expect-acoustic TOL] [--expect-dz-above MM] [--expect-dz-below MM]
//              [--stop-after WALL_SECONDS] [--checkpoint-every S] [--checkpoint-every-wall S] [--resume]
// (--help lists every option with its unit and default; --config FILE and
// --write-config FILE read and write them as TOML, examples/common/command_line.hpp)
// --dt is the shock's step (the paper's 1e-6 s by default); a checkpoint
// prepared with another step is loaded with its own and goes on with this
// one. --stop-after ends the run after that much wall time with
// DIR/resume.gdck; the same command with --resume continues it (the sensor
// record is cut back to the checkpoint and appended to), and the finished
// run equals an unbroken one bit for bit. SIGTERM, SIGINT and SIGUSR1 (a
// scheduler's stop) do the same within 1 ms of simulated time and end with
// status 128 + N (a second signal ends it at once); a signal while a dump is
// re-settled ends the run with nothing kept (that stage has no resumable
// point). --checkpoint-every S (simulated, after the start) and
// --checkpoint-every-wall S write resume.gdck and go on, the one before kept
// as resume.previous.gdck, which --resume takes where resume.gdck cannot be
// read. The run stops, leaving DIR/stopped.gdck, if a contact overlaps by more than
// --max-overlap (0.3) of the radius, checked every --guard-every (1000) steps. A dump (no contact history) is settled first as prepare
// settles (velocities zeroed every 25 ms) until the mean net force per
// particle is below --resettle-threshold (1e-11 N) or for at most --resettle
// (1) seconds; the report gives the bed's mean net force when the wave starts.
// --floor-in-piston gives the frozen floor's particles inside the piston sheet
// v_p too, which they keep, force-free, ploughing along the floor until they
// leave through the far wall: what the authors' LIGGGHTS script does (fix
// freeze zeroes force, not velocity; docs/metre.md measures its effect).
// --zero-velocities sets every translational velocity to 0 and takes one
// step before the wave, as the authors' shock script does.
// --torsion-torque has the rolling spring resist twisting about the contact
// normal between grains too (LIGGGHTS `torsionTorque on` in the pair style,
// as the authors' scripts; not at the walls). The
// sampling defaults to the paper's 1 ms / 10 ms for 2 m, finer in proportion
// to the channel length (give --fine-every to set it yourself).
// writes DIR/sensors.gdsn (the sensor record, docs/sensors.md), arrivals.csv,
// depth.csv, profile.csv, dilation.csv, height_vs_time.csv, summary.csv, report.txt, final.gdck,
// shock.png, and dump_T.dump (.vtk) at the --dump-at times.
// --arrival picks each bin's arrival as the first maximum of its mean force
// at >= 10x its t = 0 value (initial, the default) or > 10x above its mean
// over the first --baseline-samples (5) samples (baseline, the authors'
// MATLAB), of the bin's mean |F| or, with --arrival-signal force_y, of
// |mean F_y| (the authors'); c_w and c_p are means over the depths whose fit kept >= 5 points
// with an error within 25 %, and "unreliable" with fewer than 3 such depths.
// The row of the frozen floor sheet (z < 2R) is left out of the depth means
// unless --keep-floor-row is given (docs/metre.md says why).
// The measurement follows the paper's definitions by default (--measures
// paper): a bin's means are over the particles wholly inside it, overlaps
// per particle (a particle without contact counting 0), v_m from |mean v|,
// delta_m and v_m the maxima over the whole series, the speed the slope of
// position fitted against time. --measures centre gives graindem's first
// definitions (every centre in a bin, overlap per contact, mean |v|, maxima
// after the arrival, time fitted against position); --bins, --overlap,
// --vm, --maxima and --fit then change one each (docs/metre.md compares them).
// The --expect options make the exit status 3 (for tests) unless c_w is
// within TOL (a fraction) of the acoustic prediction (sqrt(3)/2) c0(delta0),
// or Delta z, two standard errors to the safe side, is above / below MM.
//        shock --compare DIR_A DIR_B [TOLERANCE [COLUMNS]]
// compares two runs' summary.csv: exit 1 unless their particle counts are
// equal and the COLUMNS (comma-separated; phi0_pct,delta0_um,cw_mean,cp_mean
// by default) agree to TOLERANCE (relative, 1e-6 by default).
//
// mpi_shock is this program built with MPI: `mpirun -np P mpi_shock ...`
// takes the same options and --grid PX,PY,PZ (processes along x, y and z;
// slabs along y by default); process 0 writes every file.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "channel_options.hpp"
#include "../common/gnuplot.hpp"
#include "../common/run_log.hpp"
#include "cli.hpp"
#include "program_main.hpp"
#include "shock_run.hpp"

namespace {
const char* const program = "shock";

using shock_example::read_summary;
using shock_example::summary;

// Exit status 0 when the two runs' columns agree to `tolerance` (relative;
// two nan agree) and their particle counts are equal.
int compare(const std::string& a, const std::string& b, double tolerance, const std::vector<std::string>& columns) {
  const summary x = read_summary(a), y = read_summary(b);
  bool same = x["particles"] == y["particles"];
  std::printf("%.0f and %.0f particles", x["particles"], y["particles"]);
  for (const std::string& name : columns) {
    const double u = x[name], v = y[name];
    const double apart = std::isnan(u) && std::isnan(v) ? 0.0 : std::fabs(u - v) / std::fabs(u);
    same = same && apart <= tolerance;
    std::printf(", %s %.6g and %.6g (%.2g apart)", name.c_str(), u, v, apart);
  }
  std::printf("\n");
  return same ? 0 : 1;
}

using channel_example::is_root;

int shock_program(int argc, char** argv) {
  shock_example::shock_options o;
  bool no_plot = false, quiet = false;
  std::string plot_scripts;
  double expect_acoustic = 0, expect_dz_above = std::nan(""), expect_dz_below = std::nan("");
  graindem_programs::command_line cli(
      program,
      "A single P or S wave through a prepared bed, as in the seed paper: the end sheet 0 <= y < 2R is given v_p "
      "along +y (P, virtual piston) or follows one period of z0 + A sin(2 pi f t) (S, virtual bender), the floor "
      "sheet 0 <= z < 2R frozen first; in-situ sensors record the run, which is analysed (c_w and c_p per "
      "depth, delta_m, v_m, the at-rest dilation Delta z, the theory beside them). Writes DIR/sensors.gdsn, "
      "arrivals.csv, depth.csv, profile.csv, dilation.csv, height_vs_time.csv, summary.csv, report.txt, "
      "final.gdck, shock.png. shock --compare DIR_A DIR_B [TOLERANCE [COLUMNS]] compares two runs' summaries.");
  cli.set_root(is_root());
  const std::string b = "Bed and source", c = "Channel (0: from the bed)", d = "Outputs", t = "Tests";
  cli.text("--bed", o.bed, "the bed: a prepare checkpoint (bed.gdck) or a dump of a settled bed", "FILE")
      ->required()
      ->check(CLI::ExistingFile)
      ->group(b);
  cli.text("--out", o.out, "folder for the outputs", "DIR")->group(d);
  cli.number("--speed", o.source.speed, "v_p: the piston's speed, or the bender's peak v_z", "m/s")
      ->check(cli.positive)
      ->group(b);
  std::string variant = "full";
  cli.choice("--variant", variant, {"full", "strip", "top", "bottom"},
             "which part of the end sheet moves: all of it, a thin strip (|x| < 2R), the top or the bottom half")
      ->group(b);
  bool both_ends = false, no_frozen_floor = false;
  cli.flag("--both-ends", both_ends, "a source at each end wall")->group(b);
  cli.flag("--no-frozen-floor", no_frozen_floor, "leave the floor sheet free")->group(b);
  cli.number("--half-depth", o.source.half_depth, "the top and bottom halves' depth (--variant top|bottom)", "m")
          ->check(cli.positive)
          ->group(b);
  cli.number("--frequency", o.frequency, "the bender's frequency (S waves)", "Hz")->check(cli.positive)->group(b);
  cli.number("--resettle", o.resettle, "a dump (no contact history) settles for at most this long", "s")
      ->check(cli.non_negative)
      ->group(b);
  cli.number("--resettle-threshold", o.resettle_threshold, "... or until the mean net force per particle is below",
             "N")
      ->check(cli.positive)
      ->group(b);
  cli.number("--resettle-dt", o.resettle_dt,
             "the re-settling's time step (prepare's; 0: the shock's --dt, as before this option)", "s")
      ->check(cli.non_negative)
      ->group(b);
  cli.optional_number("--length", o.length, "channel length along y", "m")->check(cli.positive)->group(c);
  cli.optional_number("--width", o.width, "periodic width along x", "m")->check(cli.positive)->group(c);
  cli.optional_number("--height", o.height, "fill height", "m")->check(cli.positive)->group(c);
  cli.number("--max-overlap", o.max_overlap, "stop (DIR/stopped.gdck) if a contact overlaps by more than this "
                                             "fraction of the radius")
      ->check(cli.positive)
      ->group(c);
  cli.count("--guard-every", o.guard_every, "steps between the overlap checks")->check(CLI::Range(1L, 1000000000L))
      ->group(c);
  shock_example::run_inputs run;
  run.add(cli, o);
  // (shock's own: a sweep's runs go to their --duration)
  cli.optional_number("--pause-at", o.pause_at,
                      "stop at this simulated time after the shock start with DIR/resume.gdck (not part of the "
                      "run's options: --resume goes on toward --duration)",
                      "s")
      ->check(cli.positive)
      ->group("Run");
  cli.flag("--profile", o.profile,
           "time each part of the step and report it per step at the end of the piece (stdout and run.log): the "
           "first pass, the rebuild, the pair search, evaluation and sums, the walls; and the rest of the wall "
           "time (not part of the run's options)")
      ->group("Run");
  shock_example::sampling_inputs sampling;
  sampling.add(cli);
  shock_example::analysis_inputs analysis;
  analysis.add(cli);
  // the material and gravity of the run: the bed's unless given
  channel_example::world_inputs world(channel_example::world_use::recorded_bed);
  world.add(cli);
  cli.list("--dump-at", o.dump_at, "times after the start for full dumps (LAMMPS text, and ParaView with --vtk)",
           "T1,T2,...")
      ->group(d);
  cli.flag("--gzip-dumps", o.gzip_dumps, "write the --dump-at dumps gzip-compressed (dump_T.dump.gz; OVITO, LAMMPS' "
                                         "tools and continue_dump read them)")
      ->group(d);
  cli.flag("--vtk", o.vtk, "ParaView files beside the dumps: each a .vtp frame of frames.pvd, with the walls and the "
                           "source sheet")
      ->group(d);
  cli.list("--tracers", o.tracer_ids, "particle ids whose paths are written", "ID1,ID2,...")->group(d);
  cli.flag("--no-plot", no_plot, "no gnuplot figure")->group(d);
  cli.text("--plot-scripts", plot_scripts,
           "folder holding plot_shock.gp (default: share/graindem/plots beside the program's folder)", "DIR")
      ->group(d);
  cli.flag("--quiet", quiet, "no progress line (the report and the output files are written as always)")->group(d);
  cli.optional_number("--expect-acoustic", expect_acoustic,
                      "exit status 3 unless c_w is within this fraction of (sqrt(3)/2) c0(delta0)")
      ->check(cli.positive)
      ->group(t);
  cli.optional_number("--expect-dz-above", expect_dz_above, "exit status 3 unless Delta z (two standard errors to "
                                                            "the safe side) is above", "mm")
      ->group(t);
  cli.optional_number("--expect-dz-below", expect_dz_below, "... or below", "mm")->group(t);
  if (const auto done = cli.parse(argc, argv, "shock --bed BED.gdck")) return *done;
  run.apply(o);
  o.progress = !quiet;
  sampling.apply(o);
  analysis.apply(o.analysis);
  o.world_overrides = world.overrides();
  o.provenance = cli.provenance();
  namespace w = graindem::wave;
  o.source.sheet = variant == "strip" ? w::extent::thin_strip
                   : variant == "top" ? w::extent::top_half
                   : variant == "bottom" ? w::extent::bottom_half
                                         : w::extent::full;
  if (both_ends) o.source.where = w::ends::both;
  // an option that cannot act in this run is refused, not left unused (for an
  // option with a default: another value than it, since a file written by
  // --write-config holds every default)
  const shock_example::shock_options defaults;
  auto text = [](double v) {
    std::ostringstream t;
    t << v;
    return t.str();
  };
  for (const double at : o.dump_at)
    if (at > o.duration)
      channel_cli::usage(program, "--dump-at " + text(at) + " s is past the run's end (--duration " + text(o.duration) +
                                      " s): that dump would never be written");
  if (o.wave == 'P' && o.frequency != defaults.frequency)
    channel_cli::usage(program, "--frequency sets the bender's period (an S wave); the piston of a P wave has none");
  if (o.source.half_depth != defaults.source.half_depth && variant != "top" && variant != "bottom")
    channel_cli::usage(program, "--half-depth sets the depth of the top and bottom halves (--variant top or bottom); "
                                "--variant " + variant + " has none");
  if (o.pause_at > 0 && o.pause_at >= o.duration)
    channel_cli::usage(program, "--pause-at " + text(o.pause_at) + " s is not before the run's end (--duration " +
                                    text(o.duration) + " s): it would never pause");
  if (const std::string why = shock_example::unused_option(o); !why.empty()) channel_cli::usage(program, why);
  o.source.freeze_floor = !no_frozen_floor;
  if (!o.source.freeze_floor && (o.source.floor_in_piston || o.source.floor_height != defaults.source.floor_height))
    channel_cli::usage(program, std::string(o.source.floor_in_piston ? "--floor-in-piston" : "--frozen-floor-height") +
                                    " concerns the frozen floor; --no-frozen-floor leaves the floor free");
  if (shock_example::ends_with(o.bed, ".gdck") && (o.resettle != defaults.resettle || o.resettle_threshold != defaults.resettle_threshold ||
                                    o.resettle_dt != defaults.resettle_dt))
    channel_cli::usage(program, "--resettle, --resettle-threshold and --resettle-dt settle a dump (no contact history); "
                                "the checkpoint " + o.bed + " is taken as it is");
  if (o.gzip_dumps && o.dump_at.empty())
    channel_cli::usage(program, "--gzip-dumps compresses the --dump-at dumps; no --dump-at is given");
  if (!plot_scripts.empty() && no_plot)
    channel_cli::usage(program, "--plot-scripts is where the figure's script is found; --no-plot makes no figure");
  const bool plot = !no_plot;
#if defined(GRAINDEM_EXAMPLE_MPI)
  const std::array<int, 3> grid = run.grid();
#endif
  std::optional<graindem_programs::run_log> log;
  graindem_programs::open_run_log(log, is_root(), o.out, argc, argv, graindem_programs::version_text(program));
  if (const std::string n = graindem_programs::threads_note(o.threads); !n.empty() && is_root()) {
    std::fprintf(stderr, "shock: %s\n", n.c_str());
    log->note(n);
  }

#if defined(GRAINDEM_EXAMPLE_MPI)
  const shock_example::shock_outcome r =
      shock_example::run_shock(o, graindem::mpi_slabs(MPI_COMM_WORLD, {.grid = grid}));
#else
  const shock_example::shock_outcome r = shock_example::run_shock(o);
#endif
  if (!is_root()) return 0;
  log->note("stepping: " + graindem_programs::throughput_text(r.work, r.wall) + " (every piece so far)");
  if (r.piece_steps > 0)
    log->note("neighbour lists: " + std::to_string(r.piece_rebuilds) + " rebuilds in this piece's " +
              std::to_string(r.piece_steps) + " steps (one every " +
              std::to_string(r.piece_rebuilds ? r.piece_steps / std::int64_t(r.piece_rebuilds) : r.piece_steps) +
              " steps), " + std::to_string(r.piece_relists) + " of them listing again only the particles that moved");
  if (o.profile && r.profile.steps > 0) {
    // where this piece's wall time went, per step (thread 0's parts of the pair loop)
    const graindem::step_profile& pr = r.profile;
    const double per = 1e3 / double(pr.steps);
    char line[640];
    std::snprintf(line, sizeof line,
                  "step profile (ms per step over this piece's %lld steps): first pass %.3f, rebuild check %.3f, "
                  "rebuild %.3f, pair forces %.3f (search %.3f, evaluation %.3f, sums %.3f), walls, gravity and "
                  "the second half kick %.3f; the step %.3f of the piece's %.3f, the rest (sensors, dumps, "
                  "checkpoints, progress) %.3f",
                  static_cast<long long>(pr.steps), pr.integration * per, pr.rebuild_check * per, pr.rebuild * per,
                  pr.pair_forces * per, pr.contact_search * per, pr.contact_evaluation * per,
                  pr.contact_sums * per, pr.external_forces * per, pr.total() * per, r.piece_wall * per,
                  (r.piece_wall - pr.total()) * per);
    std::printf("shock: %s\n", line);
    log->note(line);
  }
  if (r.stopped) {
    char at[96];
    std::snprintf(at, sizeof at, "at t = %.6g s (--pause-at)", r.paused_at);
    if (r.signal) std::snprintf(at, sizeof at, "by signal %d (%s) at t = %.6g s", r.signal,
                                graindem_programs::signal_name(r.signal).c_str(), r.paused_at);
    const std::string why = r.paused || r.signal ? at : "at the wall-time budget";
    std::printf("shock: stopped %s after %.0f s of wall time, %.1f %% of the run, with %s; continue with the same "
                "options and --resume\n",
                why.c_str(), r.wall, 100 * r.progress_fraction, r.resume_path.c_str());
    log->note("stopped " + why + ", " + std::to_string(100 * r.progress_fraction) + " % of the run; " +
              "continue with the same options and --resume");
    if (r.signal) {
      const int status = graindem_programs::stopped_status(r.signal);
      log->finish(graindem_programs::stopped_text(r.signal), status);
      return status;
    }
    log->finish(0);
    return 0;
  }
  if (r.checkpoints_written)
    log->note(std::to_string(r.checkpoints_written) + " periodic checkpoints written in this piece (removed at the end)");
  const std::string report = shock_example::write_results(r, o, o.out);
  std::fputs(report.c_str(), stdout);
  std::printf("  files: %s/{sensors.gdsn,arrivals.csv,depth.csv,profile.csv,dilation.csv,height_vs_time.csv,summary.csv,report.txt,"
              "final.gdck%s}\n",
              o.out.c_str(), plot ? ",shock.png" : "");
  if (plot) {
    char title[160];
    std::snprintf(title, sizeof title, "%c wave, v_p = %g m/s, phi0 = %.1f %%", o.wave, o.source.speed,
                  100 * r.bed.phi);
    const std::string why = graindem_programs::plot_with(
        "plot_shock.gp", plot_scripts,
        {{"dir", o.out}, {"title", title}, {"margin", std::to_string(r.result.params.margin), false},
         {"length", std::to_string(r.bed.length), false}});
    if (!why.empty()) std::fprintf(stderr, "shock: no figure: %s; the CSV files are written\n", why.c_str());
    log->note(why.empty() ? "figure: shock.png" : "no figure: " + why);
  }
  log->note(shock_example::results_note(r.result));
  int status = 0;
  const graindem::analyze::shock_result& res = r.result;
  if (expect_acoustic > 0) {
    const double off = res.cw.mean / res.c0_predicted - 1;
    std::printf("c_w = %.3f m/s against (sqrt(3)/2) c0(delta0) = %.3f m/s: %+.1f %% (tolerance %.1f %%)\n", res.cw.mean,
                res.c0_predicted, 100 * off, 100 * expect_acoustic);
    if (!(std::fabs(off) <= expect_acoustic)) status = 3;
  }
  // Delta z against a bound, with its standard error over the columns
  const double dz_mm = 1e3 * res.dz.mean, se_mm = 1e3 * res.dz.sigma / std::sqrt(double(std::max<std::size_t>(1, res.dz.columns)));
  if (std::isfinite(expect_dz_above)) {
    std::printf("Delta z = %.4f +- %.4f mm (standard error) against > %.4f mm\n", dz_mm, se_mm, expect_dz_above);
    if (!(dz_mm - 2 * se_mm > expect_dz_above)) status = 3;
  }
  if (std::isfinite(expect_dz_below)) {
    std::printf("Delta z = %.4f +- %.4f mm (standard error) against < %.4f mm\n", dz_mm, se_mm, expect_dz_below);
    if (!(dz_mm + 2 * se_mm < expect_dz_below)) status = 3;
  }
  if (r.lost > 0) {
    std::fprintf(stderr, "shock: %zu particles left the channel during the run (see final.gdck)\n", r.lost);
    log->note(std::to_string(r.lost) + " particles left the channel during the run (see final.gdck)");
    status = 4;
  }
  log->finish(status);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && argc <= 6 && std::string(argv[1]) == "--compare") {
    try {
      return compare(argv[2], argv[3], argc >= 5 ? channel_cli::to_number(program, "--compare", argv[4]) : 1e-6,
                     channel_cli::split(argc == 6 ? argv[5] : "phi0_pct,delta0_um,cw_mean,cp_mean"));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  return channel_example::run_main(argc, argv, shock_program);
}
