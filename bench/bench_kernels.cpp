// Micro-benchmarks of the force loops per slot combination, scalar reference
// and vectorized, with a raw-loop baseline (Hertz normal force only, written
// out by hand over the same list), the neighbour build, and the integrator
// next to a raw loop. The bed is an FCC lattice
// compressed so that every nearest-neighbour pair overlaps (12 contacts per
// particle, the dense end of a granular bed).
#include <benchmark/benchmark.h>

#include <cmath>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {

const double R = 1.25e-3;

struct bed {
  gd::particles p;
  gd::domain d;
  gd::verlet_list list;
  gd::material_table m{{{5e6, 0.2}}, {.restitution = 0.5, .friction = 1.0, .rolling_friction = 0.8,
                                      .rolling_damping = 2.0, .cohesion_energy_density = 1000.0}};
  explicit bed(int cells) {
    const double a = 2 * R * std::sqrt(2.0) * (1 - 2e-4);  // FCC cube edge, slightly compressed
    const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    gd::random_stream rng(3);
    for (int i = 0; i < cells; ++i)
      for (int j = 0; j < cells; ++j)
        for (int k = 0; k < cells; ++k)
          for (const auto& b : basis)
            p.add({.radius = R, .mass = gd::sphere_mass(R, 2500),
                   .position = {(i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a},
                   .velocity = {0.01 * rng.uniform(-1, 1), 0.01 * rng.uniform(-1, 1), 0.01 * rng.uniform(-1, 1)},
                   .angular_velocity = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}});
    for (auto& ax : d.axes) ax = {gd::axis_kind::periodic, 0.0, cells * a};
    list.build(p, d, 5e-4);
  }
};

bed& shared_bed() {
  static bed b(12);  // 6912 particles
  return b;
}

template <class Law>
void BM_reference(benchmark::State& state) {
  bed& b = shared_bed();
  gd::pair_history h(Law::history_size);
  h.resize(b.list.pair_count());
  const Law law{};
  const gd::law_coefficients<Law> k(law, b.m);
  std::size_t contacts = 0;
  for (auto _ : state) {
    b.p.zero_forces();
    contacts = gd::compute_pair_forces(b.p, b.list, h, k, law, b.d, 1e-6, true).contacts;
    benchmark::DoNotOptimize(b.p[gd::field::fx]);
  }
  state.counters["contacts"] = double(contacts);
  state.counters["contacts/s"] = benchmark::Counter(double(contacts), benchmark::Counter::kIsIterationInvariantRate);
}

// The vectorised loop over the bed with a law instance and its materials.
template <class Law>
void vectorized_run(benchmark::State& state, const Law& law, const gd::material_table& m) {
  bed& b = shared_bed();
  gd::pair_history h(Law::history_size);
  h.resize(b.list.pair_count());
  gd::pair_workspace w;
  const gd::law_coefficients<Law> k(law, m);
  const int threads = int(state.range(0));
  std::size_t contacts = 0;
  for (auto _ : state) {
    contacts = gd::compute_pair_forces_simd(b.p, b.list, h, k, law, b.d, 1e-6, true, w, threads).contacts;
    benchmark::DoNotOptimize(b.p[gd::field::fx]);
  }
  state.counters["contacts"] = double(contacts);
  state.counters["contacts/s"] = benchmark::Counter(double(contacts), benchmark::Counter::kIsIterationInvariantRate);
}

template <class Law>
void BM_vectorized(benchmark::State& state) {
  vectorized_run(state, Law{}, shared_bed().m);
}

// A LAMMPS composition (pair_style granular), compiled, and the same words
// chosen at run time among LAMMPS' whole menu (lammps::granular_law, one
// dispatch per slot and contact batch): what the run-time choice costs.
namespace lm = gd::lammps;
const char* const lammps_words =
    "hertz/material 5e6 0.2 0.3 tangential mindlin NULL 1.0 1.0 rolling sds 1000 0.01 0.8 twisting marshall";
