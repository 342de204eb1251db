// mpi_shock: a single P wave through a prepared bed on MPI processes, the
// bed cut into slabs along the channel (graindem/decompose/mpi_slabs.hpp):
// every process reads the checkpoint, the floor sheet is frozen and the end
// sheet 0 <= y < 2R given v_p, and the in-situ sensors (0.5 cm bins, reduced
// over the processes) record the run; process 0 writes the record and the
// analysed wave speeds.
//
// usage: mpirun -np P mpi_shock --bed BED.gdck [--dt S] [--speed V] [--duration S] [--threads T] [--out DIR]
//        mpi_shock --compare DIR_A DIR_B   (exit 1 unless the two runs' c_w and c_p agree to 1e-6)
// The checkpoint is one written by `prepare` (or by any run of its
// composition, on any number of processes); --dt must be its time step (the
// paper's 1e-6 s by default). Its channel size is read from it. Writes DIR/sensors.gdsn and DIR/summary.csv.
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <graindem/decompose/mpi_slabs.hpp>
#include <graindem/graindem.hpp>

namespace gd = graindem;
namespace ga = graindem::analyze;

namespace {

struct summary {
  double cw = 0, cp = 0;
  std::size_t particles = 0;
};

summary read_summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.csv");
  std::string header;
  summary s;
  if (!(std::getline(in, header) && in >> s.particles && in.ignore(1) && in >> s.cw && in.ignore(1) && in >> s.cp))
    throw gd::io_error(gd::detail::message("mpi_shock: cannot read ", dir, "/summary.csv"));
  return s;
}

int compare(const std::string& a, const std::string& b) {
  const summary x = read_summary(a), y = read_summary(b);
  const double dcw = std::fabs(x.cw - y.cw) / std::fabs(x.cw), dcp = std::fabs(x.cp - y.cp) / std::fabs(x.cp);
  std::printf("c_w %.6f and %.6f m/s (%.2g apart), c_p %.6f and %.6f m/s (%.2g apart), %zu and %zu particles\n", x.cw,
              y.cw, dcw, x.cp, y.cp, dcp, x.particles, y.particles);
  return dcw <= 1e-6 && dcp <= 1e-6 && x.particles == y.particles ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--compare") {
    try {
      return compare(argv[2], argv[3]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 1;
    }
  }
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int rc = 0;
  try {
    std::string bed, out = "mpi_shock_out";
    double speed = 1, duration = 0.01, dt = 1e-6;
    int threads = 1;
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string a = argv[i], v = argv[i + 1];
      if (a == "--bed") bed = v;
      else if (a == "--out") out = v;
      else if (a == "--speed") speed = std::stod(v);
      else if (a == "--duration") duration = std::stod(v);
      else if (a == "--dt") dt = std::stod(v);
      else if (a == "--threads") threads = std::stoi(v);
      else throw gd::configuration_error("mpi_shock: unknown option " + a);
    }
    if (bed.empty()) throw gd::configuration_error("mpi_shock: --bed BED.gdck is required");
    gd::io::checkpoint_reader ck(bed);
    auto meta_section = ck.section("meta");
    const auto meta = ga::parse_meta(meta_section.get_string("meta"));
    auto number = [&](const char* key) {
      const auto it = meta.find(key);
      if (it == meta.end()) throw gd::configuration_error(gd::detail::message("mpi_shock: ", bed, " has no ", key));
      return std::stod(it->second);
    };
    const double L = number("length"), W = number("width"), H = number("height"), R = gd::paper::radius;
    auto sim = gd::channel::make(gd::mpi_slabs(MPI_COMM_WORLD), gd::particles{}, {.length = L, .width = W},
                                 gd::paper::materials(), {.dt = dt, .skin = 5e-4, .sort_every = 20, .threads = threads});
    auto s = ck.section("simulation");
    sim.load_state(s);
    const std::size_t n = sim.state().size();  // every process holds the whole bed until the next step

    ga::record_layout layout{
        .grid = {.y_lo = 0, .y_hi = L, .z_lo = 0, .z_hi = std::ceil(H / 0.005 - 1e-9) * 0.005, .bin = 0.005, .width = W},
        .columns = {.y_lo = 0, .y_hi = L, .bin = 0.005, .width = W}};
    if (rank == 0) std::filesystem::create_directories(out);
    const double scale = std::min(1.0, L / 2.0);
    ga::sensor_set sensors(layout, sim.state(), {.fine_every = 1e-3 * scale, .fine_until = L / 4.0, .coarse_every = 1e-2 * scale},
                           rank == 0 ? out + "/sensors.gdsn" : std::string{});
    const double t0 = sim.time();
    gd::wave::virtual_piston{{.speed = speed}}.start(sim, {.length = L, .surface = H, .radius = R, .width = W});
    sim.run(0);
    sensors.take(sim, t0);
    const auto steps = std::int64_t(std::llround(duration / dt));
    // progress on process 0, in particle-steps of the whole bed
    gd::io::progress_bar bar("P wave", rank == 0 ? stderr : nullptr);
    const std::int64_t first = sim.step_count();
    sim.run(steps, [&](auto& sm) {
      sensors.observe(sm, t0);
      const std::int64_t done = sm.step_count() - first;
      if (done % 500 == 0)
        bar.update(double(done) / double(steps), sm.time() - t0, double(sm.total_count()) * double(done));
    });
    bar.finish(sim.time() - t0, double(sim.total_count()) * double(steps));
    const auto& dec = sim.decomposition();
    const double owned = dec.sum(double(sim.owned_count()));
    if (rank == 0) {
      const ga::shock_result r = ga::analyze_shock(sensors.record(), {.length = L, .fill_height = H, .margin = 0.01});
      std::printf("mpi_shock: %d processes, %.0f of %zu particles owned, %lld steps: c_w = %.4f +- %.4f m/s, "
                  "c_p = %.4f +- %.4f m/s over %zu depths\n",
                  size, owned, n, static_cast<long long>(steps), r.cw.mean, r.cw.sigma, r.cp.mean, r.cp.sigma,
                  r.rows.size());
      std::ofstream f(out + "/summary.csv");
      f.precision(17);
      f << "particles,c_w,c_p\n" << std::size_t(owned) << ',' << r.cw.mean << ',' << r.cp.mean << '\n';
      if (!f) throw gd::io_error("mpi_shock: cannot write " + out + "/summary.csv");
      if (!(r.cw.mean > 0) || owned != double(n)) rc = 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpi_shock, process %d: %s\n", rank, e.what());
    rc = 1;
  }
  int all = 0;
  MPI_Allreduce(&rc, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return all;
}
