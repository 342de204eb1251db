#pragma once
// One shock run of the seed paper, shared by the shock and sweep programs:
// load a prepared bed (a prepare checkpoint, or a LAMMPS/LIGGGHTS dump of a
// settled bed), start a P wave (virtual piston) or an S wave (virtual
// bender) at y = 0, record the in-situ sensors as the wave crosses the
// channel and the bed comes to rest, and analyse the record. The run is a
// template over the decomposition: the same code runs serially or on MPI
// processes (every process calls it; process 0 writes the files).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <graindem/analyze/sensor_record.hpp>
#include <graindem/analyze/grain_line.hpp>
#include <graindem/analyze/authors_rules.hpp>
#include <graindem/analyze/shock_analysis.hpp>
#include <graindem/drive/wave_generator.hpp>
#include <graindem/graindem.hpp>
#include <graindem/io/progress.hpp>
#include <graindem/io/vtk_xml.hpp>
#include <graindem/prepare/channel.hpp>
#include <graindem/prepare/settle.hpp>

#include "../common/checkpoint_schedule.hpp"
#include "../common/output_file.hpp"
#include "../common/stop_signals.hpp"
#include "cli.hpp"
#include "contact_choice.hpp"
#include "program_main.hpp"
#include "whole_bed.hpp"
#include "world_options.hpp"

namespace shock_example {

namespace gd = graindem;
namespace ga = graindem::analyze;
namespace fs = std::filesystem;

struct shock_options {
  std::string bed;                 // .gdck (prepare) or a dump
  std::string out = "out/shock";
  char wave = 'P';                 // P: virtual piston, S: virtual bender
  gd::wave::source_params source{.speed = 10};
  double frequency = 50e3;         // [Hz] bender
  double duration = 0.3;           // [s] after the shock starts
  // a dump (no contact history) is settled first, as prepare settles a bed:
  // velocities zeroed every 25 ms until the mean net force per particle is
  // below resettle_threshold, for at most resettle seconds (0: one step only)
  double resettle = 1.0;             // [s]
  double resettle_threshold = 1e-11;  // [N] the paper's criterion
  // the re-settling's time step: prepare's 1e-5 s, where the settled state
  // does not depend on it (docs/metre.md), not the shock's, which a weak
  // wave or a bender may need five or ten times finer (0: the shock's)
  double resettle_dt = 1e-5;  // [s]
  // the authors' shock script: `velocity all set 0 0 0` and one step before
  // the wave (translational velocities only, as LIGGGHTS' command does)
  bool zero_velocities = false;
  // the rolling spring resists twisting about the normal between grains too
  // (LIGGGHTS `torsionTorque on` in the pair style, as the authors' scripts)
  bool torsion_torque = false;
  double length = 0, width = 0, height = 0;  // [m] 0: from the bed
  ga::sampling when{};             // fine_every <= 0: scaled from the paper's for the channel length
  bool scale_sampling = true;
  // the sensor rows counted down from the grain line in whole bins, the
  // partial bin at the floor dropped, as the authors' MATLAB bins a frame
  // (analyze/grain_line.hpp); false: up from the floor, graindem's own
  bool bins_from_grain_line = false;
  ga::shock_analysis_params analysis{};
  std::vector<double> dump_at;     // [s] after the start: full dumps (LAMMPS text, and VTK if vtk)
  bool gzip_dumps = false;         // the dumps written gzip-compressed (dump_T.dump.gz, as LAMMPS' dump custom/gz)
  bool vtk = false;
  int threads = 0;
  // a rebuild lists again only the particles that moved while they are at
  // most this share of the bed (simulation_options::relist_share); the same
  // bits either way, so, like threads, not part of the run's identity
  double relist_share = 1.0 / 16;
  // the run stops (writing DIR/stopped.gdck) if a contact overlaps by more
  // than this fraction of the radius, checked every guard_every steps
  double max_overlap = 0.3;
  long guard_every = 1000;
  double dt = graindem::paper::time_step;  // [s] of the shock; a checkpoint of another step goes on with this one
  bool progress = true;
  // time each part of the step (simulation::set_profiling) and report it
  // per step at the end of the piece; like threads, not part of the run's identity
  bool profile = false;
  std::vector<std::int64_t> tracer_ids;
  // long runs in pieces: stop after this much wall time (0: never) with
  // DIR/resume.gdck, which a run with the same options and `resume` continues
  double stop_after = 0;  // [s]
  // [s] simulated time after the shock start at which to stop with
  // resume.gdck (0: none); not part of the run's identity, so a run paused
  // for a first analysis goes on with --resume toward its --duration
  double pause_at = 0;
  // a resumable checkpoint (DIR/resume.gdck, the one before it kept as
  // DIR/resume.previous.gdck) every so much simulated time after the start
  // and every so much wall time (0: none), the run going on; like pause_at,
  // not part of the run's identity
  double checkpoint_every = 0, checkpoint_every_wall = 0;  // [s]
  bool resume = false;
  // the material and gravity: the bed's recorded world (the paper's for a
  // bed that records none, or a dump) with these "world.<key>" values over
  // it (channel_example::world_inputs::overrides)
  std::map<std::string, std::string> world_overrides;
  // the Coulomb limit (coulomb_choice.hpp); empty: the bed's, else liggghts
  std::string coulomb;
  // LAMMPS' models in place of the paper's stack (contact_choice.hpp); empty: the bed's, else none
  std::string pair_granular, wall_granular;
  channel_example::contact_choice contact() const {
    return {coulomb.empty() ? "liggghts" : coulomb, torsion_torque, pair_granular, wall_granular};
  }
  std::string provenance;  // the program, version, commit and options: DIR/run.toml
};

struct bed_info {
  double length = 0, width = 0, height = 0;
  std::size_t particles = 0;
  double phi = 0;  // interior packing fraction at the start
  double dt = 0;   // [s] the step the bed was prepared with (0: a dump)
  // how settled it was when the wave started: mean net force per particle [N]
  double rest_force = std::nan("");
  double resettled = 0;        // [s] of settling a dump got here (0: none)
  bool resettle_reached = false;
  std::string source;
  int torsion_torque = -1;  // the bed's preparation twisted with it on (1) or off (0); -1: not recorded
  channel_example::world world;  // the material and gravity of the run
  std::string world_source;      // where they came from, in words
  std::string coulomb;           // the Coulomb limit of the run (empty: an analysis that does not know it)
  std::string contact_model;     // the run's contact model, as report lines (empty: an analysis that does not know it)
  double mean_radius = 0, largest_radius = 0;  // [m] of the bed's grains
};

struct shock_outcome {
  bed_info bed;
  ga::sensor_record record;
  ga::shock_result result;
  gd::wave::started started;
  std::size_t lost = 0;          // particles that left the channel, the ploughs apart
  std::size_t ploughs_left = 0;  // ploughing floor particles (--floor-in-piston) that left through the far wall
  std::size_t ploughs_removed = 0;  // of those, removed 2R past it
  double wall = 0, work = 0;  // [s], particle-steps
  // this piece's steps and neighbour-list rebuilds (process 0's), for the log
  std::int64_t piece_steps = 0;
  std::size_t piece_rebuilds = 0, piece_relists = 0;
  // with shock_options::profile: this piece's step parts (this process's) and its wall time
  gd::step_profile profile{};
  double piece_wall = 0;  // [s]
  std::string record_path;
  // stopped at the wall-time budget or at --pause-at (paused): nothing
  // analysed, continue from resume_path
  bool stopped = false, paused = false;
  int signal = 0;        // the signal that stopped it (stop_signals.hpp), 0: none
  std::size_t checkpoints_written = 0;  // periodic checkpoints in this piece (--checkpoint-every)
  double paused_at = 0;  // [s] after the shock start
  std::string resume_path;
  double progress_fraction = 0;
};

// Where a run stopped at its wall-time budget stands, beside its checkpoint:
// what the sensors, dumps and clock had reached, and the options that make
// the run, so that it is continued only as it was started.
struct resume_point {
  bed_info bed;
  gd::wave::started started;
  double t0 = 0;
  std::int64_t done = 0;         // steps since the source started
  std::size_t next_dump = 0;
  std::size_t samples = 0;       // in the sensor record
  double wall = 0, work = 0;     // [s], particle-steps so far
  std::map<std::int64_t, gd::vec3d> start;  // positions at t = 0 (dump displacements)
  std::size_t ploughs_removed = 0;           // past the far wall (--floor-in-piston)
};

// The run log's line for a finished analysis: where the results are, and
// whether the bed came to rest.
inline std::string results_note(const ga::shock_result& r) {
  return std::string("results: report.txt, summary.csv: the bed ") + (r.dz.at_rest ? "at rest" : "NOT at rest");
}

// The options that decide the run itself (not its analysis), as "key value" lines.
inline std::string run_fingerprint(const shock_options& o) {
  std::ostringstream f;
  f.precision(17);
  f << "bed " << o.bed << "\nwave " << o.wave << "\nspeed " << o.source.speed << "\nsheet " << int(o.source.sheet)
    << "\nends " << int(o.source.where) << "\nfrozen_floor " << o.source.freeze_floor
    << (o.source.floor_in_piston ? "\nfloor_in_piston 1" : "") << "\nhalf_depth "
    << o.source.half_depth << "\nfrequency " << o.frequency << "\nduration " << o.duration << "\nresettle "
    << o.resettle << ' ' << o.resettle_threshold << ' ' << o.resettle_dt << (o.zero_velocities ? "\nzero_velocities 1" : "")
    << (o.torsion_torque ? "\ntorsion_torque 1" : "") << "\nlength " << o.length << "\nwidth " << o.width << "\nheight " << o.height << "\ndt " << o.dt
    << "\nsampling " << o.scale_sampling << ' ' << o.when.fine_every << ' ' << o.when.fine_until << ' '
    << o.when.coarse_every << "\nmax_overlap " << o.max_overlap << "\nguard_every " << o.guard_every << "\nvtk "
    << o.vtk << "\ndump_at";
  for (double t : o.dump_at) f << ' ' << t;
  f << "\ntracers";
  for (std::int64_t id : o.tracer_ids) f << ' ' << id;
  f << '\n';
  for (const auto& [k, v] : o.world_overrides) f << k << ' ' << v << '\n';
  // (only where it is not LIGGGHTS', so runs stopped before the choice existed still resume)
  if (!o.coulomb.empty() && o.coulomb != "liggghts") f << "coulomb " << o.coulomb << '\n';
  if (!o.pair_granular.empty()) f << "pair_granular " << o.pair_granular << "\nwall_granular " << o.wall_granular << '\n';
  if (o.source.floor_height > 0) f << "floor_height " << o.source.floor_height << '\n';
  if (o.bins_from_grain_line) f << "bins_from grain_line\n";
  return f.str();
}

inline void write_resume_point(gd::io::binary_writer& w, const resume_point& r, const shock_options& o) {
  w.put_string(run_fingerprint(o));
  for (double v : {r.bed.length, r.bed.width, r.bed.height, r.bed.phi, r.bed.dt, r.t0, r.wall, r.work,
                   r.bed.rest_force, r.bed.resettled, double(r.bed.resettle_reached)})
    w.put(v);
  w.put_string(r.bed.source);
  w.put(std::uint64_t(r.bed.particles));
  w.put(r.started.source_mask);
  w.put(r.started.far_source_mask);
  w.put(r.started.floor_mask);
  for (std::size_t v : {r.started.source_particles, r.started.far_source_particles, r.started.floor_particles,
                        r.next_dump, r.samples})
    w.put(std::uint64_t(v));
  w.put(r.done);
  std::vector<std::int64_t> ids;
  std::vector<double> xyz;
  for (const auto& [id, x] : r.start) {
    ids.push_back(id);
    xyz.insert(xyz.end(), {x.x, x.y, x.z});
  }
  w.put_array(ids);
  w.put_array(xyz);
  // only in runs with it, so the checkpoints of runs without it keep their layout
  if (o.source.floor_in_piston) {
    w.put(r.started.floor_source_mask);
    w.put(std::uint64_t(r.started.floor_source_particles));
  }
}

inline resume_point read_resume_point(const gd::io::checkpoint_reader& ck, const shock_options& o) {
  if (!ck.has("shock"))
    throw gd::configuration_error("shock --resume: the checkpoint is not a stopped shock run's (no shock section)");
  auto r = ck.section("shock");
  const std::string saved = r.get_string("options"), given = run_fingerprint(o);
  if (saved != given) {
    const auto a = ga::parse_meta(saved), b = ga::parse_meta(given);
    std::string differ;
    for (const auto& [k, v] : a)
      if (!b.count(k) || b.at(k) != v) differ += "\n  " + k + ": started with '" + v + "', now '" + (b.count(k) ? b.at(k) : "") + "'";
    throw gd::configuration_error(gd::message(
        "shock --resume: give the options the run was started with; these differ:", differ));
  }
  resume_point p;
  double reached = 0;
  for (double* v : {&p.bed.length, &p.bed.width, &p.bed.height, &p.bed.phi, &p.bed.dt, &p.t0, &p.wall, &p.work,
                    &p.bed.rest_force, &p.bed.resettled, &reached})
    *v = r.get<double>("resume point");
  p.bed.resettle_reached = reached != 0;
  p.bed.source = r.get_string("bed");
  p.bed.particles = std::size_t(r.get<std::uint64_t>("particles"));
  p.started.source_mask = r.get<std::uint32_t>("source mask");
  p.started.far_source_mask = r.get<std::uint32_t>("far source mask");
  p.started.floor_mask = r.get<std::uint32_t>("floor mask");
  for (std::size_t* v : {&p.started.source_particles, &p.started.far_source_particles, &p.started.floor_particles,
                         &p.next_dump, &p.samples})
    *v = std::size_t(r.get<std::uint64_t>("resume counts"));
  p.done = r.get<std::int64_t>("steps done");
  std::vector<std::int64_t> ids;
  std::vector<double> xyz;
  r.get_array(ids, "start ids");
  r.get_array(xyz, "start positions");
  if (xyz.size() != 3 * ids.size()) r.fail("the start positions do not match their ids");
  for (std::size_t k = 0; k < ids.size(); ++k) p.start[ids[k]] = {xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]};
  if (ck.has("bed contact")) p.bed.torsion_torque = ck.section("bed contact").get<std::int32_t>("torsion torque");
  if (ck.has("ploughs")) p.ploughs_removed = std::size_t(ck.section("ploughs").get<std::uint64_t>("ploughs removed"));
  if (o.source.floor_in_piston) {
    p.started.floor_source_mask = r.get<std::uint32_t>("floor source mask");
    p.started.floor_source_particles = std::size_t(r.get<std::uint64_t>("floor source particles"));
  }
  return p;
}

