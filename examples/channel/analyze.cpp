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
// For dumps: the channel length and width come from the box (y and x), the
// fill height from the surface columns unless given; --dt is the run's time
// step (1e-6 s), --start-step the step at which the source moved (default:
// the first frame's); --density is for frames without mass or density
// columns. --keep-complete reads a record whose last sample was
// cut short (a run that stopped while writing). --choices also analyses the
// record under each definition the analysis offers (one changed at a time)
// and writes the table to DIR/choices.md and choices.csv.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli.hpp"
#include "shock_run.hpp"

namespace {
const char* const program = "analyze";
[[noreturn]] void usage(const std::string& why) { channel_cli::usage(program, why); }
using channel_cli::split;
}  // namespace

int main(int argc, char** argv) try {
  namespace ga = graindem::analyze;
  std::string record, out = "out/analyze";
  std::vector<std::string> dumps;
  double length = 0, width = 0, height = 0, dt = 1e-6, phi = 0, density = 0;
  std::int64_t start_step = -1;
  bool plot = true, keep = false, choices = false;
  shock_example::shock_options o;
  channel_cli::arguments args(program, argc, argv);
  while (args.next()) {
    const std::string& a = args.option();
    if (a == "--record") record = args.text();
    else if (a == "--dumps") dumps = split(args.text());
    else if (a == "--out") out = args.text();
    else if (a == "--length") length = args.number();
    else if (a == "--width") width = args.number();
    else if (a == "--height") height = args.number();
    else if (a == "--dt") dt = args.number();
    else if (a == "--start-step") start_step = std::int64_t(args.number());
    else if (shock_example::analysis_option(args, a, o.analysis)) continue;
    else if (a == "--phi") phi = args.number() / 100;
    else if (a == "--density") density = args.number();
    else if (a == "--wave") o.wave = args.text()[0];
    else if (a == "--speed") o.source.speed = args.number();
    else if (a == "--keep-complete") keep = true;
    else if (a == "--choices") choices = true;
    else if (a == "--no-frozen-floor") o.source.freeze_floor = false;
    else if (a == "--no-plot") plot = false;
    else usage("unknown option " + a);
  }
  if (record.empty() == dumps.empty()) usage("give either --record or --dumps");
  std::filesystem::create_directories(out);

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
    if (meta.count("wave")) o.wave = meta.at("wave")[0];
    if (meta.count("speed") && o.source.speed == 10) o.source.speed = std::stod(meta.at("speed"));
    // the run's step, for the report (0: a record written before it was kept)
    o.dt = meta.count("dt") ? std::stod(meta.at("dt")) : 0.0;
    r.bed.source = record;
  } else {
    graindem::io::particle_import import;
    if (density > 0) import.density = density;
    const graindem::io::dump_frame first = graindem::io::read_last_frame(dumps.front());
    if (!(width > 0)) width = first.hi[0] - first.lo[0];
    if (!(length > 0)) length = first.hi[1] - first.lo[1];
    ga::record_layout l{.grid = {.y_lo = 0, .y_hi = length, .z_lo = 0, .z_hi = 1.0, .bin = 0.005, .width = width,
                                 .inside_bins = true},
                        .columns = {.y_lo = 0, .y_hi = length, .bin = 0.005, .width = width}};
    if (!(height > 0))  // the first frame's surface
      height = ga::sensor_columns(l.columns).surface_height(
          ga::frame_particles(graindem::io::read_dump(dumps.front()).front(), import));
    l.grid.z_hi = std::ceil(height / 0.005 - 1e-9) * 0.005;
    r.record = ga::record_from_dumps(dumps, l, {.dt = dt, .start_step = start_step, .import = import});
    o.dt = dt;
    r.bed.source = dumps.front() + (dumps.size() > 1 ? " ..." : "");
  }
  if (!(length > 0) || !(height > 0))
    usage("the channel length and fill height are not known; give --length and --height");
  r.bed.length = length;
  r.bed.width = width;
  r.bed.height = height;
  r.bed.phi = phi;
  for (std::size_t b = 0; b < r.record.bins(); ++b) r.bed.particles += std::size_t(r.record.value(0, 0, b));
  ga::shock_analysis_params ap = o.analysis;
  ap.length = length;
  ap.fill_height = height;
  ap.packing_fraction = phi;
  ap.material = shock_example::paper_bed_material();
  // the frozen floor sheet's row is left out of the depth means, as shock does
  ap.floor_sheet = ap.floor_sheet < 0 || !o.source.freeze_floor ? 0.0 : 2 * graindem::paper::radius;
  r.result = ga::analyze_shock(r.record, ap);
  o.duration = r.record.times().back();
  const std::string report = shock_example::write_results(r, o, out);
  std::fputs(report.c_str(), stdout);
  if (choices) {
    const std::string table =
        shock_example::measurement_choices_table(r.record, ap, (std::filesystem::path(out) / "choices.csv").string());
    std::ofstream(std::filesystem::path(out) / "choices.md") << table;
    std::printf("\nthe same record under each definition (%s/choices.md, choices.csv):\n%s", out.c_str(),
                table.c_str());
  }
  if (plot) {
    const std::string script = std::string(GRAINDEM_EXAMPLES_DIR) + "/channel/plot_shock.gp";
    const std::string cmd = "gnuplot -e \"dir='" + out + "'; title='" + r.bed.source + "'; margin=" +
                            std::to_string(r.result.params.margin) + "; length=" + std::to_string(length) + "\" '" +
                            script + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "analyze: gnuplot failed; the CSV files are written\n");
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "%s\n", e.what());
  return 1;
}
