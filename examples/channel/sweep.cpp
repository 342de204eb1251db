// sweep: a v_p sweep of single P (or S) waves over one or more prepared beds,
// writing the columns of the seed paper's wave-sweep table. With several beds
// (the same preparation with different seeds) each row also carries the
// spread across beds, the paper's "random seed error".
//
// usage: sweep --beds A.gdck[,B.gdck,...] [--out DIR] [--exponents -2,-1,...]
//              [--speeds V1,V2,...] [--wave P|S] [--duration S] [--threads T] [--dt S]
//              [--label NAME] [--strong-from V] [--expect-exponent LO,HI] [--no-plot]
//              [--stop-after WALL_SECONDS] [--resume] [--zero-velocities] [--floor-in-piston] [--torsion-torque]
//              (and shock's --fine-every etc.)
// (--help lists every option with its unit and default; --config FILE and
// --write-config FILE read and write them as TOML, examples/common/command_line.hpp)
// v_p = 10^n m/s for the exponents (default the paper's: -2 -1 -0.5 -0.25 0
// 0.25 0.5 0.75 1), or the speeds given.
// writes DIR/runs.csv (one row per bed and v_p, shock's summary columns),
// DIR/sweep.csv (per v_p: means over the beds' depth-averaged values; sigma
// = the depth sigma of one bed, or the spread across beds with several),
// DIR/sweep.png, DIR/exponent.txt (a in c_w ~ v_p^a over v_p >= --strong-from,
// 1 m/s by default), and each run's files under DIR/bed<i>_vp<v_p>/.
// --expect-exponent makes the exit status 3 unless a lies in [LO, HI] (tests).
// --stop-after S ends the sweep after S seconds of wall time (the run in
// progress leaves its resume.gdck); the same command with --resume takes the
// finished runs from their folders, continues the stopped one and goes on.
//
// mpi_sweep is this program built with MPI: `mpirun -np P mpi_sweep ...`
// takes the same options and --grid PX,PY,PZ; every run is distributed over
// the processes and process 0 writes every file.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "channel_options.hpp"
#include "../common/gnuplot.hpp"
#include "../common/output_file.hpp"
#include "../common/run_log.hpp"
#include "program_main.hpp"
#include "shock_run.hpp"