// Why one of the options shock and sweep share cannot act in a run of
// them (empty: each can). An option with a default counts as given when it
// has another value, since a file written by --write-config holds every
// default.
inline std::string unused_option(const shock_options& o) {
  const shock_options defaults;
  std::ostringstream why;
  if (o.checkpoint_every > 0 && o.checkpoint_every >= o.duration)
    why << "--checkpoint-every " << o.checkpoint_every << " s is not shorter than the run (--duration " << o.duration
        << " s): no checkpoint would be written";
  else if (o.analysis.baseline_samples != defaults.analysis.baseline_samples &&
           o.analysis.arrival != ga::arrival_rule::baseline)
    why << "--baseline-samples is the baseline rule's; --arrival is not baseline";
  return why.str();
}

inline bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "key value" lines of a prepare checkpoint's meta section.
inline std::map<std::string, std::string> read_meta(const gd::io::checkpoint_reader& r) {
  if (!r.has("meta")) return {};
  auto s = r.section("meta");
  return ga::parse_meta(s.get_string("meta"));
}

// Per-particle columns for the full dumps: |f|, LIGGGHTS stress/atom
// (c_stress[1..6], pressure x volume) and displacement since the start.
struct dump_fields {
  std::vector<double> fmag, dx, dy, dz;
  std::array<std::vector<double>, 6> stress;
  std::vector<gd::io::extra_column> columns() const {
    std::vector<gd::io::extra_column> c{{"f_mag", &fmag}};
    for (int k = 0; k < 6; ++k) c.push_back({"c_stress[" + std::to_string(k + 1) + "]", &stress[std::size_t(k)]});
    for (const auto& [n, v] : {std::pair{"dx", &dx}, {"dy", &dy}, {"dz", &dz}}) c.push_back({n, v});
    return c;
  }
};

