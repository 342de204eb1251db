// analyze: the shock analysis of a recorded run, graindem's or LIGGGHTS'.
// Reads a sensor record (shock's sensors.gdsn) or a series of LAMMPS/
// LIGGGHTS dump files of a shock run (frames with id radius mass x y z vx vy
// vz fx fy fz, and c_stress[1..6] for the stress), and writes the same CSVs,
// report and plot as shock. Analysis options change what shock computed.
//
// usage: analyze --record sensors.gdsn | --dumps a.dump[,b.dump,...]
//                [--out DIR] [--length M] [--width M] [--height M] [--dt S] [--start-step N]
//                [--cw-window A,B] [--cp-window A,B] [--margin M] [--c0 V] [--phi PERCENT]
//                [--arrival initial|baseline] [--baseline-samples N] [--keep-floor-row] [--no-frozen-floor]
//                [--measures paper|centre] [--bins inside|centre] [--overlap particle|contact]
//                [--vm velocity|speed] [--maxima whole|after-arrival] [--fit position|time] [--choices]
//                [--wave P|S] [--speed V] [--density RHO] [--keep-complete] [--no-plot]
//                [--pair-dumps a.local[,...]] [--bins-from floor|grain-line]
// (--help lists every option with its unit and default; --config FILE and
// --write-config FILE read and write them as TOML, examples/common/command_line.hpp)
// For dumps: the channel length and width come from the box (y and x), the
// fill height from the surface columns unless given; --dt is the run's time
// step (1e-6 s), --start-step the step at which the source moved (default:
// the first frame's); --density is for frames without mass or density
// columns; --pair-dumps gives the contacts' overlaps as LIGGGHTS computed
// them (a dump local per frame), which 6-digit frames cannot give, and
// --bins-from grain-line counts the rows down from the grain line as the
// authors' MATLAB does. --keep-complete reads a record whose last sample was
// cut short (a run that stopped while writing). --choices also analyses the
// record under each definition the analysis offers (one changed at a time)
// and writes the table to DIR/choices.md and choices.csv.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "channel_options.hpp"
#include "../common/gnuplot.hpp"
#include "../common/output_file.hpp"
#include "../common/run_log.hpp"
#include "cli.hpp"
#include "shock_run.hpp"

namespace {
const char* const program = "analyze";
}  // namespace