namespace {

const char* const program = "sweep";

// One run's depth-averaged values, in summary.csv's units (mm/s, um, mm).
struct row {
  double cw, cp, vm, dm, vm_cp, dz, dzs, cws, cps, vms, dms, c0, mach, soliton, zloft, delta0, dz_re, at_rest;
};

using channel_example::is_root;

// Wall time since `from`, the same on every process (the largest).
double agreed_elapsed(std::chrono::steady_clock::time_point from) {
  double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count();
#if defined(GRAINDEM_EXAMPLE_MPI)
  MPI_Allreduce(MPI_IN_PLACE, &t, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
#endif
  return t;
}

int sweep_program(int argc, char** argv) {
  const bool root = is_root();
  shock_example::shock_options base;
  std::vector<std::string> beds;
  std::vector<double> speeds, exponents;
  const std::vector<double> paper_exponents{-2, -1, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1};
  std::string out = "out/sweep", label = "bed";
  double strong = 1.0;  // [m/s] the v_p from which impacts count as strong for the exponent fit
  std::vector<double> expect_list;
  bool no_plot = false, quiet = false;
  std::string plot_scripts;
  graindem_programs::command_line cli(
      program,
      "A v_p sweep of single P (or S) waves over one or more prepared beds, writing the columns of the seed "
      "paper's wave-sweep table; with several beds (seeds) each row carries the spread across them. Writes "
      "DIR/runs.csv, DIR/sweep.csv, DIR/sweep.png, DIR/exponent.txt and each run's files under "
      "DIR/bed<i>_vp<v_p>/.");
  cli.set_root(root);
  const std::string g = "Sweep";
  cli.list("--beds", beds, "the prepared beds (checkpoints or dumps)", "A.gdck,B.gdck,...")->required()->group(g);
  cli.text("--out", out, "folder for the outputs", "DIR")->group(g);
  CLI::Option* exps = cli.list("--exponents", exponents, "v_p = 10^n m/s for these n (default: the paper's -2, -1, "
                                                         "-0.5, -0.25, 0, 0.25, 0.5, 0.75, 1)", "N1,N2,...")
                          ->group(g);
  cli.list("--speeds", speeds, "the v_p themselves, instead of --exponents", "V1,V2,...")->excludes(exps)->group(g);
  cli.text("--label", label, "the beds' name in the tables", "NAME")->group(g);
  cli.number("--strong-from", strong, "v_p from which c_w ~ v_p^a is fitted", "m/s")->check(cli.positive)->group(g);
  cli.list("--expect-exponent", expect_list, "exit status 3 unless a lies in [LO, HI] (tests)", "LO,HI", 2)
      ->group("Tests");
  cli.flag("--no-plot", no_plot, "no gnuplot figure")->group(g);
  cli.text("--plot-scripts", plot_scripts,
           "folder holding plot_sweep.gp and wave_sweep.csv (default: share/graindem/plots and share/graindem/paper "
           "beside the program's folder)",
           "DIR")
      ->group(g);
  cli.flag("--quiet", quiet, "no progress line (the report and the output files are written as always)")->group(g);
  shock_example::run_inputs run;
  run.add(cli, base);
  shock_example::sampling_inputs sampling;
  sampling.add(cli);
  shock_example::analysis_inputs analysis;
  analysis.add(cli);
  // the material and gravity of the run: the bed's unless given
  channel_example::world_inputs world(channel_example::world_use::recorded_bed);
  world.add(cli);
  if (const auto done = cli.parse(argc, argv, "sweep --beds BED.gdck")) return *done;
  run.apply(base);
  sampling.apply(base);
  analysis.apply(base.analysis);
  base.world_overrides = world.overrides();
  base.provenance = cli.provenance();
  // an option that cannot act in these runs is refused, not left unused
  if (const std::string why = shock_example::unused_option(base); !why.empty()) {
    if (root) std::fprintf(stderr, "sweep: %s\n(sweep --help lists the options)\n", why.c_str());
    return 2;
  }
  // the sweep's own budget and resume; each run gets what is left of it
  const double stop_after = base.stop_after;  // [s] of wall time for this invocation (0: no limit)
  const bool resume = base.resume, plot = !no_plot;
  base.stop_after = 0;
  base.resume = false;
  if (exponents.empty() && speeds.empty()) exponents = paper_exponents;
  const std::array<double, 2> expect =
      expect_list.size() == 2 ? std::array<double, 2>{expect_list[0], expect_list[1]}
                              : std::array<double, 2>{std::nan(""), std::nan("")};
#if defined(GRAINDEM_EXAMPLE_MPI)
  const std::array<int, 3> grid = run.grid();
#endif
  if (speeds.empty())
    for (double n : exponents) speeds.push_back(std::pow(10.0, n));
  // the files are process 0's (the other processes write into streams kept in memory)
  std::optional<graindem_programs::output_file> runs_file, sweep_file;
  std::ostringstream runs_unwritten, sweep_unwritten;
  if (root) {
    std::filesystem::create_directories(out);
    graindem_programs::write_file(std::filesystem::path(out) / "run.toml", base.provenance);
    runs_file.emplace(std::filesystem::path(out) / "runs.csv");
    sweep_file.emplace(std::filesystem::path(out) / "sweep.csv");
  }
  std::ostream& runs = runs_file ? static_cast<std::ostream&>(*runs_file) : runs_unwritten;
  std::ostream& sweep = sweep_file ? static_cast<std::ostream&>(*sweep_file) : sweep_unwritten;
  std::optional<graindem_programs::run_log> log;
  graindem_programs::open_run_log(log, root, out, argc, argv, graindem_programs::version_text(cli.program()));
  auto note = [&](const std::string& s) {
    if (log) log->note(s);
  };
  // the tables closed with their write errors checked, then the log's end
  auto done = [&](int s, int signal = 0) {
    for (auto* f : {&runs_file, &sweep_file})
      if (*f && (*f)->is_open()) (*f)->finish();
    if (log) {
      if (signal) log->finish(graindem_programs::stopped_text(signal), s);
      else log->finish(s);
    }
    return s;
  };
  runs << "bed," << shock_example::summary_header() << '\n';
  sweep << "bed,n,v_p_m_s,beds,cw_mean,cw_sigma,cp_mean,cp_sigma,vm_mm_s,vm_sigma,delta_m_um,delta_m_sigma,"
           "vm_over_cp_e3,dz_mm,dz_sigma_mm,delta0_um,c0_predicted_m_s,mach,soliton_m_s,z_loft_m,dz_reselected_mm,"
           "at_rest\n";
  int status = 0;
  const auto started = std::chrono::steady_clock::now();
  std::vector<double> log_v, log_cw;  // for c_w ~ v_p^a over the strong impacts
  for (double v : speeds) {
    std::vector<row> rows;
    // a run's row of runs.csv and its values for the sweep table, from its
    // summary (in memory, or read back: the same numbers either way)
    auto add_run = [&](const std::string& bed, const shock_example::summary& f) {
      std::string line;
      for (std::size_t k = 0; k < f.values.size(); ++k) line += (k ? "," : "") + f.values[k];
      runs << bed << ',' << line << '\n';
      runs.flush();
      if (f["lost"] > 0) status = 4;
      rows.push_back({f["cw_mean"], f["cp_mean"], f["vm_mm_s"], f["delta_m_um"], f["vm_over_cp_e3"], f["dz_mm"],
                      f["dz_sigma_mm"], f["cw_sigma"], f["cp_sigma"], f["vm_sigma"], f["delta_m_sigma"],
                      f["c0_predicted_m_s"], f["mach"], f["soliton_m_s"], f["z_loft_m"], f["delta0_um"],
                      f["dz_reselected_mm"], f["at_rest"]});
    };
    for (std::size_t b = 0; b < beds.size(); ++b) {
      shock_example::shock_options o = base;
      o.bed = beds[b];
      o.source.speed = v;
      char dir[64];
      std::snprintf(dir, sizeof dir, "bed%zu_vp%.4g", b, v);
      o.out = (std::filesystem::path(out) / dir).string();
      const std::filesystem::path dir_path(o.out);
      const bool stopped_before = std::filesystem::exists(dir_path / "resume.gdck");
      if (resume && !stopped_before && std::filesystem::exists(dir_path / "report.txt")) {
        // finished in an earlier piece: its summary is its row
        const shock_example::summary f = shock_example::read_summary(o.out);
        add_run(beds[b], f);
        note(std::string(dir) + ": finished in an earlier piece");
        continue;
      }
      o.resume = resume && stopped_before;
      if (stop_after > 0) {
        o.stop_after = stop_after - agreed_elapsed(started);
        if (o.stop_after <= 0) {
          if (root)
            std::printf("sweep: stopped after %.0f s of wall time before v_p = %g m/s on %s; continue with the same "
                        "options and --resume\n",
                        agreed_elapsed(started), v, o.bed.c_str());
          note("stopped at the wall-time budget before " + std::string(dir) + "; continue with --resume");
          return done(0);
        }
      }
      if (root) std::fprintf(stderr, "sweep: v_p = %g m/s on %s%s\n", v, o.bed.c_str(), o.resume ? " (resumed)" : "");
      o.progress = root && !quiet;
#if defined(GRAINDEM_EXAMPLE_MPI)
      const shock_example::shock_outcome r =
          shock_example::run_shock(o, graindem::mpi_slabs(MPI_COMM_WORLD, {.grid = grid}));
#else
      const shock_example::shock_outcome r = shock_example::run_shock(o);
#endif
      note(std::string(dir) + (o.resume ? " (resumed)" : "") + ": " + graindem_programs::throughput_text(r.work, r.wall) +
           (r.signal ? ", " + graindem_programs::stopped_text(r.signal) : r.stopped ? ", stopped at the budget" : ""));
      if (r.stopped) {
        if (root)
          std::printf("sweep: stopped %s after %.0f s of wall time in v_p = %g m/s on %s (%.1f %% of that run); "
                      "continue with the same options and --resume\n",
                      r.signal ? graindem_programs::stopped_text(r.signal).c_str() : "at the budget",
                      agreed_elapsed(started), v, o.bed.c_str(), 100 * r.progress_fraction);
        return r.signal ? done(graindem_programs::stopped_status(r.signal), r.signal) : done(0);
      }
      if (root) shock_example::write_results(r, o, o.out);
      add_run(beds[b], shock_example::summary_of(r, o.wave, v));
    }
    // one bed: its own sigmas (over depths, over columns); several: the spread across beds
    auto stat = [&](double row::*m, double row::*own) {
      std::vector<double> x;
      for (const row& r : rows) x.push_back(r.*m);
      graindem::analyze::mean_sigma ms = graindem::analyze::mean_and_sigma(x);
      if (rows.size() == 1) ms.sigma = rows[0].*own;
      return ms;
    };
    const auto cw = stat(&row::cw, &row::cws), cp = stat(&row::cp, &row::cps), vm = stat(&row::vm, &row::vms),
               dm = stat(&row::dm, &row::dms), dz = stat(&row::dz, &row::dzs);
    auto mean = [&](double row::*m) { return stat(m, m).mean; };
    char line[1024];
    std::snprintf(line, sizeof line,
                  "%s,%.4g,%.6g,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4g,%.4f,%d",
                  label.c_str(), std::log10(v), v, rows.size(), cw.mean, cw.sigma, cp.mean, cp.sigma, vm.mean,
                  vm.sigma, dm.mean, dm.sigma, mean(&row::vm_cp), dz.mean, dz.sigma, mean(&row::delta0),
                  mean(&row::c0), mean(&row::mach), mean(&row::soliton),
                  mean(&row::zloft), mean(&row::dz_re),
                  int(std::all_of(rows.begin(), rows.end(), [](const row& x) { return x.at_rest != 0; })));
    sweep << line << '\n';
    sweep.flush();
    if (v >= strong && cw.mean > 0) {
      log_v.push_back(std::log(v));
      log_cw.push_back(std::log(cw.mean));
    }
    if (root) std::printf("%s\n", line);
  }
  if (sweep_file) sweep_file->finish();
  if (log_v.size() >= 2) {
    const graindem::analyze::line_fit f = graindem::analyze::fit_line(log_v, log_cw);
    if (root) std::printf("c_w ~ v_p^a over v_p >= %g m/s (%zu speeds): a = %.3f +- %.3f (Nesterenko's solitary wave: 1/5)\n",
                strong, log_v.size(), f.slope, f.slope_error);
    if (root) {
      std::ostringstream e;
      e << "v_p_min " << strong << "\nspeeds " << log_v.size() << "\nexponent " << f.slope << "\nerror "
        << f.slope_error << "\n";
      graindem_programs::write_file(std::filesystem::path(out) / "exponent.txt", e.str());
    }

    if (std::isfinite(expect[0]) && !(f.slope >= expect[0] && f.slope <= expect[1])) {
      if (root) std::printf("the exponent %.3f is outside the expected [%g, %g]\n", f.slope, expect[0], expect[1]);
      status = 3;
    }
  } else if (std::isfinite(expect[0])) {
    if (root) std::printf("fewer than two speeds at or above %g m/s: no exponent to check\n", strong);
    status = 3;
  }
  if (!root) return status;
  std::printf("files: %s/{runs.csv,sweep.csv%s} and one folder per run\n", out.c_str(), plot ? ",sweep.png" : "");
  if (plot) {
    std::string searched;
    const auto paper = graindem_programs::find_shared_file("paper/wave_sweep.csv", plot_scripts, &searched);
    std::string why = "the paper's wave_sweep.csv was not found (looked in " + searched + ")";
    if (paper) why = graindem_programs::plot_with("plot_sweep.gp", plot_scripts, {{"dir", out}, {"paper", paper->string()}});
    if (!why.empty()) std::fprintf(stderr, "sweep: no figure: %s; the CSV files are written\n", why.c_str());
    note(why.empty() ? "figure: sweep.png" : "no figure: " + why);
  }
  return done(status);
}

}  // namespace

int main(int argc, char** argv) {
  return channel_example::run_main(argc, argv, sweep_program);
}