template <class Sim>
dump_fields fields_of(const Sim& sim, const std::map<std::int64_t, gd::vec3d>& start, double width) {
  const gd::particles& p = sim.state();
  const ga::particle_measures pm = ga::contact_measures(sim);
  dump_fields d;
  for (auto* v : {&d.fmag, &d.dx, &d.dy, &d.dz}) v->assign(p.size(), 0.0);
  for (auto& v : d.stress) v.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    d.fmag[i] = gd::norm(p.force(i));
    const auto s = ga::particle_stress(p, i, pm);
    for (std::size_t k = 0; k < 6; ++k) d.stress[k][i] = s[k];
    const auto it = start.find(p.id()[i]);
    if (it == start.end()) continue;
    gd::vec3d u = p.position(i) - it->second;
    u.x -= width * std::round(u.x / width);  // periodic x: the shortest image
    d.dx[i] = u.x;
    d.dy[i] = u.y;
    d.dz[i] = u.z;
  }
  return d;
}

// The measurement the analysis used, in words (measure_choices).
inline std::string measures_text(const ga::shock_result& r) {
  const ga::measure_choices& m = r.params.measures;
  std::string t = "measured over ";
  t += r.wholly_inside ? "the particles wholly inside each bin" : "every centre in each bin";
  t += r.overlap_per_particle ? ", overlap per particle (none: 0)" : ", overlap per contact";
  t += m.speed_of_mean_velocity ? ", v_m = |mean v|" : ", v_m = mean |v|";
  t += m.whole_series ? ", maxima over the whole series" : ", maxima from the arrival on";
  t += m.fit == ga::speed_fit_axis::position_on_time ? ", y fitted against t" : ", t fitted against y";
  return t;
}

// The whole bed's particles and dump columns on process 0 (`all`, `all_f`;
// true there).
template <class Sim>
bool gather_for_dump(const Sim& sim, const dump_fields& f, gd::particles& all, dump_fields& all_f) {
  const std::size_t n = sim.share_count();
  constexpr std::size_t F = 10;  // f_mag, six stresses, dx, dy, dz
  std::vector<double> extra(n * F), values;
  for (std::size_t i = 0; i < n; ++i) {
    const double row[F] = {f.fmag[i],      f.stress[0][i], f.stress[1][i], f.stress[2][i], f.stress[3][i],
                           f.stress[4][i], f.stress[5][i], f.dx[i],        f.dy[i],        f.dz[i]};
    std::copy(row, row + F, extra.begin() + std::ptrdiff_t(i * F));
  }
  if (!channel_example::whole_bed<Sim>{sim}.gather(all, extra, values)) return false;
  const std::size_t total = all.size();
  for (auto* v : {&all_f.fmag, &all_f.dx, &all_f.dy, &all_f.dz}) v->assign(total, 0.0);
  for (auto& v : all_f.stress) v.assign(total, 0.0);
  for (std::size_t k = 0; k < total; ++k) {
    const double* row = &values[k * F];
    all_f.fmag[k] = row[0];
    for (std::size_t c = 0; c < 6; ++c) all_f.stress[c][k] = row[1 + c];
    all_f.dx[k] = row[7];
    all_f.dy[k] = row[8];
    all_f.dz[k] = row[9];
  }
  return true;
}

