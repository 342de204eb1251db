// prepare: a granular bed made as in the seed paper. Spheres are poured
// through an insertion plane 10 cm above the fill height (LIGGGHTS
// insert/stream semantics, e = 0 and no rolling damping while pouring), the
// surface is trimmed to the fill height, the bed is optionally tapped by its
// floor sheet (z0 + A sin(2 pi f t)) and trimmed again, and it settles under
// gravity (the Moon's unless --gravity gives another) with all velocities
// zeroed every 25 ms until the mean net force per particle falls below the
// threshold (or a time limit). The material, grain sizes and gravity are
// options (examples/channel/world_options.hpp; the paper's by default) and
// the bed records them for shock.
//
// Presets are the paper's loose / medium / compact insertion rates for its
// 2 m x 2 cm channel, scaled by the floor area (rate per unit floor area is
// what sets the packing); the particle count is the paper's for that preset
// scaled by volume, plus a margin the trimming removes. Grains of another
// size keep the preset's volume of grains (rate and count times the paper
// grain's volume over the mean grain volume).
//
// usage: prepare [--out DIR] [--length 0.2] [--width 0.02] [--height 0.05]
//                [--preset loose|medium|compact | --rate N] [--particles N]
//                [--seed S] [--tap SECONDS] [--tap-height H] [--settle-limit S]
//                [--threshold N] [--threads T] [--dt S] [--from CHECKPOINT [--trim]]
//                [--stop-after WALL_SECONDS] [--checkpoint-every S] [--checkpoint-every-wall S]
//                [--resume CHECKPOINT] [--pour-restitution E] [--torsion-torque]
//                [--expect-phi PERCENT --tolerance POINTS] [--no-plot]
//                [the material and world: --sizes, --radius, --density, --youngs-modulus, ...; docs/options.md]
// (--help lists every option with its unit and default; --config FILE and
// --write-config FILE read and write them as TOML, examples/common/command_line.hpp)
// --from starts from a poured and trimmed bed (poured.gdck) and skips the
// pouring; --trim with --from first cuts that bed down to --height (a
// shallower bed from a deeper one, as the paper trims its poured beds);
// --stop-after ends the pouring or the settling after that much wall time
// with a checkpoint (partial.gdck) that --resume continues, and prints the
// throughput (and, pouring, the projected time of the whole pour); SIGTERM,
// SIGINT and SIGUSR1 do the same within 1 ms of simulated time (5 ms while
// pouring) and end with status 128 + N; --checkpoint-every and
// --checkpoint-every-wall write partial.gdck periodically and go on (the
// one before kept as partial.previous.gdck). The resumed preparation equals
// the unbroken one bit for bit. Tapping has no resumable point: a signal
// there ends the program with nothing of that stage kept. --expect-phi makes the exit status
// report whether the interior packing fraction is within --tolerance points
// of PERCENT (for tests). --pour-restitution is e while pouring (0, the
// paper's text, by default; its authors' script has 0.06).
// --torsion-torque has the rolling spring resist twisting about the contact
// normal between grains too (LIGGGHTS `torsionTorque on` in the pair style,
// as the authors' scripts; not at the walls); the bed records it for shock.
// writes DIR/bed.gdck (checkpoint), DIR/poured.gdck (after pouring and the
// first trim, for --from), DIR/bed.dump (LAMMPS dump for OVITO),
// DIR/packing.csv (per depth), DIR/packing_grid.csv (every bin),
// DIR/settle.csv (the settling criterion), DIR/report.txt, DIR/packing.png
//
// mpi_prepare is the same program on MPI processes (`mpirun -np P
// mpi_prepare ...`, the same options): the channel is cut into slabs along y
// (decompose/mpi_slabs.hpp), every process runs the same pour, the settling
// criterion and all counts are the whole bed's, process 0 writes the files
// and analyses the bed it wrote.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <variant>

#include <graindem/graindem.hpp>
#include <graindem/io/progress.hpp>
#include <graindem/prepare/channel.hpp>

#include "../common/checkpoint_schedule.hpp"
#include "../common/command_line.hpp"
#include "../common/gnuplot.hpp"
#include "../common/output_file.hpp"
#include "../common/run_log.hpp"
#include "../common/stop_signals.hpp"
#include "cli.hpp"
#include "contact_choice.hpp"
#include "program_main.hpp"
#include "whole_bed.hpp"
#include "world_options.hpp"

namespace gd = graindem;
namespace fs = std::filesystem;