int main(int argc, char** argv) try {
  namespace ga = graindem::analyze;
  std::string record, out = "out/analyze";
  std::vector<std::string> dumps;
  double length = 0, width = 0, height = 0, dt = 1e-6, phi = 0, density = 0;
  std::int64_t start_step = 0;
  bool no_plot = false, keep = false, choices = false, no_frozen_floor = false;
  std::string plot_scripts;
  shock_example::shock_options o;
  graindem_programs::command_line cli(
      program,
      "The shock analysis of a recorded run, graindem's or LIGGGHTS': a sensor record (shock's sensors.gdsn) or "
      "a series of LAMMPS/LIGGGHTS dumps of a shock run (id radius mass x y z vx vy vz fx fy fz, and "
      "c_stress[1..6] for the stress); writes the same CSVs, report and plot as shock.");
  const std::string in = "Input", c = "Channel (default: from the record or the dumps' box)";
  CLI::Option* rec = cli.text("--record", record, "a sensor record", "FILE")->check(CLI::ExistingFile)->group(in);
  CLI::Option* dumps_opt =
      cli.list("--dumps", dumps, "dump files of a shock run, in time order", "A.dump,B.dump,...")->excludes(rec)->group(in);
  std::vector<std::string> pair_dumps;
  cli.list("--pair-dumps", pair_dumps,
           "dump local files of the dumps' contacts, id1 id2 ... delta at every frame's step, in time order (the "
           "authors' `compute pair/gran/local id delta`): the overlaps from them, not from the frames' positions",
           "A.dump,B.dump,...")
      ->needs(dumps_opt)
      ->group(in);
  std::string bins_from = "floor";
  CLI::Option* bins_opt = graindem_programs::command_line::without_default(
      cli.choice("--bins-from", bins_from, {"floor", "grain-line"},
                 "dumps: the rows up from the floor (graindem's) or down from the first frame's grain line in "
                 "whole bins (the authors' MATLAB); a record's rows are those its sensors had"));
  bins_opt->needs(dumps_opt)->group(in);
  cli.text("--out", out, "folder for the outputs", "DIR")->group(in);
  cli.optional_number("--length", length, "channel length along y", "m")->check(cli.positive)->group(c);
  cli.optional_number("--width", width, "periodic width along x", "m")->check(cli.positive)->group(c);
  cli.optional_number("--height", height, "fill height (dumps: the first frame's surface)", "m")
      ->check(cli.positive)
      ->group(c);
  cli.number("--dt", dt, "the dumps' time step", "s")->check(cli.positive)->group(in);
  CLI::Option* start = graindem_programs::command_line::without_default(cli.count(
                           "--start-step", start_step, "the step at which the source moved (default: the first "
                                                       "frame's)"))
                           ->group(in);
  cli.optional_number("--phi", phi, "packing fraction for the report (default: the record's)", "%")
      ->check(CLI::Range(0.0, 100.0))
      ->group(c);
  cli.optional_number("--density", density, "particle density of dumps without mass or density columns", "kg/m^3")
      ->check(cli.positive)
      ->group(in);
  std::string wave = "P";
  CLI::Option* wave_opt = graindem_programs::command_line::without_default(
                              cli.choice("--wave", wave, {"P", "S"}, "the wave (default: the record's)"))
                              ->group(in);
  CLI::Option* speed_opt = cli.optional_number("--speed", o.source.speed, "v_p (default: the record's)", "m/s")
                               ->check(cli.positive)
                               ->group(in);
  cli.flag("--keep-complete", keep, "read a record whose last sample was cut short")->group(in);
  cli.flag("--choices", choices, "also analyse under each definition offered, one changed at a time "
                                 "(DIR/choices.md, choices.csv)")
      ->group(in);
  cli.flag("--no-frozen-floor", no_frozen_floor, "the run had no frozen floor")->group(in);
  cli.flag("--no-plot", no_plot, "no gnuplot figure")->group(in);
  cli.text("--plot-scripts", plot_scripts,
           "folder holding plot_shock.gp (default: share/graindem/plots beside the program's folder)", "DIR")
      ->group(in);
  shock_example::analysis_inputs analysis;
  analysis.add(cli);
  // the theory's material: the record's unless given (dumps: the paper's,
  // with the grains' radii and masses read from the first frame)
  channel_example::world_inputs world_in(channel_example::world_use::recorded_bed);
  world_in.add(cli);
  if (const auto done = cli.parse(argc, argv, "analyze --record DIR/sensors.gdsn")) return *done;
  analysis.apply(o.analysis);
  o.provenance = cli.provenance();
  if (graindem_programs::command_line::given(wave_opt)) o.wave = wave[0];
  o.source.freeze_floor = !no_frozen_floor;
  phi /= 100;
  if (!graindem_programs::command_line::given(start)) start_step = -1;
  const bool plot = !no_plot;
  if (record.empty() == dumps.empty()) channel_cli::usage(program, "give either --record or --dumps");
  std::filesystem::create_directories(out);
  graindem_programs::write_file(std::filesystem::path(out) / "run.toml", o.provenance);
  std::optional<graindem_programs::run_log> log;
  graindem_programs::open_run_log(log, true, out, argc, argv, graindem_programs::version_text(program));

  shock_example::shock_outcome r;
  if (!record.empty()) {
    std::size_t dropped = 0;
    r.record = ga::sensor_record::read(record, keep, &dropped);
    if (dropped) std::fprintf(stderr, "analyze: the last %zu bytes (an incomplete sample) were left out\n", dropped);
    const auto meta = r.record.meta();
    auto get = [&](const char* k, double given) {
      if (given > 0) return given;
      const auto it = meta.find(k);
      return it == meta.end() ? 0.0 : std::stod(it->second);
    };
    length = get("length", length);
    width = get("width", width);
    height = get("height", height);
    phi = get("phi", phi);
    if (meta.count("wave") && !graindem_programs::command_line::given(wave_opt)) o.wave = meta.at("wave")[0];
    if (meta.count("speed") && !graindem_programs::command_line::given(speed_opt))
      o.source.speed = std::stod(meta.at("speed"));
    // the run's step, for the report (0: a record written before it was kept)
    o.dt = meta.count("dt") ? std::stod(meta.at("dt")) : 0.0;
    r.bed.source = record;
    r.bed.world = channel_example::resolved_world(meta, world_in.overrides(), "the record", &r.bed.world_source);
    if (meta.count("coulomb")) r.bed.coulomb = meta.at("coulomb");
    // (a record made before shock wrote it has none: the report says so)
    if (meta.count("rest_force_N")) r.bed.rest_force = std::stod(meta.at("rest_force_N"));
    r.bed.mean_radius = meta.count("radius_mean") ? std::stod(meta.at("radius_mean")) : r.bed.world.radius;
    r.bed.largest_radius = meta.count("radius_max") ? std::stod(meta.at("radius_max")) : r.bed.world.radius;
  } else {
    graindem::io::particle_import import;
    if (density > 0) import.density = density;
    // the first frame read once: its box, surface, grain line and grains
    const graindem::io::dump_frame first = graindem::io::read_first_frame(dumps.front());
    const graindem::particles grains = ga::frame_particles(first, import);
    if (!(width > 0)) width = first.hi[0] - first.lo[0];
    if (!(length > 0)) length = first.hi[1] - first.lo[1];
    ga::record_layout l{.grid = {.y_lo = 0, .y_hi = length, .z_lo = 0, .z_hi = 1.0, .bin = 0.005, .width = width,
                                 .inside_bins = true},
                        .columns = {.y_lo = 0, .y_hi = length, .bin = 0.005, .width = width}};
    if (!(height > 0))  // the first frame's surface
      height = ga::sensor_columns(l.columns).surface_height(grains);
    l.grid.z_hi = std::ceil(height / 0.005 - 1e-9) * 0.005;
    if (bins_from == "grain-line") ga::bin_from_grain_line(l, ga::grain_line(grains, {.width = width}));
    // the source as the in-situ record keeps it, so every measurement that
    // needs v_p (the authors' rules: their thresholds and baselines) has it
    if (o.source.speed > 0) {
      std::ostringstream m;
      m.precision(17);
      m << "wave " << o.wave << "\nspeed " << o.source.speed << '\n';
      l.meta += m.str();
    }
    r.record = ga::record_from_dumps(dumps, l,
                                     {.dt = dt, .start_step = start_step, .import = import, .pair_files = pair_dumps});
    o.dt = dt;
    r.bed.source = dumps.front() + (dumps.size() > 1 ? " ..." : "");
    // the grains' sizes and density from the first frame, the rest of the material from the options
    double rsum = 0, rmax = 0, rmin = 1e300, msum = 0, vsum = 0;
    for (std::size_t i = 0; i < grains.size(); ++i) {
      const double rad = grains.radius(i);
      rsum += rad;
      rmax = std::max(rmax, rad);
      rmin = std::min(rmin, rad);
      msum += grains.mass(i);
      vsum += 4.0 / 3.0 * 3.14159265358979323846 * rad * rad * rad;
    }
    auto given = world_in.overrides();
    given["world.density"] = channel_example::exact(msum / vsum);
    r.bed.world = channel_example::resolved_world({}, given, "the dumps", &r.bed.world_source);
    r.bed.world_source += " (the density from the first frame's masses)";
    // one size: that radius exactly (a sum of n equal terms over n need not give it back)
    r.bed.mean_radius = !grains.size() ? r.bed.world.radius : rmin == rmax ? rmax : rsum / double(grains.size());
    r.bed.largest_radius = rmax > 0 ? rmax : r.bed.world.radius;
  }
  if (!(length > 0) || !(height > 0))
    channel_cli::usage(program, "the channel length and fill height are not known; give --length and --height");
  r.bed.length = length;
  r.bed.width = width;
  r.bed.height = height;
  r.bed.phi = phi;
  for (std::size_t b = 0; b < r.record.bins(); ++b) r.bed.particles += std::size_t(r.record.value(0, 0, b));
  ga::shock_analysis_params ap = o.analysis;
  ap.length = length;
  ap.fill_height = height;
  ap.packing_fraction = phi;
  ap.material = r.bed.world.bed_material(r.bed.mean_radius);
  // the frozen floor sheet's row is left out of the depth means, as shock does
  ap.floor_sheet = ap.floor_sheet < 0 || !o.source.freeze_floor ? 0.0 : 2 * r.bed.largest_radius;
  r.result = ga::analyze_shock(r.record, ap);
  o.duration = r.record.times().back();
  const std::string report = shock_example::write_results(r, o, out);
  std::fputs(report.c_str(), stdout);
  if (choices) {
    const std::string table =
        shock_example::measurement_choices_table(r.record, ap, (std::filesystem::path(out) / "choices.csv").string());
    graindem_programs::write_file(std::filesystem::path(out) / "choices.md", table);
    std::printf("\nthe same record under each definition (%s/choices.md, choices.csv):\n%s", out.c_str(),
                table.c_str());
  }
  if (plot) {
    const std::string why = graindem_programs::plot_with(
        "plot_shock.gp", plot_scripts,
        {{"dir", out}, {"title", r.bed.source}, {"margin", std::to_string(r.result.params.margin), false},
         {"length", std::to_string(length), false}});
    if (!why.empty()) std::fprintf(stderr, "analyze: no figure: %s; the CSV files are written\n", why.c_str());
    log->note(why.empty() ? "figure: shock.png" : "no figure: " + why);
  }
  log->note(shock_example::results_note(r.result));
  log->finish(0);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 1;
}