// The run under one contact model (o's choice resolved: run_shock): laws a
// channel::laws_of<Law>, materials(world, pouring) its material table.
template <class Laws, class Materials, class Decomposition>
shock_outcome run_shock_as(shock_options o, Decomposition decomposition, const Laws& laws, const Materials& materials) {
  if (o.wave != 'P' && o.wave != 'S')
    throw gd::configuration_error(gd::message("shock: wave '", o.wave, "' is not P or S"));
  if (!(o.duration > 0)) throw gd::configuration_error(gd::message("shock: duration ", o.duration, " s"));
  shock_outcome out;
  bed_info& bed = out.bed;
  bed.source = o.bed;
  gd::simulation_options so{.dt = o.dt, .skin = 5e-4, .sort_every = 20, .relist_share = o.relist_share,
                            .threads = o.threads};
  // the guard checks the step against the grains meeting at twice v_p
  so.guard.expected_speed = o.source.speed;
  // the bed's (or the stopped run's) meta: its world, length, width, height
  std::map<std::string, std::string> bed_meta;

  // the bed and its geometry (a resumed run: from its own checkpoint)
  const std::string resume_path = (fs::path(o.out) / "resume.gdck").string();
  std::optional<gd::io::checkpoint_reader> ck;
  std::optional<gd::io::dump_frame> frame;
  std::optional<resume_point> resumed;
  const std::string previous_path = (fs::path(o.out) / "resume.previous.gdck").string();
  if (o.resume) {
    if (!fs::exists(resume_path) && !fs::exists(previous_path))
      throw gd::configuration_error(gd::message("shock --resume: ", resume_path,
                                                        " does not exist (the run was not stopped, or finished)"));
    // the newest intact checkpoint: resume.gdck, or where it cannot be read
    // (damaged after it was written) the one before it
    try {
      ck.emplace(resume_path);
    } catch (const std::exception& e) {
      if (!fs::exists(previous_path)) throw;
      if (channel_example::is_root())
        std::fprintf(stderr, "shock --resume: %s cannot be read (%s); going on from the checkpoint before it, %s\n",
                     resume_path.c_str(), e.what(), previous_path.c_str());
      ck.emplace(previous_path);
    }
    resumed = read_resume_point(*ck, o);
    bed = resumed->bed;
    so.dt = gd::saved_time_step(ck->section("simulation"));
    bed_meta = read_meta(*ck);
  } else if (ends_with(o.bed, ".gdck")) {
    ck.emplace(o.bed);
    // loaded with the step it was prepared with, then run with the shock's
    bed.dt = so.dt = gd::saved_time_step(ck->section("simulation"));
    bed_meta = read_meta(*ck);
    const auto& meta = bed_meta;
    auto from_meta = [&](const char* key, double given) {
      if (given > 0) return given;
      const auto it = meta.find(key);
      if (it == meta.end())
        throw gd::configuration_error(gd::message("shock: ", o.bed, " does not record the channel's ", key,
                                                          "; give it with --", key));
      return std::stod(it->second);
    };
    bed.length = from_meta("length", o.length);
    bed.width = from_meta("width", o.width);
    bed.height = from_meta("height", o.height);
    if (const auto it = meta.find("torsion_torque"); it != meta.end()) bed.torsion_torque = it->second == "1" ? 1 : 0;
  } else {
    frame = gd::io::read_last_frame(o.bed);
    bed.width = o.width > 0 ? o.width : frame->hi[0] - frame->lo[0];
    bed.length = o.length > 0 ? o.length : frame->hi[1] - frame->lo[1];
    if (frame->lo[0] != 0 || frame->lo[1] != 0)
      throw gd::configuration_error(gd::message("shock: the dump's box starts at x = ", frame->lo[0], ", y = ",
                                                        frame->lo[1], "; the channel runs from 0"));
  }
  bed.world = channel_example::resolved_world(bed_meta, o.world_overrides,
                                              resumed ? "the stopped run"
                                              : frame ? "the dump " + o.bed
                                                      : o.bed,
                                              &bed.world_source);
  const channel_example::world& world = bed.world;
  auto sim = gd::channel::make(std::move(decomposition), frame ? gd::io::to_particles(*frame) : gd::particles{},
                               {.length = bed.length, .width = bed.width, .gravity = world.gravity,
                                .gravity_direction = world.gravity_vector_direction()},
                               materials(world, false), so, laws);
  bed.coulomb = o.contact().lammps() ? "" : o.coulomb;
  bed.contact_model = o.contact().report_lines("  ");
  const channel_example::whole_bed<decltype(sim)> whole{sim};
  const bool root = whole.root();
  if (root) {
    fs::create_directories(o.out);
    if (!o.provenance.empty()) graindem_programs::write_file(fs::path(o.out) / "run.toml", o.provenance);
  }
  if (ck) {
    auto s = ck->section("simulation");
    sim.load_state(s);
    // the contacts listed before the sensors look at them (a distributed
    // run's processes take their shares with a setup evaluation; a serial
    // run keeps the checkpoint's list and forces)
    sim.refresh_contacts();
    if (o.dt != sim.dt()) sim.set_time_step(o.dt);
  } else if (o.resettle > 0) {
    // no contact history in a dump: the tangential springs load again while
    // the bed settles to the criterion
    const double shock_dt = sim.dt();
    if (o.resettle_dt > 0 && o.resettle_dt != shock_dt) sim.set_time_step(o.resettle_dt);
    // its progress shown (it can take longer than the wave), and a stop
    // signal honoured within 1 ms of simulated time, though with nothing
    // kept: this stage has no resumable point
    gd::io::progress_bar bar("re-settling the dump", root && o.progress ? stderr : nullptr);
    const double t_start = sim.time(), n = whole.sum(double(sim.share_count()));
    auto show = [&](double t) { bar.update((t - t_start) / o.resettle, t, n * std::round((t - t_start) / sim.dt())); };
    gd::settle_progress at;
    const gd::settle_result sr = gd::settle(
        sim, {.zero_every = std::min(0.025, o.resettle), .threshold = o.resettle_threshold, .time_limit = o.resettle},
        at,
        [&](const auto& s, const gd::settle_sample& x) {
          char v[96];
          std::snprintf(v, sizeof v, "mean |f| %.3g N, to reach %.3g N", x.mean_force, o.resettle_threshold);
          bar.set_detail(v);
          show(s.time());
          return true;
        },
        [&](const auto& s) {
          show(s.time());
          if (const int signal = int(whole.max(double(graindem_programs::stop_signal()))))
            throw graindem_programs::stopped_by_signal(
                signal, "the re-settling of a dump has no resumable point; nothing of this run is kept (start it "
                        "again, or give shock a settled checkpoint, prepare --from the dump's bed)");
          return false;
        },
        std::max<std::int64_t>(1, std::llround(1e-3 / sim.dt())));
    bar.finish(sim.time(), n * std::round((sim.time() - t_start) / sim.dt()));
    if (sim.dt() != shock_dt) sim.set_time_step(shock_dt);
    bed.resettled = sr.elapsed;
    bed.resettle_reached = sr.settled;
  } else {
    sim.run(1);  // forces and contacts of the dump's state (as LIGGGHTS' setup computes them)
  }
  if (!resumed && o.zero_velocities) {
    gd::particles& p = sim.modify();
    for (std::size_t i = 0; i < p.size(); ++i) p.set_velocity(i, {});
    sim.run(1);
  }
  // the grains' sizes: the theory takes the mean radius, the source and
  // floor sheets the largest (one layer of the largest grains)
  {
    double rsum = 0, rmin = std::numeric_limits<double>::infinity(), rmax = 0;
    for (std::size_t i = 0; i < sim.share_count(); ++i) {
      const double r = sim.state().radius(i);
      rsum += r;
      rmin = std::min(rmin, r);
      rmax = std::max(rmax, r);
    }
    const double n = whole.sum(double(sim.share_count()));
    bed.largest_radius = whole.max(rmax);
    const double smallest = -whole.max(-rmin);
    // one size: that radius exactly (a sum of n equal terms over n need not give it back)
    bed.mean_radius = smallest == bed.largest_radius ? smallest : whole.sum(rsum) / n;
  }
  const double R = bed.largest_radius;
  if (!resumed) {
    bed.particles = sim.total_count();
    if (!ck)
      bed.height = o.height > 0 ? o.height
                                : ga::sensor_columns({.y_lo = 0, .y_hi = bed.length, .bin = 0.005, .width = bed.width})
                                      .surface_height_of(sim);
    const ga::packing_report inner = ga::packing_fraction_of(
        sim, {.y_lo = 0, .y_hi = bed.length, .z_lo = 0, .z_hi = bed.height, .bin = 0.005, .width = bed.width}, 2);
    bed.phi = inner.mean;
    bed.rest_force = gd::rest_level(sim).mean_force;
  }

  // sensors: the paper's 1 ms / 10 ms schedule for 2 m, finer in proportion
  // for a shorter channel so the front is resolved the same per bin
  ga::sampling when = o.when;
  if (o.scale_sampling) {
    const double s = std::min(1.0, bed.length / 2.0);
    when.fine_every = 1e-3 * s;
    // and fine until even a 4 m/s wave has crossed a short channel
    when.fine_until = s < 1 ? bed.length / 4.0 : 0.25;
  }
  std::ostringstream meta;
  meta << "bed " << o.bed << "\nwave " << o.wave << "\nspeed " << o.source.speed << "\nlength " << bed.length
       << "\nwidth " << bed.width << "\nheight " << bed.height << "\nphi " << bed.phi << "\nparticles "
       << bed.particles << "\nduration " << o.duration << "\ndt " << o.dt << "\nradius_mean "
       << channel_example::exact(bed.mean_radius) << "\nradius_max "
       << channel_example::exact(bed.largest_radius) << "\nrest_force_N " << channel_example::exact(bed.rest_force)
       << "\nmade_by "
       << graindem_programs::version_text("shock") << "\n" << o.contact().meta()
       << world.meta();
  ga::record_layout layout{
      .grid = {.y_lo = 0, .y_hi = bed.length, .z_lo = 0, .z_hi = std::ceil(bed.height / 0.005 - 1e-9) * 0.005,
               .bin = 0.005, .width = bed.width, .inside_bins = true},
      .columns = {.y_lo = 0, .y_hi = bed.length, .bin = 0.005, .width = bed.width},
      .tracer_ids = o.tracer_ids,
      .meta = meta.str()};
  out.record_path = (fs::path(o.out) / "sensors.gdsn").string();
  std::optional<ga::sensor_set> sensor_store;
  std::map<std::int64_t, gd::vec3d> start;
  double t0 = sim.time();
  std::vector<double> dumps = o.dump_at;
  std::sort(dumps.begin(), dumps.end());
  std::size_t next_dump = 0;
  std::int64_t done = 0;
  double wall_before = 0, work_before = 0;
  if (resumed) {
    // every process reads the record so far (the analysis runs everywhere); process 0 appends to it
    sensor_store.emplace(root ? ga::sensor_set::resume(out.record_path, when, resumed->samples)
                              : ga::sensor_set::read_only(out.record_path, when, resumed->samples));
    start = resumed->start;
    t0 = resumed->t0;
    next_dump = resumed->next_dump;
    done = resumed->done;
    wall_before = resumed->wall;
    work_before = resumed->work;
    out.started = resumed->started;
  } else {
    if (o.bins_from_grain_line) {
      ga::bin_from_grain_line(layout, ga::grain_line_of(sim, {.width = bed.width}));
    }
    // N_h from the whole bed's mean radius
    layout.columns.top = ga::sensor_columns(layout.columns).top_count_of(sim);
    // the authors' column heights: the same N_h particles all along the run
    layout.tracked_ids = ga::tracked_columns::of(layout.columns, layout.columns.top, sim).ids();
    sensor_store.emplace(layout, sim.state(), when, root ? out.record_path : std::string{});
    for (std::size_t i = 0; i < sim.state().size(); ++i) start[sim.state().id()[i]] = sim.state().position(i);
  }
  ga::sensor_set& sensors = *sensor_store;
  if (!resumed) sensors.take(sim, t0);  // t = 0: the settled bed before the source moves

  // ParaView: each dump as a .vtp frame in frames.pvd (part 0), the floor and
  // the end walls (part 1, walls.vtp: label 0 the floor, 1 the end walls),
  // and the source sheet where it is at each frame after the start (part 2:
  // the box around its particles, its face towards the bed). The walls are
  // one file listed at every frame's time: ParaView's PVD reader shows at a
  // time only the entries of that time, so walls listed once at t = 0 would
  // vanish from every later frame.
  std::optional<gd::io::pvd_series> series;
  auto write_vtk_frame = [&](const gd::particles& all, const dump_fields& f, double t, const std::string& name) {
    const fs::path dir(o.out);
    if (!series) {
      series.emplace((dir / "frames.pvd").string(), resumed.has_value());
      if (!series->has("walls.vtp")) {
        const double top = 2 * bed.height;  // the open top: walls drawn to twice the fill height
        gd::io::write_vtp_polygons(
            (dir / "walls.vtp").string(),
            {gd::io::axis_rectangle(2, 0, {0, 0, 0}, {bed.width, bed.length, 0}, 0),
             gd::io::axis_rectangle(1, 0, {0, 0, 0}, {bed.width, 0, top}, 1),
             gd::io::axis_rectangle(1, bed.length, {0, 0, 0}, {bed.width, 0, top}, 1)},
            0, "wall");
      }
    }
    gd::io::write_vtp_particles((dir / (name + ".vtp")).string(), all, t, f.columns());
    series->add(t, name + ".vtp", 0);
    series->add(t, "walls.vtp", 1);
    std::vector<gd::io::vtk_polygon> sheets;
    for (std::uint32_t mask : {out.started.source_mask, out.started.far_source_mask}) {
      if (!mask) continue;
      gd::vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      for (std::size_t i = 0; i < all.size(); ++i)
        if (all.groups()[i] & mask) {
          const gd::vec3d x = all.position(i);
          const double r = all.radius(i);
          lo = {std::min(lo.x, x.x - r), std::min(lo.y, x.y - r), std::min(lo.z, x.z - r)};
          hi = {std::max(hi.x, x.x + r), std::max(hi.y, x.y + r), std::max(hi.z, x.z + r)};
        }
      if (lo.x > hi.x) continue;
      const bool near_end = mask == out.started.source_mask;
      sheets.push_back(gd::io::axis_rectangle(1, near_end ? hi.y : lo.y, lo, hi, near_end ? 0 : 1));
    }
    if (!sheets.empty()) {
      gd::io::write_vtp_polygons((dir / ("source_" + name.substr(5) + ".vtp")).string(), sheets, t, "sheet");
      series->add(t, "source_" + name.substr(5) + ".vtp", 2);
    }
  };
  auto write_dump = [&](const auto& s) {
    gd::particles all;
    dump_fields f;
    if (!gather_for_dump(s, fields_of(s, start, bed.width), all, f)) return;
    char name[64];
    std::snprintf(name, sizeof name, "dump_%.6f", s.time() - t0);
    gd::io::dump_writer w((fs::path(o.out) / (std::string(name) + (o.gzip_dumps ? ".dump.gz" : ".dump"))).string(),
                          {"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"});
    w.write(all, s.box(), s.step_count(), f.columns());
    w.close();  // a .gz dump: gzip has finished it before the run goes on
    if (o.vtk) write_vtk_frame(all, f, s.time() - t0, name);
  };

  if (!resumed) {
    // a dump at t = 0 shows the bed before the source moves
    while (next_dump < dumps.size() && dumps[next_dump] <= 0.5 * sim.dt()) {
      write_dump(sim);
      ++next_dump;
    }
    const gd::wave::channel_frame cf{.length = bed.length, .surface = bed.height, .radius = R, .x_origin = 0,
                                     .width = bed.width};
    if (o.wave == 'P') out.started = gd::wave::virtual_piston{o.source}.start(sim, cf);
    else out.started = gd::wave::virtual_bender{o.source, o.frequency}.start(sim, cf);
  }

  const std::int64_t steps = std::llround(o.duration / sim.dt()), done_before = done;
  const std::size_t rebuilds_before = sim.rebuild_count(), relists_before = sim.relist_count();
  if (o.profile) sim.set_profiling(true);
  const gd::stability_guard guard({.max_overlap = o.max_overlap, .every = o.guard_every});
  gd::io::progress_bar bar(o.wave == 'P' ? "P wave" : "S wave", root ? stderr : nullptr,
                           double(done_before) / double(steps));
  const std::int64_t chunk = std::max<std::int64_t>(1, std::llround(1e-3 / sim.dt()));
  channel_example::counter work;
  // ploughs past the far wall removed so far, on this process (a resumed run's on process 0)
  double ploughs_removed = resumed && root ? double(resumed->ploughs_removed) : 0;
  // the periodic checkpoints (--checkpoint-every, --checkpoint-every-wall), at multiples of the period after the start
  graindem_programs::checkpoint_schedule schedule(o.checkpoint_every, o.checkpoint_every_wall, sim.time() - t0);
  std::size_t checkpoints_written = 0;
  while (done < steps) {
    const std::int64_t n = std::min(chunk, steps - done);
    gd::run_guarded(sim, n, guard, (fs::path(o.out) / "stopped.gdck").string(), [&](auto& s) {
      sensors.observe(s, t0);
      work(s);
      while (next_dump < dumps.size() && s.time() - t0 >= dumps[next_dump] - 0.5 * s.dt()) {
        write_dump(s);
        ++next_dump;
      }
    });
    done += n;
    // Ploughs (--floor-in-piston) past the far wall's plane have left the
    // channel and nothing there feels them (LIGGGHTS deletes them as they
    // leave its box); kept, their flight at v_p would ask for a list rebuild
    // every few steps for the rest of the run.
    if (out.started.floor_source_mask) {
      const std::uint32_t m = out.started.floor_source_mask;
      const double beyond = bed.length + 2 * R;
      auto gone = [&](std::size_t i) {
        return (sim.state().groups()[i] & m) && sim.state().position(i).y > beyond;
      };
      double any = 0;
      for (std::size_t i = 0; i < sim.owned_count() && !any; ++i) any = gone(i);
      if (whole.max(any) > 0) ploughs_removed += double(sim.remove_particles(gone).size());
    }
    // the whole bed's particle-steps: the processes' shares at the start of the run
    if (o.progress)
      bar.update(double(done) / double(steps), sim.time() - t0, double(bed.particles) * double(done - done_before));
    // process 0's clock decides, so every process stops at the same step
    // (the simulated clock is the same on every process; the wall clock is process 0's)
    const bool pause = o.pause_at > 0 && sim.time() - t0 >= o.pause_at - 0.5 * sim.dt();
    // a stop signal on any process stops every one at this step
    const int signal = int(whole.max(double(graindem_programs::stop_signal())));
    const double wall_now = whole.max(root ? bar.elapsed() : 0.0);
    const bool out_of_time = o.stop_after > 0 && wall_now > o.stop_after;
    const bool stop = done < steps && (pause || out_of_time || signal != 0);
    const bool periodic = done < steps && schedule.due(sim.time() - t0, wall_now, sim.dt());
    if (stop || periodic) {
      const resume_point at{.bed = bed, .started = out.started, .t0 = t0, .done = done, .next_dump = next_dump,
                            .samples = sensors.record().samples(), .wall = wall_before + whole.max(bar.elapsed()),
                            .work = work_before + whole.sum(work.work), .start = start};
      gd::io::checkpoint_writer w;
      gd::io::put_simulation(w, sim);
      write_resume_point(w.section("shock"), at, o);
      // a section of its own, so stopped runs written before it still resume
      const double removed = whole.sum(ploughs_removed);
      if (o.source.floor_in_piston) w.section("ploughs").put(std::uint64_t(removed));
      if (bed.torsion_torque >= 0) w.section("bed contact").put(std::int32_t(bed.torsion_torque));
      w.section("meta").put_string(layout.meta);
      if (root) {
        // the last two kept: the one being replaced stays whole until the new one is in place
        graindem_programs::keep_as_previous(resume_path, previous_path);
        w.write(resume_path);
      }
      ++checkpoints_written;
      if (!stop) continue;
      out.stopped = true;
      out.paused = pause && signal == 0;
      out.signal = signal;
      out.paused_at = sim.time() - t0;
      out.work = at.work;
      out.piece_steps = done - done_before;
      out.piece_rebuilds = sim.rebuild_count() - rebuilds_before;
      out.piece_relists = sim.relist_count() - relists_before;
      out.profile = sim.profile();
      out.piece_wall = whole.max(bar.elapsed());
      out.bed = bed;
      out.wall = at.wall;
      out.resume_path = resume_path;
      out.progress_fraction = double(done) / double(steps);
      if (o.progress)
        bar.stop(out.progress_fraction, sim.time() - t0, double(bed.particles) * double(done - done_before));
      return out;
    }
  }
  // (collective: every process sums, whether or not it shows progress)
  const double piece_work = whole.sum(work.work);
  out.work = work_before + piece_work;
  out.piece_steps = done - done_before;
  out.piece_rebuilds = sim.rebuild_count() - rebuilds_before;
  out.piece_relists = sim.relist_count() - relists_before;
  if (o.progress) bar.finish(sim.time() - t0, piece_work);
  out.profile = sim.profile();
  out.piece_wall = whole.max(bar.elapsed());
  out.wall = wall_before + whole.max(bar.elapsed());
  // the ploughing floor particles (--floor-in-piston) leave through the far
  // wall by design: counted apart from the particles the bed lost
  double ploughs_lost = 0, ploughs_out = 0;
  for (const gd::lost_particle& l : sim.lost()) ploughs_lost += (l.last_state.groups & out.started.floor_source_mask) != 0;
  if (out.started.floor_source_mask)  // past the far wall (the channel's y axis is open: they move on, felt by nothing)
    for (std::size_t i = 0; i < sim.owned_count(); ++i)
      ploughs_out += (sim.state().groups()[i] & out.started.floor_source_mask) && sim.state().position(i).y > bed.length;
  const std::size_t lost_ploughs = std::size_t(whole.sum(ploughs_lost));
  out.ploughs_removed = std::size_t(whole.sum(ploughs_removed));
  out.ploughs_left = lost_ploughs + std::size_t(whole.sum(ploughs_out)) + out.ploughs_removed;
  out.lost = std::size_t(whole.sum(double(sim.lost().size()))) - lost_ploughs;
  {
    gd::io::checkpoint_writer w;
    gd::io::put_simulation(w, sim);
    w.section("meta").put_string(layout.meta);
    if (root) w.write((fs::path(o.out) / "final.gdck").string());
  }
  // finished: the checkpoints of its pieces are spent
  if (root)
    for (const std::string& p : {resume_path, previous_path})
      if (resumed || checkpoints_written) fs::remove(p);
  out.checkpoints_written = checkpoints_written;

  out.record = sensors.record();
  ga::shock_analysis_params ap = o.analysis;
  ap.length = bed.length;
  ap.fill_height = bed.height;
  ap.packing_fraction = bed.phi;
  ap.material = world.bed_material(bed.mean_radius);
  // the frozen floor sheet's row is left out of the depth means unless asked for
  ap.floor_sheet = ap.floor_sheet < 0 || !o.source.freeze_floor ? 0.0 : 2 * R;
  out.result = ga::analyze_shock(out.record, ap);
  return out;
}