namespace {

// The paper's table "insertion parameters" for its 2 m x 2 cm x 20 cm beds.
struct preset {
  const char* name;
  double rate;            // [particles/s] for the 2 m x 2 cm floor
  double particles;       // for 2 m x 2 cm x 20 cm
  double phi_paper;       // [%]
};
constexpr preset presets[] = {{"loose", 600000, 536180, 54.72}, {"medium", 200000, 575410, 58.65},
                              {"compact", 18900, 607953, 61.96}};
constexpr double paper_floor = 2.0 * 0.02, paper_volume = 2.0 * 0.02 * 0.20;

// The paper's table "tapping duration" for its loose bed (A = 0.5 mm, f = 30 Hz).
struct tapped {
  double duration, phi;  // [s], [%]
};
constexpr tapped tapping_loose[] = {{0.25, 56.14}, {0.5, 56.90}, {1, 58.21}, {2.5, 59.84},
                                    {5, 61.04},    {7.5, 61.54}, {10, 61.83}};

// The paper's value for this preparation, and what it is.
std::pair<double, std::string> paper_phi(const preset& p, double tap) {
  if (tap <= 0) return {p.phi_paper, std::string(p.name) + ", poured"};
  if (std::string(p.name) == "loose")
    for (const tapped& t : tapping_loose)
      if (std::fabs(t.duration - tap) < 1e-9) return {t.phi, "loose, tapped " + std::to_string(t.duration).substr(0, 4) + " s"};
  return {0, ""};
}

struct options {
  std::string out = "out/prepare", preset = "loose", from, resume;
  double length = 0.2, width = 0.02, height = 0.05, rate = 0, particles = 0, margin = 0.03;
  double tap = 0, tap_height = 0, settle_limit = 1.0, threshold = 1e-11, dt = 1e-6;
  double stop_after = 0, expect_phi = 0, tolerance = 1.5;
  // periodic checkpoints (DIR/partial.gdck, the one before kept as partial.previous.gdck) every so
  // much simulated and wall time, the preparation going on (0: none)
  double checkpoint_every = 0, checkpoint_every_wall = 0;  // [s]
  channel_example::world world;  // the material, the grains' sizes and gravity (the paper's by default)
  std::string world_source;      // where the world came from, for the report
  std::string provenance;        // the program, version, commit and every option, as TOML
  bool torsion_torque = false;  // LIGGGHTS' default; the authors' scripts have it on
  std::string coulomb = "liggghts";  // the Coulomb limit (coulomb_choice.hpp)
  std::string pair_granular, wall_granular;  // LAMMPS' models instead of the paper's stack (contact_choice.hpp)
  channel_example::contact_choice contact() const { return {coulomb, torsion_torque, pair_granular, wall_granular}; }
  std::uint64_t seed = 1;
  int threads = 0;
  // a neighbour rebuild lists again only the grains that moved while they
  // are at most this share of the bed: the falling stream of a pour and the
  // settling bed's few movers, not the whole bed each time
  double relist_share = 1.0 / 16;
  bool plot = true;
  std::string plot_scripts;      // folder of plot_packing.gp; empty: share/graindem/plots
  bool progress = true;  // --quiet: none
  bool trim = false;  // with --from: cut the loaded bed down to --height first
};

// The neighbour rebuilds since (builds, relists) were counted: how many, and
// how many of them re-listed only the grains that moved (this invocation's:
// the counts start again in a resumed run).
template <class Sim>
std::string rebuilds_text(const Sim& sim, std::size_t builds, std::size_t relists) {
  return std::to_string(sim.rebuild_count() - builds) + " neighbour rebuilds, " +
         std::to_string(sim.relist_count() - relists) + " of them re-listings (this invocation)";
}

[[noreturn]] void usage(const std::string& why) { channel_cli::usage("prepare", why); }

// The checkpoint to resume from: the one given, or, where it cannot be read
// (damaged after it was written), the partial.previous.gdck beside it.
std::string readable_resume(const std::string& given, bool root) {
  try {
    const gd::io::checkpoint_reader r(given);
    return given;
  } catch (const std::exception& e) {
    const fs::path previous = fs::path(given).parent_path() / "partial.previous.gdck";
    std::error_code ec;
    if (!fs::exists(previous) || fs::equivalent(previous, given, ec)) throw;
    if (root)
      std::fprintf(stderr, "prepare --resume: %s cannot be read (%s); going on from the checkpoint before it, %s\n",
                   given.c_str(), e.what(), previous.string().c_str());
    return previous.string();
  }
}

// The options, or the exit status when the program is to stop here.
std::variant<options, int> parse(int argc, char** argv, bool root) {
  options o;
  graindem_programs::command_line cli(
      "prepare",
      "A granular bed made as in the seed paper: spheres poured through an insertion plane 10 cm above the fill "
      "height (e = 0 and no rolling damping while pouring), the surface trimmed to the fill height, optionally "
      "tapped by the floor sheet and trimmed again, then settled under gravity (the Moon's unless given) with every "
      "velocity zeroed every 25 ms until the mean net force per particle is below the threshold. Writes DIR/bed.gdck, "
      "poured.gdck, bed.dump, packing.csv, packing_grid.csv, settle.csv, report.txt, packing.png.");
  cli.set_root(root);
  const std::string b = "Bed", r = "Run", t = "Tests";
  cli.text("--out", o.out, "folder for the outputs", "DIR")->group(b);
  CLI::Option* length_opt =
      cli.number("--length", o.length, "channel length along y", "m")->check(CLI::Range(0.05, 100.0))->group(b);
  CLI::Option* width_opt =
      cli.number("--width", o.width, "periodic width along x", "m")->check(CLI::Range(0.005, 10.0))->group(b);
  CLI::Option* height_opt =
      cli.number("--height", o.height, "fill height", "m")->check(CLI::Range(0.005, 10.0))->group(b);
  CLI::Option* preset_opt = cli.choice("--preset", o.preset, {"loose", "medium", "compact"},
             "the paper's insertion rate for its loose, medium or compact bed, scaled by the floor area")
      ->group(b);
  cli.optional_number("--rate", o.rate, "insertion rate instead of the preset's", "particles/s")
      ->check(cli.positive)
      ->group(b);
  cli.optional_number("--particles", o.particles, "particles to pour instead of the preset's, scaled by volume")
      ->check(cli.positive)
      ->group(b);
  cli.number("--margin", o.margin, "extra fraction poured for the trim to remove")->check(cli.non_negative)->group(b);
  CLI::Option* seed_opt = cli.count("--seed", o.seed, "seed of the insertion")->group(b);
  cli.number("--tap", o.tap, "tapping time (floor sheet z0 + A sin(2 pi f t), A = 0.5 mm, f = 30 Hz)", "s")
      ->check(cli.non_negative)
      ->group(b);
  cli.optional_number("--tap-height", o.tap_height, "height the tapped bed is trimmed to (default: 0.75 of "
                                                    "--height, as the paper trims its tapped 20 cm beds to 15 cm)",
                      "m")
      ->check(cli.positive)
      ->group(b);
  cli.number("--settle-limit", o.settle_limit, "settle for at most this long", "s")->check(cli.non_negative)->group(b);
  cli.number("--threshold", o.threshold, "... or until the mean net force per particle is below (the paper's "
                                         "1e-11 N)", "N")
      ->check(cli.positive)
      ->group(b);
  cli.flag("--torsion-torque", o.torsion_torque,
           "the rolling spring resists twisting about the contact normal between grains too (LIGGGHTS "
           "torsionTorque on, as the authors' scripts; not at the walls); the bed records it for shock")
      ->group(b);
  CLI::Option* coulomb_opt =
      cli.choice("--coulomb", o.coulomb, {"liggghts", "total_force"},
                 "the Coulomb limit: the tangential spring capped (liggghts, LIGGGHTS 3.8.0 and the paper's runs) or "
                 "the whole tangential force (total_force, the corrected limit); a bed from --from keeps its own unless "
                 "given; the bed records it for shock")
          ->group(b);
  CLI::Option* pair_granular_opt =
      cli.text("--pair-granular", o.pair_granular,
               "LAMMPS' granular models in place of the paper's stack: the words after `pair_coeff * *`, e.g. "
               "\"hertz/material 5e6 0.5 0.2 damping tsuji tangential mindlin NULL 1.0 1.0 rolling sds 100 1e-3 0.8 "
               "twisting marshall\" (E, nu, mu and mu_roll come from them); the bed records them for shock",
               "WORDS")
          ->group(b);
  cli.text("--wall-granular", o.wall_granular,
           "the walls' LAMMPS models (the words after `fix ID group wall/gran granular`, converted as fix wall/gran "
           "does; default: the grains' material and models)",
           "WORDS")
      ->group(b);
  cli.count("--threads", o.threads, "threads (0: all the machine's)")->group(r);
  cli.number("--relist-share", o.relist_share,
             "a neighbour rebuild lists again only the grains that moved while they are at most this share of the "
             "bed (0: every rebuild a full one); the same bits either way; serial runs only")
      ->check(CLI::Range(0.0, 1.0))
      ->group(r);
  cli.number("--dt", o.dt, "time step (a bed from --from is loaded with its own, then goes on with this one)", "s")
      ->check(cli.positive)
      ->group(r);
  cli.text("--from", o.from, "start from a poured and trimmed bed (poured.gdck) and skip the "
                                                 "pouring", "CHECKPOINT")
                          ->check(CLI::ExistingFile)
                          ->group(r);
  cli.flag("--trim", o.trim, "with --from: first cut that bed down to --height (a shallower bed from a deeper one)")
      ->group(r);
  cli.optional_number("--stop-after", o.stop_after, "end the pouring or the settling after this much wall time "
                                                    "with DIR/partial.gdck (continue with --resume)", "s")
      ->check(cli.positive)
      ->group(r);
  graindem_programs::add_checkpoint_options(cli, o.checkpoint_every, o.checkpoint_every_wall, "DIR/partial.gdck",
                                            "partial.previous.gdck", "while pouring and settling", r);
  cli.text("--resume", o.resume,
           "continue a stopped pour or settling (DIR/partial.gdck; where it cannot be read, its "
           "partial.previous.gdck is taken)",
           "CHECKPOINT")
      ->check(CLI::ExistingFile)
      ->group(r);
  cli.optional_number("--expect-phi", o.expect_phi, "exit status 3 unless the interior packing fraction is within "
                                                   "--tolerance points of this", "%")
      ->check(CLI::Range(0.0, 100.0))
      ->group(t);
  cli.number("--tolerance", o.tolerance, "the points --expect-phi allows", "%")->check(cli.non_negative)->group(t);
  bool no_plot = false, quiet = false;
  cli.flag("--no-plot", no_plot, "no gnuplot figure")->group(r);
  cli.text("--plot-scripts", o.plot_scripts,
           "folder holding plot_packing.gp (default: share/graindem/plots beside the program's folder)", "DIR")
      ->group(r);
  cli.flag("--quiet", quiet, "no progress line (the report and the output files are written as always)")->group(r);
  channel_example::world_inputs world;
  world.add(cli);
  if (const auto done = cli.parse(argc, argv, "prepare --out DIR")) return *done;
  o.plot = !no_plot;
  o.progress = !quiet;
  if (!o.resume.empty()) o.resume = readable_resume(o.resume, root);
  // a bed continued with --from or --resume keeps the world it was made in, but for the options given
  const std::string& continued = o.resume.empty() ? o.from : o.resume;
  // a checkpoint's meta section (none: nullopt), read once: opening one
  // reads and checksums the whole file (a paper-scale bed's is 230 MB)
  using meta_map = std::map<std::string, std::string>;
  auto meta_of = [](const std::string& path) -> std::optional<meta_map> {
    const gd::io::checkpoint_reader r(path);
    if (!r.has("meta")) return std::nullopt;
    return gd::analyze::parse_meta(r.section("meta").get_string("meta"));
  };
  const std::optional<meta_map> continued_meta = continued.empty() ? std::nullopt : meta_of(continued);
  const std::unique_ptr<channel_example::world> recorded =
      continued_meta ? channel_example::world::from_meta(*continued_meta) : nullptr;
  std::vector<std::string> given;
  o.world = world.apply(recorded.get(), &given);
  if (continued_meta) {
    auto c = o.contact();
    c.take_meta(*continued_meta, graindem_programs::command_line::given(coulomb_opt),
                graindem_programs::command_line::given(pair_granular_opt));
    o.coulomb = c.coulomb;
    o.pair_granular = c.pair_granular;
    o.wall_granular = c.wall_granular;
  }
  // the pour's own options: a bed from --from was poured already, with the
  // preset and seed its meta records, which its outputs go on recording; a
  // different one given is a contradiction, not a choice
  if (!o.from.empty()) {
    const meta_map meta = (continued == o.from ? continued_meta : meta_of(o.from)).value_or(meta_map{});
    if (meta.count("seed")) {
      const std::uint64_t poured = std::stoull(meta.at("seed"));
      if (graindem_programs::command_line::given(seed_opt) && o.seed != poured)
        usage("--seed " + std::to_string(o.seed) + " seeds a pour; the bed of --from " + o.from +
              " was poured with seed " + std::to_string(poured));
      o.seed = poured;
    }
    if (meta.count("preset") && meta.at("preset") != "custom") {
      if (graindem_programs::command_line::given(preset_opt) && o.preset != meta.at("preset"))
        usage("--preset " + o.preset + " sets a pour; the bed of --from " + o.from + " was poured with preset " +
              meta.at("preset"));
      o.preset = meta.at("preset");
    }
    // its channel
    for (auto [key, value, opt] : {std::tuple{"length", &o.length, length_opt}, {"width", &o.width, width_opt}}) {
      if (!meta.count(key)) continue;
      const double bed = std::stod(meta.at(key));
      if (graindem_programs::command_line::given(opt) && *value != bed)
        usage(std::string("--") + key + " " + channel_example::exact(*value) + " m is not the " + key +
              " of the bed of --from " + o.from + " (" + channel_example::exact(bed) + " m)");
      *value = bed;
    }
    // its fill height, unless --trim cuts it lower
    if (meta.count("height")) {
      const double bed_height = std::stod(meta.at("height"));
      if (o.trim) {
        if (!(o.height < bed_height))
          usage("--trim to --height " + channel_example::exact(o.height) + " m: the bed of --from " + o.from +
                " is " + channel_example::exact(bed_height) + " m high already");
      } else {
        if (graindem_programs::command_line::given(height_opt) && o.height != bed_height)
          usage("--height " + channel_example::exact(o.height) + " m is not the height of the bed of --from " +
                o.from + " (" + channel_example::exact(bed_height) + " m); --trim cuts it down");
        o.height = bed_height;
      }
    }
    if (o.margin != options{}.margin)
      usage("--margin scales a pour's particle count; a bed from --from is not poured");
    // (compared with the bed's, not by being given: a --write-config file holds them all)
    const channel_example::world bed_world = recorded ? *recorded : channel_example::world{};
    if (o.world.pour_restitution != bed_world.pour_restitution)
      usage("--pour-restitution acts while pouring; a bed from --from is not poured");
    if (o.world.pour_rolling_damping != bed_world.pour_rolling_damping)
      usage("--pour-rolling-damping acts while pouring; a bed from --from is not poured");
  }
  o.world_source = recorded ? "from " + continued
                   : continued.empty() ? "the paper's"
                                       : continued + " records none: the paper's";
  if (!given.empty()) o.world_source += ", with " + channel_example::joined(given) + " as given";
  o.provenance = cli.provenance();
  if (o.trim && o.from.empty()) usage("--trim cuts a bed given with --from down to --height; there is no --from");
  // an option that cannot act in this run is refused, not left unused (for
  // those with a default: another value than it, since a file written by
  // --write-config holds every default)
  const options defaults;
  if (o.tap_height > 0 && o.tap <= 0)
    usage("--tap-height is the height a tapped bed is trimmed to; without --tap nothing is tapped");
  if (o.tolerance != defaults.tolerance && o.expect_phi <= 0)
    usage("--tolerance is the points --expect-phi allows; without --expect-phi nothing is checked");
  if (o.margin != defaults.margin && o.particles > 0)
    usage("--margin scales the preset's particle count; --particles gives the count itself");
  if (!o.from.empty() && (o.particles > 0 || o.rate > 0))
    usage(std::string(o.particles > 0 ? "--particles" : "--rate") + " sets the pour; a bed from --from is not poured");
  if (o.tap_height == 0) o.tap_height = 0.75 * o.height;  // the paper trims tapped 20 cm beds to 15 cm
  return o;
}

const preset& find_preset(const std::string& name) {
  for (const preset& p : presets)
    if (name == p.name) return p;
  usage("unknown preset '" + name + "' (loose, medium or compact)");
}

using channel_example::counter;
using channel_example::whole_bed;

// The whole bed's mean and largest particle speed [m/s].
struct speeds {
  double mean = 0, max = 0;
};
template <class Sim>
speeds bed_speeds(const Sim& sim, const whole_bed<Sim>& whole) {
  double vsum = 0, vmax = 0;
  const gd::particles& p = sim.state();
  for (std::size_t i = 0; i < sim.share_count(); ++i) {
    const double v = gd::norm(p.velocity(i));
    vsum += v;
    vmax = std::max(vmax, v);
  }
  const double count = whole.sum(double(sim.share_count()));
  return {count > 0 ? whole.sum(vsum) / count : 0.0, whole.max(vmax)};
}

// The bed has landed when its mean speed is below 5 mm/s (a few particles
// still rolling on the surface do not hold the preparation up).
constexpr double landed_speed = 0.005;

// Packing fraction and overlaps of the prepared bed, and the report's last
// lines; returns the interior packing fraction.
double analyse(const gd::particles& bed, const gd::domain& box, const options& o, const preset& pre,
               double final_height, std::size_t lost, std::ostringstream& report) {
  namespace ga = gd::analyze;
  const ga::packing_report all = ga::packing_fraction(bed, {.y_lo = 0, .y_hi = o.length, .z_lo = 0,
                                                            .z_hi = final_height, .bin = 0.005, .width = o.width});
  const ga::packing_report inner = ga::packing_fraction(
      bed, {.y_lo = 0, .y_hi = o.length, .z_lo = 0, .z_hi = final_height, .bin = 0.005, .width = o.width}, 2);
  const channel_example::world& w = o.world;
  const ga::overlap_profile ov = ga::overlap_by_depth(bed, box, 0.0, final_height, 0.005, w.youngs_modulus,
                                                      w.poisson_ratio, w.density, inner.mean, w.vertical_gravity());
  {
    graindem_programs::output_file csv(fs::path(o.out) / "packing.csv");
    csv.precision(10);
    csv << "depth_m,z_m,phi_mean,phi_sigma,phi_interior_mean,delta0_mean_m,delta0_coste_m,contacts,coordination\n";
    for (std::size_t k = all.nz; k-- > 0;)
      csv << final_height - all.z_center[k] << ',' << all.z_center[k] << ',' << all.row_mean[k] << ','
          << all.row_sigma[k] << ',' << inner.row_mean[k] << ',' << ov.mean_overlap[k] << ',' << ov.coste[k] << ','
          << ov.contacts[k] << ',' << ov.coordination[k] << '\n';
    csv.finish();
    graindem_programs::output_file grid(fs::path(o.out) / "packing_grid.csv");
    grid.precision(10);
    grid << "y_m,z_m,phi\n";
    for (std::size_t k = 0; k < all.nz; ++k)
      for (std::size_t j = 0; j < all.ny; ++j) grid << (j + 0.5) * 0.005 << ',' << all.z_center[k] << ',' << all.at(j, k) << '\n';
    grid.finish();
  }
  double dsum = 0;
  std::size_t dn = 0;
  for (std::size_t k = 0; k + 1 < ov.contacts.size(); ++k) {
    dsum += ov.mean_overlap[k] * double(ov.contacts[k]);
    dn += ov.contacts[k];
  }
  const auto [phi_ref, ref_what] = paper_phi(pre, o.tap);
  char ref[128] = "";
  if (phi_ref > 0 && o.rate <= 0) std::snprintf(ref, sizeof ref, " (paper, %s: %.2f %%)", ref_what.c_str(), phi_ref);
  char line[640];
  std::snprintf(line, sizeof line,
                "packing fraction (0.5 cm bins, surface row excluded): %.2f +- %.2f %% over all bins, %.2f +- %.2f %% "
                "away from the end walls%s\nmean overlap delta0: %.3f um over %zu contacts\n",
                100 * all.mean, 100 * all.sigma, 100 * inner.mean, 100 * inner.sigma, ref, dn ? 1e6 * dsum / double(dn) : 0.0,
                dn);
  report << line << "particles: " << bed.size() << ", lost: " << lost << "\n"
         << "files: " << o.out << "/{bed.gdck,poured.gdck,bed.dump,packing.csv,packing_grid.csv,settle.csv,report.txt"
         << (o.plot ? ",packing.png" : "") << "}\n";
  return inner.mean;
}

}  // namespace

