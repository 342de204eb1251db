// Long-run soak on the benchmark bed (benchmark_bed.hpp): runs STEPS steps
// and reports, every REPORT steps, the particle count, lost particles,
// contacts, the largest speed, resident memory and throughput; the
// simulation itself stops on any non-finite value (checked at every
// rebuild) and the stability guard on any overlap beyond --max-overlap of
// the radius (0.3: the 10 m/s piston itself presses the first pairs to 0.13). A checkpoint is written RESUME steps before the end; at the end a
// fresh simulation is restored from it, run to the end, and its final
// checkpoint compared byte for byte with the uninterrupted run's.
//
// usage: soak_run BED.dump STEPS [--threads N] [--report N] [--resume N] [--out DIR] [--max-overlap F]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <graindem/graindem.hpp>
#include <graindem/run/guarded_run.hpp>

#include "benchmark_bed.hpp"

namespace gd = graindem;
namespace fs = std::filesystem;

namespace {

double resident_mib() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return double(resident) * double(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: soak_run BED.dump STEPS [--threads N] [--report N] [--resume N] [--out DIR]\n");
    return 2;
  }
  const std::string path = argv[1];
  const long steps = std::atol(argv[2]);
  int threads = 1;
  long report = 50000, resume = 100000;
  double max_overlap = 0.3;
  std::string out = "soak";
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--threads") threads = std::atoi(v.c_str());
    else if (a == "--report") report = std::max(1L, std::atol(v.c_str()));
    else if (a == "--resume") resume = std::atol(v.c_str());
    else if (a == "--out") out = v;
    else if (a == "--max-overlap") max_overlap = std::atof(v.c_str());
    else {
      std::fprintf(stderr, "soak_run: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (steps < 1 || resume < 1 || resume > steps) {
    std::fprintf(stderr, "soak_run: need 1 <= --resume (%ld) <= STEPS (%ld)\n", resume, steps);
    return 2;
  }
  try {
    fs::create_directories(out);
    const bench::benchmark_bed bed = bench::read_bed(path, {});
    const gd::simulation_options o{.dt = 1e-6, .skin = 5e-4, .sort_every = 1, .threads = threads};
    auto sim = bench::make_run(bed.particles, bed, o);
    const gd::stability_guard guard({.max_overlap = max_overlap, .every = 1000});
    const std::string middle = (fs::path(out) / "resume.gdck").string(), final_a = (fs::path(out) / "final.gdck").string(),
                      final_b = (fs::path(out) / "final_resumed.gdck").string(),
                      stopped = (fs::path(out) / "stopped.gdck").string();
    const std::size_t n0 = bed.particles.size();
    std::printf("soak_run: %zu particles, %ld steps, %d thread(s); resident memory at start %.1f MiB\n", n0, steps,
                gd::thread_count(threads), resident_mib());
    std::printf("%10s %10s %6s %9s %12s %10s %12s\n", "step", "particles", "lost", "contacts", "max |v| m/s",
                "RSS MiB", "M p-steps/s");
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    long done = 0, last_done = 0;
    double rss_min = 1e300, rss_max = 0;
    while (done < steps) {
      long n = std::min(report - done % report, steps - done);
      if (done < steps - resume && done + n > steps - resume) n = steps - resume - done;
      gd::run_guarded(sim, n, guard, stopped);
      done += n;
      if (done == steps - resume) gd::io::save_checkpoint(middle, sim);
      if (done % report != 0 && done != steps) continue;
      double vmax = 0;
      for (std::size_t i = 0; i < sim.state().size(); ++i) vmax = std::max(vmax, gd::norm(sim.state().velocity(i)));
      const auto now = std::chrono::steady_clock::now();
      const double rate = double(sim.state().size()) * double(done - last_done) /
                          std::chrono::duration<double>(now - last).count() / 1e6;
      last = now;
      last_done = done;
      const double rss = resident_mib();
      if (done > report) rss_min = std::min(rss_min, rss), rss_max = std::max(rss_max, rss);
      std::printf("%10ld %10zu %6zu %9zu %12.4g %10.1f %12.2f\n", done, sim.state().size(), sim.lost().size(),
                  sim.contact_count(), vmax, rss, rate);
      std::fflush(stdout);
    }
    gd::io::save_checkpoint(final_a, sim);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool kept = sim.state().size() + sim.lost().size() == n0;
    std::printf("soak_run: %ld steps in %.0f s; particles %zu + %zu lost = %zu of %zu%s; resident memory after the "
                "first report %.1f to %.1f MiB\n",
                steps, wall, sim.state().size(), sim.lost().size(), sim.state().size() + sim.lost().size(), n0,
                kept ? "" : " (MISSING PARTICLES)", rss_min > rss_max ? 0.0 : rss_min, rss_max);
    // resume from the checkpoint, in a fresh simulation, and finish the run again
    auto again = bench::make_run(gd::particles{}, bed, o);
    gd::io::load_checkpoint(middle, again);
    again.run(resume);
    gd::io::save_checkpoint(final_b, again);
    const bool same = bytes_of(final_a) == bytes_of(final_b);
    std::printf("soak_run: resumed from step %ld for %ld steps: final checkpoint %s the uninterrupted run's\n",
                steps - resume, resume, same ? "byte-identical to" : "DIFFERS from");
    return kept && same ? 0 : 1;
  } catch (const gd::error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