// The Coulomb limit a run uses: the one given, else the one its bed (or the
// stopped run it continues) records, else LIGGGHTS'.
// The contact model of a run: as given, else the bed's (or the stopped run's), else the paper's stack with
// LIGGGHTS' Coulomb limit.
inline void resolve_contact(shock_options& o) {
  const std::string path = o.resume ? (fs::path(o.out) / "resume.gdck").string() : o.bed;
  if (ends_with(path, ".gdck") && fs::exists(path)) {
    const auto meta = read_meta(gd::io::checkpoint_reader(path));
    // a bed's contacts go on under the models that made them (its checkpoint holds their history)
    const auto recorded = meta.find("pair_granular");
    const std::string bed_words = recorded == meta.end() ? "" : recorded->second;
    if (!o.pair_granular.empty() && o.pair_granular != bed_words)
      throw gd::configuration_error(gd::message(
          "shock: --pair-granular \"", o.pair_granular, "\" differs from the models ", path, " was made with (",
          bed_words.empty() ? std::string("the paper's stack") : "pair_coeff * * " + bed_words,
          "): a checkpoint goes on under its own models; give a dump (--bed FILE.dump) to start afresh"));
    channel_example::contact_choice c{o.coulomb, o.torsion_torque, o.pair_granular, o.wall_granular};
    c.take_meta(meta, !o.coulomb.empty(), !o.pair_granular.empty());
    o.coulomb = c.coulomb;
    o.pair_granular = c.pair_granular;
    o.wall_granular = c.wall_granular;
  }
  if (o.coulomb.empty()) o.coulomb = "liggghts";
}