namespace {

// The preparation; `sim` is an empty channel (serial or distributed); `log`
// the run log (process 0's; none elsewhere).
// materials(world, pouring): the run's material table (contact_choice.hpp's with_laws).
template <class Sim, class Materials>
int prepare(Sim& sim, const options& o, graindem_programs::run_log* log, const Materials& materials) {
  const whole_bed<Sim> whole{sim};
  const bool root = whole.root();
  std::FILE* const progress_out = root && o.progress ? stderr : nullptr;
  if (root) fs::create_directories(o.out);
  const preset& pre = find_preset(o.preset);
  const double floor_area = o.length * o.width;
  // the preset's volume of grains per second and in the bed, in grains of
  // this world's mean volume (1 for the paper's 1.25 mm spheres)
  const double grains_per_paper_grain = gd::monodisperse(gd::paper::radius).mean_volume() /
                                        o.world.size_distribution().mean_volume();
  const double rate = o.rate > 0 ? o.rate : pre.rate * floor_area / paper_floor * grains_per_paper_grain;
  const std::size_t total =
      o.particles > 0 ? std::size_t(o.particles)
                      : std::size_t(std::ceil(pre.particles * floor_area * o.height / paper_volume *
                                              grains_per_paper_grain * (1 + o.margin)));
  std::map<std::string, std::string> meta;
  std::ostringstream report;
  report << "graindem prepare: " << o.length << " m x " << o.width << " m channel, fill height " << o.height
         << " m, seed " << o.seed << "\n";
  report << "made by " << graindem_programs::version_text("prepare") << "; its options: " << o.out << "/run.toml\n";
  report << "material and world (" << o.world_source << "): " << o.world.describe() << "\n";
  report << o.contact().report_lines("");
  if (!o.contact().lammps())
    report << "twisting about the contact normal: "
           << (o.torsion_torque ? "resisted between grains, not at the walls (--torsion-torque: LIGGGHTS torsionTorque "
                                  "on in the pair style, as the authors' scripts)"
                                : "free (LIGGGHTS' default)")
           << "\n";
  counter work;
  if (root) graindem_programs::write_file(fs::path(o.out) / "run.toml", o.provenance);
  // the largest grain: the tapped floor sheet is the floor's first layer
  const double R = o.world.largest_radius();

  gd::stream_insertion<channel_example::any_sizes> pour(
      {.x_lo = 0, .x_hi = o.width, .y_lo = 0, .y_hi = o.length, .z_face = o.height + 0.10, .extrude = 0.20,
       .velocity = {0, 0, -2}, .total = total, .rate = rate, .density = o.world.density, .seed = o.seed},
      o.world.size_distribution());

  // the wall clock of this invocation (process 0's decides, so every process stops at the same step)
  const auto invocation_start = std::chrono::steady_clock::now();
  auto wall_now = [&] {
    return whole.max(root ? std::chrono::duration<double>(std::chrono::steady_clock::now() - invocation_start).count()
                          : 0.0);
  };
  // a stop signal on any process stops every one (collective)
  auto signal_now = [&] { return int(whole.max(double(graindem_programs::stop_signal()))); };
  const std::string partial_path = (fs::path(o.out) / "partial.gdck").string();
  const std::string previous_path = (fs::path(o.out) / "partial.previous.gdck").string();
  // the last two kept: the one being replaced stays whole until the new one is in place
  auto write_partial = [&](const gd::io::checkpoint_writer& w) {
    if (!root) return;
    graindem_programs::keep_as_previous(partial_path, previous_path);
    w.write(partial_path);
  };
  // what a poured bed records of its pour (read back by --from)
  auto pour_meta = [&] {
    return "preset " + std::string(o.rate > 0 ? "custom" : pre.name) + "\nseed " + std::to_string(o.seed) +
           "\nheight " + channel_example::exact(o.height) + "\nlength " + channel_example::exact(o.length) +
           "\nwidth " + channel_example::exact(o.width) + "\nmade_by " + graindem_programs::version_text("prepare") +
           "\n" + o.contact().meta() + o.world.meta();
  };
  auto pour_checkpoint = [&] {
    gd::io::checkpoint_writer w;
    gd::io::put_simulation(w, sim);
    pour.save_state(w.section("insertion"));
    w.section("meta").put_string(pour_meta());
    write_partial(w);
  };

  // a settling stopped part-way goes on from its checkpoint: no pouring or tapping
  gd::settle_progress settling_at;
  bool settle_resumed = false;
  double final_height = o.height;
  if (!o.resume.empty()) {
    gd::io::checkpoint_reader r(o.resume);
    auto s = r.section("simulation");
    sim.load_state(s);
    if (r.has("settle")) {
      auto st = r.section("settle");
      settling_at.load_state(st);
      final_height = st.get<double>("final height");
      // the report of the pieces before this one, then this one's
      const std::string before = st.get_string("report");
      report.str("");
      report << before << "resumed settling from " << o.resume << " at t = " << sim.time() << " s, "
             << sim.time() - settling_at.start_time << " s into the settling\n";
      settle_resumed = true;
    } else {
      auto i = r.section("insertion");
      pour.load_state(i);
      report << "resumed pouring from " << o.resume << " at t = " << sim.time() << " s, " << pour.inserted()
             << " particles inserted\n";
    }
  }
  // the periodic checkpoints, at whole multiples of the period on the simulation's clock (made after a
  // resume has set it)
  graindem_programs::checkpoint_schedule schedule(o.checkpoint_every, o.checkpoint_every_wall, sim.time());
  if (settle_resumed) {
  } else if (o.from.empty()) {
    report << "pouring: " << total << " particles at " << rate << " particles/s (preset " << pre.name
           << "), batches of " << pour.batch_size() << " every " << pour.interval() << " s, e = "
           << o.world.pour_restitution << " and eta_r = " << o.world.pour_rolling_damping << " while pouring\n";
    // pour until every batch is in and the bed has come to rest (e = 0 stops it quickly)
    // time for a particle crossing the insertion face to reach the floor
    const double z_top = o.height + 0.10, v0 = 2.0, g = o.world.vertical_gravity();
    const double fall_time = g > 0 ? (-v0 + std::sqrt(v0 * v0 + 2 * g * z_top)) / g : z_top / v0;
    const double expected = pour.end_time() + fall_time + 0.05;
    // (a resumed pour starts part-way)
    gd::io::progress_bar bar("pouring", progress_out, std::min(1.0, sim.time() / expected));
    const std::int64_t check = std::llround(0.005 / o.dt);
    const std::size_t pour_builds = sim.rebuild_count(), pour_relists = sim.relist_count();
    double t_rest = -1;
    while (true) {
      sim.run(check, [&](auto& s) {
        pour.step(s);
        work(s);
      });
      const double done_work = whole.sum(work.work);
      bar.update(std::min(1.0, sim.time() / expected), sim.time(), done_work);
      // landed: the last batch has had time to fall to the floor and the bed
      // is nearly still. Asked before a stop is: a pour stopped at the check
      // that ends it would be resumed into a further chunk of pouring, which
      // the unbroken run never steps (the stop is the settling's to take).
      if (pour.done()) {
        const speeds v = bed_speeds(sim, whole);
        const double vmean = v.mean, vmax = v.max;
        if (sim.time() > pour.end_time() + fall_time && vmean < landed_speed) {
          t_rest = sim.time();
          report << "  landed: mean speed " << vmean << " m/s, max " << vmax << " m/s\n";
          break;
        }
        if (sim.time() > pour.end_time() + fall_time + 1.0) {
          t_rest = sim.time();
          report << "  (the bed was still moving, mean speed " << vmean << " m/s, max " << vmax
                 << " m/s, 1 s after the last particles landed)\n";
          break;
        }
      }
      const int signal = signal_now();
      const double wall = wall_now();
      if (signal || (o.stop_after > 0 && wall > o.stop_after)) {
        pour_checkpoint();
        const std::string& path = partial_path;
        const std::size_t now = sim.total_count();
        const int status = signal ? graindem_programs::stopped_status(signal) : 0;
        if (!root) return status;
        const double rate_now = done_work / bar.elapsed();
        const double pour_steps = expected / o.dt, settle_steps = o.settle_limit / o.dt;
        if (signal) std::printf("\n%s", graindem_programs::stopped_text(signal).c_str());
        std::printf("\nstopped after %.0f s of wall time at t = %.4f s with %zu particles (%zu inserted of %zu): %.2f M "
                    "particle-steps/s.\nProjected at this throughput with all %zu particles: pouring ~%.1f h, settling "
                    "%.2f s ~%.1f h. Continue with --resume %s\n",
                    bar.elapsed(), sim.time(), now, pour.inserted(), total, rate_now / 1e6, total,
                    double(total) * (pour_steps - sim.time() / o.dt) / rate_now / 3600, o.settle_limit,
                    double(total) * settle_steps / rate_now / 3600, path.c_str());
        if (log)
          log->note(std::string("pouring stopped ") + (signal ? "by the signal" : "at the wall-time budget") + " with " +
                    std::to_string(now) + " particles: " +
                    graindem_programs::throughput_text(done_work, bar.elapsed()) + "; continue with --resume " + path);
        return status;
      }
      if (schedule.due(sim.time(), wall, sim.dt())) pour_checkpoint();
    }
    const double poured_work = whole.sum(work.work);
    bar.finish(sim.time(), poured_work);
    report << "  poured in " << t_rest << " s of simulated time, " << bar.elapsed() << " s of wall time, "
           << poured_work / bar.elapsed() / 1e6 << " M particle-steps/s; "
           << rebuilds_text(sim, pour_builds, pour_relists) << "\n";
    sim.set_materials(materials(o.world, false));
    const double trimmed = whole.sum(double(gd::trim_above(sim, o.height).size()));
    report << "trim to " << o.height << " m: " << trimmed << " particles removed, " << sim.total_count()
           << " remain\n";
    gd::io::checkpoint_writer w;
    gd::io::put_simulation(w, sim);
    pour.save_state(w.section("insertion"));
    w.section("meta").put_string(pour_meta());
    if (root) {
      w.write((fs::path(o.out) / "poured.gdck").string());
      // the pour's checkpoints are spent: poured.gdck (--from) goes on from here
      for (const std::string& p : {partial_path, previous_path}) fs::remove(p);
    }
  } else {
    gd::io::checkpoint_reader r(o.from);
    auto s = r.section("simulation");
    sim.load_state(s);
    if (sim.dt() != o.dt) {
      report << "time step: the bed was made with " << sim.dt() << " s, it goes on with " << o.dt << " s\n";
      sim.set_time_step(o.dt);
    }
    report << "start: " << o.from << " (" << sim.total_count() << " particles at t = " << sim.time() << " s)\n";
    if (o.trim) {
      const double trimmed = whole.sum(double(gd::trim_above(sim, o.height).size()));
      report << "trim to " << o.height << " m: " << trimmed << " particles removed, " << sim.total_count()
             << " remain\n";
      if (sim.total_count() == 0)
        throw gd::configuration_error(gd::message("--trim to ", o.height, " m removed every particle of ", o.from));
    }
  }

  if (o.tap > 0 && !settle_resumed) {
    const gd::sheet floor = gd::select_sheet(sim, "tap_floor", 2, 0.0, 2 * R);
    gd::io::progress_bar bar("tapping", progress_out);
    const double t0 = sim.time();
    // the count does not change while tapping: the whole bed's work without a reduction per step
    const double n = double(sim.total_count());
    double tw = 0;
    // the tapping has no resumable point: a stop signal ends the program here
    auto no_resume_point = [&](int signal) {
      throw graindem_programs::stopped_by_signal(
          signal, "the tapping stage has no resumable point; " +
                      std::string(o.from.empty() ? "DIR/poured.gdck holds the poured bed (--from it to tap again)"
                                                 : "tap again --from " + o.from));
    };
    gd::tap(sim, floor.mask, {.amplitude = 5e-4, .frequency = 30, .duration = o.tap}, [&](const auto& s) {
      tw += n;
      bar.update((s.time() - t0) / o.tap, s.time(), tw);
      // (this process's signal: a distributed run stops on the process that has it, which ends them all)
      if (const int signal = graindem_programs::stop_signal()) no_resume_point(signal);
    });
    bar.finish(sim.time(), tw);
    report << "tapping: floor sheet of " << floor.members << " particles, A = 0.5 mm, f = 30 Hz, " << o.tap << " s ("
           << tw / bar.elapsed() / 1e6 << " M particle-steps/s)\n";
    // The taps throw the bed up (peak acceleration A (2 pi f)^2, 11 times
    // lunar gravity): it lands before its top is trimmed, or particles still
    // in the air would be cut away. Checked every 5 ms, for at most 1 s.
    const double t_tap = sim.time();
    speeds v = bed_speeds(sim, whole);
    while (v.mean >= landed_speed && sim.time() - t_tap < 1.0) {
      sim.run(std::llround(0.005 / o.dt));
      v = bed_speeds(sim, whole);
      if (const int signal = signal_now()) no_resume_point(signal);
    }
    report << "  " << (v.mean < landed_speed ? "landed" : "still moving (trimmed anyway)") << " "
           << sim.time() - t_tap << " s after the last tap: mean speed " << v.mean << " m/s, max " << v.max
           << " m/s\n";
    const double trimmed = whole.sum(double(gd::trim_above(sim, o.tap_height).size()));
    final_height = o.tap_height;
    report << "  trim to " << o.tap_height << " m: " << trimmed << " removed, " << sim.total_count() << " remain\n";
  }

  // the prepared bed's meta: what shock and the analyses read from it
  auto bed_meta = [&] {
    std::ostringstream m;
    m << "preset " << (o.rate > 0 ? "custom" : pre.name) << "\nrate " << rate << "\nheight "
      << channel_example::exact(final_height) << "\nlength " << channel_example::exact(o.length) << "\nwidth "
      << channel_example::exact(o.width) << "\nseed " << o.seed << "\ntapped " << o.tap
      << "\ntorsion_torque " << (o.torsion_torque ? 1 : 0) << "\n" << o.contact().meta() << "made_by " << graindem_programs::version_text("prepare")
      << "\n" << o.world.meta();
    return m.str();
  };

  // settle: zero velocities every 25 ms until the mean force criterion
  if (!settle_resumed) settling_at = gd::settle_progress{};
  const double t_settle = settle_resumed ? settling_at.start_time : sim.time();
  gd::io::progress_bar bar("settling", progress_out,
                           o.settle_limit > 0 ? std::min(1.0, (sim.time() - t_settle) / o.settle_limit) : 0.0);
  const double settling = double(sim.total_count());
  // this invocation's particle-steps (its throughput)
  const double t_piece = sim.time();
  const std::size_t settle_builds = sim.rebuild_count(), settle_relists = sim.relist_count();
  auto settle_work = [&](double t) { return settling * std::round((t - t_piece) / sim.dt()); };
  // process 0's file; the others' stream stays empty
  std::optional<graindem_programs::output_file> settle_file;
  if (root) settle_file.emplace(fs::path(o.out) / "settle.csv");
  std::ostringstream unwritten;
  std::ostream& settle_csv = settle_file ? static_cast<std::ostream&>(*settle_file) : unwritten;
  settle_csv.precision(17);  // the settling history compared byte for byte between machines
  settle_csv << "time_s,mean_force_N,max_force_N,kinetic_energy_J\n";
  auto settle_row = [&](const gd::settle_sample& x) {
    settle_csv << x.time << ',' << x.mean_force << ',' << x.max_force << ',' << x.kinetic_energy << '\n';
  };
  for (const gd::settle_sample& x : settling_at.history) settle_row(x);  // a resumed settling's rows so far
  auto settle_checkpoint = [&] {
    gd::io::checkpoint_writer w;
    gd::io::put_simulation(w, sim);
    auto& st = w.section("settle");
    settling_at.save_state(st);
    st.put(final_height);
    st.put_string(report.str());
    w.section("meta").put_string(bed_meta());
    write_partial(w);
  };
  int stopped_by = 0;
  bool out_of_time = false;
  const gd::settle_result sr = gd::settle(
      sim, {.zero_every = 0.025, .threshold = o.threshold, .time_limit = o.settle_limit}, settling_at,
      [&](const auto& s, const gd::settle_sample& x) {
        settle_row(x);
        char v[96];
        std::snprintf(v, sizeof v, "mean |f| %.3g N, to reach %.3g N", x.mean_force, o.threshold);
        bar.set_detail(v);
        bar.update((s.time() - t_settle) / o.settle_limit, s.time(), settle_work(s.time()));
        return true;
      },
      // between zeroings, every 1 ms of simulated time: a stop, the wall-time budget, a periodic checkpoint
      [&](const auto& s) {
        stopped_by = signal_now();
        const double wall = wall_now();
        out_of_time = o.stop_after > 0 && wall > o.stop_after;
        const bool stop = stopped_by != 0 || out_of_time;
        if (stop || schedule.due(s.time(), wall, s.dt())) settle_checkpoint();
        return stop;
      },
      std::max<std::int64_t>(1, std::llround(1e-3 / sim.dt())));
  const double sw = settle_work(sim.time());
  if (sr.stopped) {
    bar.stop(std::min(1.0, sr.elapsed / o.settle_limit), sim.time(), sw);
    if (settle_file) settle_file->finish();
    const int status = stopped_by ? graindem_programs::stopped_status(stopped_by) : 0;
    if (!root) return status;
    const std::string why = stopped_by ? "by signal " + std::to_string(stopped_by) + " (" +
                                             graindem_programs::signal_name(stopped_by) + ")"
                                       : "at the wall-time budget";
    std::printf("\nsettling stopped %s at t = %.4f s, %.4f s into it: %s. Continue with --resume %s\n", why.c_str(),
                sim.time(), sr.elapsed, graindem_programs::throughput_text(sw, bar.elapsed()).c_str(),
                partial_path.c_str());
    if (log)
      log->note("settling stopped " + why + " " + std::to_string(sr.elapsed) + " s into it: " +
                graindem_programs::throughput_text(sw, bar.elapsed()) + "; continue with --resume " + partial_path);
    return status;
  }
  bar.finish(sim.time(), sw);
  if (settle_file) settle_file->finish();
  report << "settling: " << (sr.settled ? "reached" : "did not reach") << " mean |f| < " << o.threshold << " N after "
         << sr.elapsed << " s; last mean |f| " << sr.history.back().mean_force << " N, max "
         << sr.history.back().max_force << " N; " << rebuilds_text(sim, settle_builds, settle_relists)
         << "\n";

  // the prepared bed
  const std::string bed_path = (fs::path(o.out) / "bed.gdck").string();
  {
    gd::io::checkpoint_writer w;
    gd::io::put_simulation(w, sim);
    w.section("meta").put_string(bed_meta());
    if (root) w.write(bed_path);
  }
  // done: the checkpoints of its pieces are spent
  if (root)
    for (const std::string& p : {partial_path, previous_path}) fs::remove(p);
  const std::size_t lost = std::size_t(whole.sum(double(sim.lost().size())));
  // the bed as written, whole on process 0
  gd::particles gathered;
  const gd::particles* whole_bed_particles = whole.bed(gathered);
  if (!whole_bed_particles) return 0;
  const gd::particles& bed = *whole_bed_particles;

  // packing fraction on the 0.5 cm yz grid and delta0 against depth
  gd::io::dump_writer dump((fs::path(o.out) / "bed.dump").string());
  dump.write(bed, sim.box(), sim.step_count());
  const double phi = analyse(bed, sim.box(), o, pre, final_height, lost, report);
  graindem_programs::write_file(fs::path(o.out) / "report.txt", report.str());
  if (log) {  // the report's lines carry each stage's throughput
    std::istringstream lines(report.str());
    for (std::string l; std::getline(lines, l);) log->note("report: " + l);
  }
  std::fputs(report.str().c_str(), stdout);

  int status = 0;
  if (o.expect_phi > 0) {
    const double off = 100 * phi - o.expect_phi;
    std::printf("interior packing fraction %.2f %% against the expected %.2f %%: %+.2f points (tolerance %.2f)\n",
                100 * phi, o.expect_phi, off, o.tolerance);
    status = std::fabs(off) <= o.tolerance ? 0 : 3;
  }
  if (o.plot) {
    const std::string why = graindem_programs::plot_with("plot_packing.gp", o.plot_scripts, {{"dir", o.out}});
    if (!why.empty()) std::fprintf(stderr, "prepare: no figure: %s; the CSV files are written\n", why.c_str());
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  return channel_example::run_main(argc, argv, [](int argc, char** argv) {
    const auto parsed = parse(argc, argv, channel_example::is_root());
    if (const int* status = std::get_if<int>(&parsed)) return *status;
    const options& o = std::get<options>(parsed);
    const gd::channel::geometry geo{.length = o.length, .width = o.width, .gravity = o.world.gravity,
                                    .gravity_direction = o.world.gravity_vector_direction()};
    gd::simulation_options so{.dt = o.dt, .skin = 5e-4, .sort_every = 20, .relist_share = o.relist_share,
                              .threads = o.threads};
    // a bed from --from is loaded with the step it was made with, then goes on with --dt
    if (!o.from.empty()) so.dt = gd::saved_time_step(gd::io::checkpoint_reader(o.from).section("simulation"));
    // the pour's grains meet at up to the insertion speed plus their fall from the insertion plane
    const double g = std::max(0.0, o.world.vertical_gravity());
    o.world.check_time_step(o.dt, 2.0 + std::sqrt(2 * g * (o.height + 0.10)));
    std::optional<graindem_programs::run_log> log;
    graindem_programs::open_run_log(log, channel_example::is_root(), o.out, argc, argv,
                                    graindem_programs::version_text("prepare"));
    if (const std::string n = graindem_programs::threads_note(o.threads); !n.empty() && log) {
      std::fprintf(stderr, "prepare: %s\n", n.c_str());
      log->note(n);
    }
    const int status = channel_example::with_laws(o.contact(), [&](const auto& laws, const auto& materials) {
#if defined(GRAINDEM_EXAMPLE_MPI)
      auto sim = gd::channel::make(gd::mpi_slabs(MPI_COMM_WORLD, {}), gd::particles{}, geo, materials(o.world, true),
                                   so, laws);
#else
      auto sim = gd::channel::make(gd::particles{}, geo, materials(o.world, true), so, laws);
#endif
      return prepare(sim, o, log ? &*log : nullptr, materials);
    });
    if (log) {
      const int sig = graindem_programs::stop_signal();
      if (sig && status == graindem_programs::stopped_status(sig))
        log->finish(graindem_programs::stopped_text(sig), status);
      else
        log->finish(status);
    }
    return status;
  });
}
