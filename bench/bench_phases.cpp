// One step of the benchmark run timed part by part (Google Benchmark), so a
// slowdown in one phase shows as a number of its own rather than as a few
// per cent of the whole. The run is bench_run's (benchmark_bed.hpp): the
// LIGGGHTS-settled bed of 28,973 spheres (bench/beds/paper_bed_28973.dump.xz),
// the paper's contact stack, floor and end walls, lunar gravity, the sheet
// y < 2R started at 10 m/s, dt = 1e-6 s, skin 0.5 mm.
//
// Each benchmark starts the run afresh and times STEPS steps per iteration
// with the simulation's profiling on; the counters are milliseconds per step
// of each part (simulation::profile(): the contact_* parts are thread 0's
// share of the pair forces), the rebuilds per 1,000 steps, and items/s is
// particle-steps per second. The bed file: GRAINDEM_BENCH_BED in the
// environment, else the copy the build unpacks beside this program.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>

#include <graindem/graindem.hpp>

#include "benchmark_bed.hpp"

namespace {

namespace gd = graindem;

const bench::benchmark_bed& the_bed() {
  static const bench::benchmark_bed bed = [] {
    const char* given = std::getenv("GRAINDEM_BENCH_BED");
    return bench::read_bed(given ? given : GRAINDEM_BENCH_BED_FILE, {});
  }();
  return bed;
}

// state.range(0): threads; state.range(1): steps per iteration.
void BM_step_phases(benchmark::State& state) {
  const bench::benchmark_bed& bed = the_bed();
  const int threads = int(state.range(0));
  const long steps = long(state.range(1));
  auto sim = bench::make_run(bed.particles, bed, {.dt = 1e-6, .skin = 5e-4, .sort_every = 1, .threads = threads});
  sim.run(0);
  sim.set_profiling(true);
  const std::size_t builds_before = sim.rebuild_count();
  for (auto _ : state) sim.run(steps);
  const gd::step_profile p = sim.profile();
  const double per = 1e3 / double(p.steps);  // [ms per step]
  state.counters["first_pass_ms"] = p.integration * per;
  state.counters["rebuild_check_ms"] = p.rebuild_check * per;
  state.counters["rebuild_ms"] = p.rebuild * per;
  state.counters["pair_forces_ms"] = p.pair_forces * per;
  state.counters["search_ms"] = p.contact_search * per;
  state.counters["evaluation_ms"] = p.contact_evaluation * per;
  state.counters["sums_ms"] = p.contact_sums * per;
  state.counters["walls_kick_ms"] = p.external_forces * per;
  state.counters["total_ms"] = p.total() * per;
  state.counters["rebuilds_per_1000"] = 1e3 * double(sim.rebuild_count() - builds_before) / double(p.steps);
  state.counters["contacts"] = double(sim.contact_count());
  state.SetItemsProcessed(std::int64_t(state.iterations()) * steps * std::int64_t(sim.state().size()));
}

}  // namespace

BENCHMARK(BM_step_phases)->Args({1, 500})->Args({2, 500})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