// One shock run (serial, or every process of a distributed one).
template <class Decomposition = gd::serial_decomposition>
shock_outcome run_shock(shock_options o, Decomposition decomposition = {}) {
  resolve_contact(o);
  return channel_example::with_laws(o.contact(), [&](const auto& laws, const auto& materials) {
    return run_shock_as(o, std::move(decomposition), laws, materials);
  });
}

// The paper's wave-sweep table columns (wave_sweep.csv), then the theory.
inline const char* summary_header() {
  return "wave,v_p_m_s,phi0_pct,delta0_um,cw_mean,cw_sigma,cp_mean,cp_sigma,vm_mm_s,vm_sigma,delta_m_um,"
         "delta_m_sigma,vm_over_cp_e3,dz_mm,dz_sigma_mm,drho_pct,c0_predicted_m_s,mach,soliton_m_s,z_loft_m,"
         "particles,lost,dz_drift_mm,at_rest,cw_depths,cp_depths,rest_force_N,dz_reselected_mm,dz_reselected_sigma_mm";
}
using channel_example::exact;

// One record analysed under each definition in turn: the paper's (the
// base, as given), each of its choices alone set back to graindem's first
// one, all of them so, and the authors' arrival rule and signal, so the
// effect of each choice on the results is measured on the same run.
// Returns a markdown table; writes the same as CSV to `csv`.
inline std::string measurement_choices_table(const ga::sensor_record& rec, const ga::shock_analysis_params& base,
                                             const std::string& csv) {
  struct variant {
    std::string name;
    ga::shock_analysis_params p;
  };
  std::vector<variant> v{{"as given", base}};
  auto with = [&](const std::string& name, auto change) {
    ga::shock_analysis_params p = base;
    change(p);
    v.push_back({name, p});
  };
  with("every centre in a bin", [](auto& p) { p.measures.wholly_inside = false; });
  with("overlap per contact", [](auto& p) { p.measures.overlap_per_particle = false; });
  with("v_m = mean |v|", [](auto& p) { p.measures.speed_of_mean_velocity = false; });
  with("maxima after the arrival", [](auto& p) { p.measures.whole_series = false; });
  with("t fitted against y", [](auto& p) { p.measures.fit = ga::speed_fit_axis::time_on_position; });
  with("all of graindem's first definitions", [](auto& p) { p.measures = ga::centre_binned_measures(); });
  with("arrival: baseline of the first samples", [](auto& p) { p.arrival = ga::arrival_rule::baseline; });
  with("arrival: the front (first reaching 10x, interpolated)", [](auto& p) { p.arrival = ga::arrival_rule::front; });
  with("arrival on |mean F_y|, baseline (the authors')", [](auto& p) {
    p.arrival = ga::arrival_rule::baseline;
    p.arrival_on_force_y = true;
  });
  std::ostringstream md, c;
  md << "| definition | c_w [m/s] | c_p [m/s] | delta0 [um] | delta_m [um] | v_m [mm/s] | Delta z [mm] |\n"
     << "|---|---|---|---|---|---|---|\n";
  c << "definition,cw_mean,cw_sigma,cp_mean,cp_sigma,delta0_um,delta_m_um,delta_m_sigma_um,vm_mm_s,vm_sigma_mm_s,"
       "dz_mm,dz_sigma_mm\n";
  auto add_row = [&](const std::string& name, const ga::shock_result& r) {
    char line[512];
    auto pm = [](double m, double s, double k) {
      char b[64];
      if (std::isfinite(m)) std::snprintf(b, sizeof b, "%.3f +- %.3f", k * m, k * s);
      else std::snprintf(b, sizeof b, "unreliable");
      return std::string(b);
    };
    std::string cell;  // a | in a name would end a markdown cell
    for (char ch : name) cell += ch == '|' ? std::string("\\|") : std::string(1, ch);
    std::snprintf(line, sizeof line, "| %s | %s | %s | %.3f | %s | %s | %s |\n", cell.c_str(),
                  pm(r.cw.mean, r.cw.sigma, 1).c_str(), pm(r.cp.mean, r.cp.sigma, 1).c_str(), 1e6 * r.delta0.mean,
                  pm(r.delta_m_mean.mean, r.delta_m_mean.sigma, 1e6).c_str(),
                  pm(r.v_m_mean.mean, r.v_m_mean.sigma, 1e3).c_str(), pm(r.dz.mean, r.dz.sigma, 1e3).c_str());
    md << line;
    c << '"' << name << '"';
    for (double q : {r.cw.mean, r.cw.sigma, r.cp.mean, r.cp.sigma, 1e6 * r.delta0.mean, 1e6 * r.delta_m_mean.mean,
                     1e6 * r.delta_m_mean.sigma, 1e3 * r.v_m_mean.mean, 1e3 * r.v_m_mean.sigma, 1e3 * r.dz.mean,
                     1e3 * r.dz.sigma})
      c << ',' << exact(q);
    c << '\n';
  };
  for (const variant& x : v) add_row(x.name, ga::analyze_shock(rec, x.p));
  // the authors' MATLAB to the letter (analyze/authors_rules.hpp), on the same windows
  const auto meta = rec.meta();
  if (const auto speed = meta.find("speed"); speed != meta.end() && std::strtod(speed->second.c_str(), nullptr) > 0)
    add_row("the authors' MATLAB, rule by rule (delta_m, v_m, Delta z over columns 61-71)",
            ga::analyze_shock_authors(rec, base, {.source_speed = std::strtod(speed->second.c_str(), nullptr)}));
  graindem_programs::write_file(csv, c.str());
  return md.str();
}