using lammps_compiled =
    gd::contact_law<lm::normal<lm::normal_model::hertz_material>, lm::tangential<lm::tangential_model::mindlin>,
                    gd::none, lm::roll_twist<lm::rolling_model::sds, lm::twisting_model::marshall>,
                    gd::reset_on_separation>;
const lammps_compiled compiled_law{{.p = {.damping = 0.3}},
                                   {.p = {.damping_ratio = 1.0}},
                                   {},
                                   {.p = {.rolling_stiffness = 1000, .rolling_damping = 0.01}}};

void BM_lammps_compiled(benchmark::State& state) {
  const lm::granular_model words = lm::parse_granular(lammps_words);
  vectorized_run(state, compiled_law, lm::granular_materials(words, 1));
}
void BM_lammps_chosen_at_run_time(benchmark::State& state) {
  const lm::granular_model words = lm::parse_granular(lammps_words);
  vectorized_run(state, words.law, lm::granular_materials(words, 1));
}

// The baseline: Hertz normal elasticity and damping only, as a plain loop.
void BM_raw_hertz_loop(benchmark::State& state) {
  bed& b = shared_bed();
  const gd::image_shifts shifts(b.d);
  const auto k = b.m.mixed(1, 1);
  const double* x = b.p[gd::field::x];
  const double* y = b.p[gd::field::y];
  const double* z = b.p[gd::field::z];
  const double* vx = b.p[gd::field::vx];
  const double* vy = b.p[gd::field::vy];
  const double* vz = b.p[gd::field::vz];
  double* fx = b.p[gd::field::fx];
  double* fy = b.p[gd::field::fy];
  double* fz = b.p[gd::field::fz];
  const double m = b.p.mass(0), reff = R / 2, meff = m / 2;
  std::size_t contacts = 0;
  for (auto _ : state) {
    b.p.zero_forces();
    contacts = 0;
    for (std::size_t i = 0; i < b.list.rows(); ++i)
      for (std::uint32_t q = b.list.begin(i); q < b.list.end(i); ++q) {
        const std::size_t j = b.list.partner(q);
        const gd::vec3d& s = shifts.shift[b.list.image(q)];
        const double dx = x[i] - (x[j] + s.x), dy = y[i] - (y[j] + s.y), dz = z[i] - (z[j] + s.z);
        const double rsq = dx * dx + dy * dy + dz * dz;
        if (rsq >= 4 * R * R) continue;
        ++contacts;
        const double r = std::sqrt(rsq), inv = 1 / r, d = 2 * R - r;
        const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
        const double vn = (vx[i] - vx[j]) * nx + (vy[i] - vy[j]) * ny + (vz[i] - vz[j]) * nz;
        const double sq = std::sqrt(reff * d);
        const double kn = 4.0 / 3.0 * k.youngs_effective * sq;
        const double gn = -2 * std::sqrt(5.0 / 6.0) * k.beta * std::sqrt(2 * k.youngs_effective * sq * meff);
        const double f = kn * d - gn * vn;
        fx[i] += f * nx; fy[i] += f * ny; fz[i] += f * nz;
        fx[j] -= f * nx; fy[j] -= f * ny; fz[j] -= f * nz;
      }
    benchmark::DoNotOptimize(fx);
  }
  state.counters["contacts/s"] = benchmark::Counter(double(contacts), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_neighbor_build(benchmark::State& state) {
  bed& b = shared_bed();
  gd::verlet_list list;
  for (auto _ : state) {
    list.build(b.p, b.d, 5e-4);
    benchmark::DoNotOptimize(list.pair_count());
  }
  state.counters["particles/s"] =
      benchmark::Counter(double(b.p.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// The bed open at the top, as a channel is; with Arg(1), 1 % of its grains
// thrown up to 30 m (10 m/s under lunar gravity), as a strong shock throws
// them: the grid must keep the bed's cells at the cutoff, so the two cost
// about the same.
void BM_neighbor_build_thrown(benchmark::State& state) {
  const bed& b = shared_bed();
  gd::particles p = b.p;
  gd::domain d = b.d;
  d.axes[2] = {};  // open
  if (state.range(0)) {
    gd::random_stream rng(11);
    gd::particles& q = p;
    for (std::size_t i = 0; i < q.size(); i += 100) q[gd::field::z][i] += rng.uniform(0.05, 30.0);
  }
  gd::verlet_list list;
  for (auto _ : state) {
    list.build(p, d, 5e-4);
    benchmark::DoNotOptimize(list.pair_count());
  }
  const auto c = list.grid().counts();
  state.counters["cells"] = double(c[0] * c[1] * c[2]);
  state.counters["particles/s"] = benchmark::Counter(double(p.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_integrate(benchmark::State& state) {
  bed& b = shared_bed();
  gd::particles p = b.p;
  gd::velocity_verlet v;
  for (auto _ : state) {
    v.initial_integrate(p, 1e-9);
    v.final_integrate(p, 1e-9);
    benchmark::DoNotOptimize(p[gd::field::x]);
  }
  state.counters["particles/s"] = benchmark::Counter(double(p.size()), benchmark::Counter::kIsIterationInvariantRate);
}

// The baseline: the same update as plain loops over the arrays (no driven
// particles, multiplication by precomputed inverses).
void BM_raw_integrate_loop(benchmark::State& state) {
  bed& b = shared_bed();
  gd::particles p = b.p;
  const std::size_t n = p.size();
  std::vector<double> inv_m(n), inv_i(n);
  for (std::size_t i = 0; i < n; ++i) {
    inv_m[i] = 1 / p.mass(i);
    inv_i[i] = 1 / (0.4 * p.mass(i) * p.radius(i) * p.radius(i));
  }
  const double h = 0.5e-9;
  for (auto _ : state) {
    for (int a = 0; a < 3; ++a) {
      double* v = p[static_cast<gd::field>(3 + a)];
      double* x = p[static_cast<gd::field>(a)];
      double* w = p[static_cast<gd::field>(6 + a)];
      const double* f = p[static_cast<gd::field>(9 + a)];
      const double* t = p[static_cast<gd::field>(12 + a)];
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += h * inv_m[i] * f[i];
        x[i] += 2 * h * v[i];
        w[i] += h * inv_i[i] * t[i];
      }
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += h * inv_m[i] * f[i];
        w[i] += h * inv_i[i] * t[i];
      }
    }
    benchmark::DoNotOptimize(p[gd::field::x]);
  }
  state.counters["particles/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate);
}

using normal_only = gd::contact_law<gd::hertz>;
using with_history = gd::contact_law<gd::hertz, gd::tangential_history<>>;
using paper = gd::paper_law<gd::coulomb::spring_only>;
using paper_corrected = gd::paper_law<gd::coulomb::total_force>;

}  // namespace

using with_rolling = gd::contact_law<gd::hertz, gd::tangential_history<>, gd::none, gd::epsd>;

BENCHMARK(BM_raw_hertz_loop);
BENCHMARK_TEMPLATE(BM_reference, normal_only);
BENCHMARK_TEMPLATE(BM_vectorized, normal_only)->Arg(1);
BENCHMARK_TEMPLATE(BM_reference, with_history);
BENCHMARK_TEMPLATE(BM_vectorized, with_history)->Arg(1);
BENCHMARK_TEMPLATE(BM_reference, with_rolling);
BENCHMARK_TEMPLATE(BM_vectorized, with_rolling)->Arg(1);
BENCHMARK_TEMPLATE(BM_reference, paper);
BENCHMARK_TEMPLATE(BM_vectorized, paper)->Arg(1)->Arg(2);
BENCHMARK_TEMPLATE(BM_reference, paper_corrected);
BENCHMARK_TEMPLATE(BM_vectorized, paper_corrected)->Arg(1)->Arg(2);
BENCHMARK(BM_lammps_compiled)->Arg(1);
BENCHMARK(BM_lammps_chosen_at_run_time)->Arg(1);
BENCHMARK(BM_neighbor_build);
BENCHMARK(BM_neighbor_build_thrown)->Arg(0)->Arg(1);
BENCHMARK(BM_integrate);
BENCHMARK(BM_raw_integrate_loop);
BENCHMARK_MAIN();