inline std::string summary_row(const shock_outcome& o, char wave, double speed) {
  const ga::shock_result& r = o.result;
  std::string line(1, wave);
  for (double v : {speed, 100 * o.bed.phi, 1e6 * r.delta0.mean, r.cw.mean, r.cw.sigma, r.cp.mean, r.cp.sigma,
                   1e3 * r.v_m_mean.mean, 1e3 * r.v_m_mean.sigma, 1e6 * r.delta_m_mean.mean,
                   1e6 * r.delta_m_mean.sigma, 1e3 * r.v_m_mean.mean / r.cp.mean, 1e3 * r.dz.mean, 1e3 * r.dz.sigma,
                   r.dz.density_change, r.c0_predicted, r.mach, r.soliton, r.z_loft})
    line += "," + exact(v);
  line += "," + std::to_string(o.bed.particles) + "," + std::to_string(o.lost) + "," + exact(1e3 * r.dz.drift) + "," +
          std::to_string(int(r.dz.at_rest)) + "," + std::to_string(r.cw_depths) + "," + std::to_string(r.cp_depths) +
          "," + exact(o.bed.rest_force) + "," + exact(1e3 * r.dz_reselected.mean) + "," +
          exact(1e3 * r.dz_reselected.sigma);
  return line;
}
// A run's summary.csv, by column name (nan where the run could not
// measure a value, e.g. c_p of a run too short for the front to be fitted).
struct summary {
  std::vector<std::string> names, values;
  double operator[](const std::string& name) const {
    for (std::size_t k = 0; k < names.size() && k < values.size(); ++k)
      if (names[k] == name) return std::strtod(values[k].c_str(), nullptr);
    throw gd::io_error(gd::message("summary.csv has no column ", name));
  }
};
inline summary read_summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.csv");
  std::string header, row;
  if (!std::getline(in, header) || !std::getline(in, row))
    throw gd::io_error(gd::message("cannot read ", dir, "/summary.csv"));
  return {channel_cli::split(header), channel_cli::split(row)};
}
// The summary of a run in memory, read as its summary.csv would be.
inline summary summary_of(const shock_outcome& o, char wave, double speed) {
  return {channel_cli::split(summary_header()), channel_cli::split(summary_row(o, wave, speed))};
}
// CSVs and the report of one run, in dir.
inline std::string write_results(const shock_outcome& o, const shock_options& opt, const std::string& dir) {
  const ga::shock_result& r = o.result;
  const ga::sensor_record& rec = o.record;
  const std::size_t ny = rec.ny();
  // the bins' particles and overlaps as the analysis measured them
  const std::size_t q_overlap = rec.quantity(r.overlap_quantity), q_count = rec.quantity(r.count_quantity);
  {
    graindem_programs::output_file f(fs::path(dir) / "arrivals.csv");
    f << "y_m,z_m,depth_m,count0,arrival_s,delta0_m,delta_m_m,v_m_m_s\n";
    f.precision(10);
    for (std::size_t k = 0; k < rec.nz(); ++k)
      for (std::size_t j = 0; j < ny; ++j) {
        const std::size_t b = k * ny + j;
        f << rec.y_center(j) << ',' << rec.z_center(k) << ',' << o.bed.height - rec.z_center(k) << ','
          << rec.value(0, q_count, b) << ',' << r.arrival[b] << ',' << rec.value(0, q_overlap, b) << ','
          << r.delta_m[b] << ',' << r.v_m[b] << '\n';
      }
    f.finish();
  }
  {
    graindem_programs::output_file f(fs::path(dir) / "depth.csv");
    f << "depth_m,z_m,count0,arrivals,cw_m_s,cw_error_m_s,cw_points,cw_rejected,cp_m_s,cp_error_m_s,cp_points,"
         "cp_rejected,delta0_m,delta_m_m,v_m_m_s,delta_m_over_delta0,cw_reliable,cp_reliable\n";
    f.precision(10);
    for (const ga::depth_row& d : r.rows)
      f << d.depth << ',' << d.z << ',' << d.count << ',' << d.arrivals << ',' << d.cw.speed << ',' << d.cw.speed_error
        << ',' << d.cw.points << ',' << d.cw.rejected << ',' << d.cp.speed << ',' << d.cp.speed_error << ','
        << d.cp.points << ',' << d.cp.rejected << ',' << d.delta0 << ',' << d.delta_m << ',' << d.v_m << ','
        << d.delta_m / d.delta0 << ',' << d.cw.reliable << ',' << d.cp.reliable << '\n';
    f.finish();
  }
  {
    // along y: mean delta_m over the rows used against their mean delta0
    // (a ratio of means: a near-empty bin's tiny delta0 does not dominate)
    graindem_programs::output_file f(fs::path(dir) / "profile.csv");
    f << "y_m,delta0_m,delta_m_m,delta_m_over_delta0,v_m_m_s,dz_m\n";
    f.precision(10);
    for (std::size_t j = 0; j < ny; ++j) {
      double d0 = 0, dm = 0, v = 0;
      std::size_t n = 0;
      for (const ga::depth_row& d : r.rows) {
        const std::size_t b = d.k * ny + j;
        if (!std::isfinite(r.delta_m[b])) continue;
        d0 += rec.value(0, q_overlap, b);
        dm += r.delta_m[b];
        v += r.v_m[b];
        ++n;
      }
      const double nan = std::nan("");
      f << rec.y_center(j) << ',' << (n ? d0 / double(n) : nan) << ',' << (n ? dm / double(n) : nan) << ','
        << (n && d0 > 0 ? dm / d0 : nan) << ',' << (n ? v / double(n) : nan) << ','
        << (j < r.dz.dz.size() ? r.dz.dz[j] : nan) << '\n';
    }
    f.finish();
  }
  {
    // the surface over time (the paper's figure of height against time):
    // per sample, the mean and sigma over the measurement region of each
    // column's height above its t = 0 height, of the same particles and of
    // the re-selected top N_h
    graindem_programs::output_file f(fs::path(dir) / "height_vs_time.csv");
    f << "t_s,dz_mean_m,dz_sigma_m,dz_reselected_mean_m,columns\n";
    f.precision(10);
    for (std::size_t k = 0; k < rec.samples(); ++k) {
      std::vector<double> same, resel;
      for (std::size_t c = 0; c < rec.columns(); ++c) {
        const double y = rec.column_center(c);
        if (y < r.params.margin || y > r.params.length - r.params.margin) continue;
        if (rec.has_tracked()) same.push_back(rec.tracked_height(k, c) - rec.tracked_height(0, c));
        resel.push_back(rec.height(k, c) - rec.height(0, c));
      }
      const ga::mean_sigma a = ga::mean_and_sigma(rec.has_tracked() ? same : resel), b = ga::mean_and_sigma(resel);
      f << rec.times()[k] << ',' << a.mean << ',' << a.sigma << ',' << b.mean << ',' << a.n << '\n';
    }
    f.finish();
  }
  {
    graindem_programs::output_file f(fs::path(dir) / "dilation.csv");
    f << "y_m,h0_m,h_end_m,dz_m,in_region,dz_reselected_m\n";
    f.precision(10);
    const std::size_t last = rec.samples() - 1;
    for (std::size_t c = 0; c < rec.columns(); ++c) {
      const double y = rec.column_center(c);
      f << y << ',' << (r.dz_tracked ? rec.tracked_height(0, c) : rec.height(0, c)) << ','
        << (r.dz_tracked ? rec.tracked_height(last, c) : rec.height(last, c)) << ',' << r.dz.dz[c] << ','
        << (y >= r.params.margin && y <= r.params.length - r.params.margin) << ',' << r.dz_reselected.dz[c] << '\n';
    }
    f.finish();
  }
  {
    graindem_programs::output_file f(fs::path(dir) / "summary.csv");
    f << summary_header() << '\n' << summary_row(o, opt.wave, opt.source.speed) << '\n';
    f.finish();
  }
  std::ostringstream t;
  char line[1024], phi_text[64] = "phi0 not known (give --phi)";
  if (o.bed.phi > 0) std::snprintf(phi_text, sizeof phi_text, "phi0 %.2f %% (interior)", 100 * o.bed.phi);
  std::snprintf(line, sizeof line,
                "graindem shock: %c wave, v_p = %g m/s, bed %s\n  channel %.3g m x %.3g m, fill height %.4g m, %zu "
                "particles, %s\n",
                opt.wave, opt.source.speed, o.bed.source.c_str(), o.bed.length, o.bed.width, o.bed.height,
                o.bed.particles, phi_text);
  t << line;
  if (!opt.provenance.empty())  // its first line: "# program (graindem version, commit ...)"
    t << "  made by " << opt.provenance.substr(2, opt.provenance.find('\n') - 2) << "; its options: " << dir
      << "/run.toml\n";
  if (!o.bed.world_source.empty())
    t << "  material and world (" << o.bed.world_source << "): " << o.bed.world.describe() << "\n";
  if (o.wall > 0) {
    char floor_height[80] = "";
    if (opt.source.freeze_floor && opt.source.floor_height > 0)
      std::snprintf(floor_height, sizeof floor_height, ", z < %.4g mm (--frozen-floor-height)",
                    opt.source.floor_height * 1e3);
    char ploughs[240] = "";
    if (opt.source.floor_in_piston)
      std::snprintf(ploughs, sizeof ploughs,
                    "; %zu floor particles of the sheet plough on at v_p, force-free (--floor-in-piston), %zu of them "
                    "left through the far wall (%zu removed 2R past it)",
                    o.started.floor_source_particles, o.ploughs_left, o.ploughs_removed);
    std::snprintf(line, sizeof line,
                "  source: %zu particles (floor sheet of %zu frozen: %s%s%s); %.3g s simulated in %.0f s of wall time, %.2f "
                "M particle-steps/s; %zu samples; %zu particles lost\n",
                o.started.source_particles, o.started.floor_particles, opt.source.freeze_floor ? "yes" : "no",
                floor_height, ploughs,
                opt.duration, o.wall, o.work / std::max(o.wall, 1e-9) / 1e6, rec.samples(), o.lost);
    t << line;
  } else {
    std::snprintf(line, sizeof line, "  %zu samples over %.4g s\n", rec.samples(), rec.times().back());
    t << line;
  }
  {
    char resettled[160] = "";
    if (o.bed.resettled > 0)
      std::snprintf(resettled, sizeof resettled, "; the dump was re-settled for %.3g s at dt = %g s and %s %g N",
                    o.bed.resettled, opt.resettle_dt > 0 ? opt.resettle_dt : opt.dt,
                    o.bed.resettle_reached ? "reached" : "did NOT reach", opt.resettle_threshold);
    char rest[64] = "not in the record";
    if (std::isfinite(o.bed.rest_force)) std::snprintf(rest, sizeof rest, "%.3g N per particle", o.bed.rest_force);
    std::snprintf(line, sizeof line,
                  "  bed at the wave start: mean net force %s (the paper's settling criterion: 1e-11 "
                  "N)%s%s\n",
                  rest, resettled,
                  opt.zero_velocities ? "; every velocity set to zero, then one step, before the wave (--zero-velocities, "
                                        "the authors' script)"
                                      : "");
    t << line;
  }
  t << o.bed.contact_model;
  // a run knows its law; an analysis of a record or of dumps does not
  if (o.wall > 0)
    t << "  twisting about the contact normal: "
      << (opt.torsion_torque ? "resisted between grains, not at the walls (--torsion-torque: LIGGGHTS torsionTorque on in "
                               "the pair style, as the authors' scripts)"
                             : "free (LIGGGHTS' default; --torsion-torque resists it, as the authors' scripts)")
      << (o.bed.torsion_torque < 0 ? "" : o.bed.torsion_torque ? "; the bed was prepared with it resisted"
                                                                : "; the bed was prepared with it free")
      << "\n";
  if (!(opt.dt > 0))  // a sensor record written before it carried the step
    std::snprintf(line, sizeof line, "  time step not recorded\n");
  else if (o.bed.dt > 0 && o.bed.dt != opt.dt)
    std::snprintf(line, sizeof line, "  time step %g s (the bed was prepared with %g s)\n", opt.dt, o.bed.dt);
  else
    std::snprintf(line, sizeof line, "  time step %g s\n", opt.dt);
  t << line;
  std::snprintf(line, sizeof line,
                "  windows: c_w over y in [%.3g, %.3g] m, c_p over [%.3g, %.3g] m; measurement region %.3g m from each "
                "end; %zu depth rows\n",
                r.params.cw_window[0], r.params.cw_window[1], r.params.cp_window[0], r.params.cp_window[1],
                r.params.margin, r.rows.size());
  t << line;
  // a speed only where enough depths had a reliable fit (fit_rules)
  auto speed_text = [&](const char* name, const ga::mean_sigma& m, std::size_t depths) {
    char b[200];
    if (std::isfinite(m.mean))
      std::snprintf(b, sizeof b, "%s = %.3f +- %.3f m/s (%zu depths)", name, m.mean, m.sigma, depths);
    else
      std::snprintf(b, sizeof b, "%s unreliable (%zu depths with a fit of >= %zu points within %.0f %%, %zu needed)",
                    name, depths, r.params.fits.min_points, 100 * r.params.fits.max_relative_error,
                    r.params.fits.min_depths);
    return std::string(b);
  };
  t << "  " << speed_text("c_w", r.cw, r.cw_depths) << "   " << speed_text("c_p", r.cp, r.cp_depths) << "   (arrivals: "
    << (r.params.arrival == ga::arrival_rule::baseline ? "baseline over the first samples"
        : r.params.arrival == ga::arrival_rule::front  ? "the front, first reaching 10x the t = 0 value"
                                                       : "10x the t = 0 value")
    << " of " << (r.params.arrival_on_force_y ? "|mean F_y|" : "mean |F|") << ")\n";
  t << "  " << measures_text(r) << "\n";
  std::snprintf(line, sizeof line,
                "  delta0 = %.3f um (per contact %.3f um, the theory's)   delta_m = %.3f +- %.3f um (delta_m/delta0 %.2f)   v_m = %.3f +- %.3f mm/s\n"
                "  Delta z = %.4f +- %.4f mm over %zu columns (%s; top %zu re-selected at every sample: %.4f +- %.4f mm)"
                "   Delta rho = %.4f %%   (%s: the surface moved %.4f mm over the last %.3g s)\n"
                "  theory: (sqrt(3)/2) c0(delta0) = %.3f m/s, Mach c_p/c0 = %.3f, soliton speed at v_m %.3f m/s, "
                "z_loft %.4g m\n",
                1e6 * r.delta0.mean, 1e6 * r.delta0_per_contact.mean,
                1e6 * r.delta_m_mean.mean, 1e6 * r.delta_m_mean.sigma, r.delta_m_mean.mean / r.delta0.mean,
                1e3 * r.v_m_mean.mean, 1e3 * r.v_m_mean.sigma, 1e3 * r.dz.mean, 1e3 * r.dz.sigma, r.dz.columns,
                r.dz_tracked ? "the same particles from t = 0" : "re-selected", rec.layout().top,
                1e3 * r.dz_reselected.mean, 1e3 * r.dz_reselected.sigma, r.dz.density_change, r.dz.at_rest ? "at rest" : "NOT at rest, run longer", 1e3 * r.dz.drift,
                std::min(r.params.tail, rec.times().back()), r.c0_predicted, r.mach, r.soliton, r.z_loft);
  t << line;
  graindem_programs::write_file(fs::path(dir) / "report.txt", t.str());
  return t.str();
}

}  // namespace shock_example
