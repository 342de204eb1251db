// In-situ sensors against brute-force recomputation and closed-form values.
#include <doctest/doctest.h>

#include <cmath>

#include <graindem/analyze/grain_line.hpp>
#include <graindem/analyze/sensors.hpp>
#include <graindem/analyze/tracked_columns.hpp>
#include <graindem/graindem.hpp>
#include <graindem/prepare/channel.hpp>

namespace gd = graindem;
namespace ga = graindem::analyze;

namespace {
constexpr double R = gd::paper::radius, W = 0.02, L = 0.04;
constexpr double eps = 4e-6;            // overlap of every lattice neighbour
constexpr double s = 2 * R - eps;       // lattice spacing
constexpr int nx = 7, ny = 14, nz = 8;  // x spacing W / 7 = 2.86 mm > 2R: no contact along x

// A simple cubic lattice compressed along y and z (spacing s < 2R) and
// apart along x, no gravity: every contact is a y or z neighbour with
// overlap eps.
gd::particles lattice() {
  gd::particles p;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        p.add({.radius = R, .mass = gd::sphere_mass(R, 2500), .position = {(i + 0.5) * W / nx, 0.003 + j * s, 0.002 + k * s}});
  return p;
}
auto make(gd::particles p) {
  return gd::channel::make(std::move(p), {.length = L, .width = W, .gravity = 1e-300}, gd::paper::materials(), {.threads = 1});
}
}  // namespace

TEST_CASE("grid means equal a brute-force recomputation from the particle data") {
  gd::particles p = lattice();
  gd::random_stream rng(2);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.set_velocity(i, {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)});
  auto sim = make(std::move(p));
  sim.run(3);
  const ga::sensor_grid grid({.y_lo = 0, .y_hi = L, .z_lo = 0, .z_hi = 0.03, .bin = 0.005, .width = W});
  const ga::grid_sample g = grid.sample(sim);
  const gd::particles& q = sim.state();
  const std::size_t nb = grid.ny() * grid.nz();
  std::vector<double> n(nb), f(nb), fy(nb), vy(nb), sp(nb);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const gd::vec3d x = q.position(i), F = q.force(i), v = q.velocity(i);
    const long j = long(std::floor(x.y / 0.005)), k = long(std::floor(x.z / 0.005));
    if (j < 0 || k < 0 || j >= long(grid.ny()) || k >= long(grid.nz())) continue;
    const std::size_t b = std::size_t(k) * grid.ny() + std::size_t(j);
    n[b] += 1;
    f[b] += std::sqrt(F.x * F.x + F.y * F.y + F.z * F.z);
    fy[b] += F.y;
    vy[b] += v.y;
    sp[b] += std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  }
  std::size_t used = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    CHECK(double(g.count[b]) == n[b]);
    if (n[b] == 0) continue;
    ++used;
    CHECK(g.force[b] == doctest::Approx(f[b] / n[b]).epsilon(1e-12));
    CHECK(g.force_y[b] == doctest::Approx(fy[b] / n[b]).epsilon(1e-9).scale(g.force[b]));
    CHECK(g.vy[b] == doctest::Approx(vy[b] / n[b]).epsilon(1e-12).scale(0.1));
    CHECK(g.speed[b] == doctest::Approx(sp[b] / n[b]).epsilon(1e-12));
  }
  CHECK(used > 20);
}

TEST_CASE("the authors' measures: wholly-inside particles and per-particle overlaps with contact-free ones as 0") {
  gd::particles p = lattice();
  // a lone particle without contacts, wholly inside one bin, above the lattice
  p.add({.radius = R, .mass = gd::sphere_mass(R, 2500), .position = {0.01, 0.0125, 0.0275}});
  gd::random_stream rng(3);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.set_velocity(i, {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)});
  auto sim = make(std::move(p));
  sim.run(2);
  const ga::sensor_grid grid(
      {.y_lo = 0, .y_hi = L, .z_lo = 0, .z_hi = 0.03, .bin = 0.005, .width = W, .inside_bins = true});
  const ga::grid_sample g = grid.sample(sim);
  const ga::particle_measures pm = ga::contact_measures(sim);
  const gd::particles& q = sim.state();
  const std::size_t nb = grid.ny() * grid.nz();
  REQUIRE(g.overlap_pp.size() == nb);
  std::vector<double> n(nb), pp(nb), n_in(nb), f_in(nb), fy_in(nb), vx_in(nb), ov_in(nb), oc_in(nb), pp_in(nb);
  std::size_t lone_bin = nb;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const gd::vec3d x = q.position(i), F = q.force(i), v = q.velocity(i);
    const long j = long(std::floor(x.y / 0.005)), k = long(std::floor(x.z / 0.005));
    if (j < 0 || k < 0 || j >= long(grid.ny()) || k >= long(grid.nz())) continue;
    const std::size_t b = std::size_t(k) * grid.ny() + std::size_t(j);
    const double own = pm.contacts[i] > 0 ? pm.overlap_sum[i] / pm.contacts[i] : 0.0;
    if (pm.contacts[i] == 0) lone_bin = b;
    n[b] += 1;
    pp[b] += own;
    const double y0 = double(j) * 0.005, z0 = double(k) * 0.005, r = q.radius(i);
    if (x.y - r < y0 || x.y + r > y0 + 0.005 || x.z - r < z0 || x.z + r > z0 + 0.005) continue;
    n_in[b] += 1;
    f_in[b] += std::sqrt(F.x * F.x + F.y * F.y + F.z * F.z);
    fy_in[b] += F.y;
    vx_in[b] += v.x;
    ov_in[b] += pm.overlap_sum[i];
    oc_in[b] += pm.contacts[i];
    pp_in[b] += own;
  }
  REQUIRE(lone_bin < nb);
  // the lone particle counts as 0 in its bin's per-particle overlap; the per-contact mean has nothing to average
  CHECK(g.overlap_pp[lone_bin] == 0);
  CHECK(g.inside.count[lone_bin] == 1);
  std::size_t inside = 0, partly = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    CHECK(g.inside.count[b] == n_in[b]);
    CHECK(g.inside.count[b] <= double(g.count[b]));
    if (n[b] > 0) CHECK(g.overlap_pp[b] == doctest::Approx(pp[b] / n[b]).epsilon(1e-12));
    if (n_in[b] == 0) continue;
    ++inside;
    partly += n_in[b] < n[b];
    CHECK(g.inside.force[b] == doctest::Approx(f_in[b] / n_in[b]).epsilon(1e-12));
    CHECK(g.inside.force_y[b] == doctest::Approx(fy_in[b] / n_in[b]).epsilon(1e-9).scale(g.inside.force[b] + 1e-300));
    CHECK(g.inside.vx[b] == doctest::Approx(vx_in[b] / n_in[b]).epsilon(1e-12).scale(0.1));
    CHECK(g.inside.overlap_pp[b] == doctest::Approx(pp_in[b] / n_in[b]).epsilon(1e-12));
    if (oc_in[b] > 0) CHECK(g.inside.overlap[b] == doctest::Approx(ov_in[b] / oc_in[b]).epsilon(1e-12));
  }
  // the lattice's spacing puts some centres within R of a bin edge: those bins hold fewer wholly-inside particles
  CHECK(inside > 10);
  CHECK(partly > 5);
}

TEST_CASE("overlap and virial stress of a compressed lattice at rest have their closed-form values") {
  // the force of one contact with overlap eps, from a two-sphere run
  gd::particles two;
  two.add({.radius = R, .mass = gd::sphere_mass(R, 2500), .position = {0.01, 0.01, 0.01}});
  two.add({.radius = R, .mass = gd::sphere_mass(R, 2500), .position = {0.01, 0.01 + s, 0.01}});
  auto pair = make(std::move(two));
  pair.run(0);
  const double F = pair.state().force(0).y;  // on the lower-y sphere: pushed to -y
  REQUIRE(F < 0);

  auto sim = make(lattice());
  sim.run(0);  // forces and list at the initial state, nothing moves
  const ga::sensor_grid grid({.y_lo = 0, .y_hi = L, .z_lo = 0, .z_hi = 0.03, .bin = 0.005, .width = W});
  const ga::grid_sample g = grid.sample(sim);
  const gd::particles& p = sim.state();
  // interior particles (both y and z neighbours present) in interior bins
  for (std::size_t k = 1; k + 3 < grid.nz(); ++k)
    for (std::size_t j = 1; j + 2 < grid.ny(); ++j) {
      const std::size_t b = k * grid.ny() + j;
      if (g.count[b] == 0) continue;
      // every particle of the bin is interior here: two y and two z contacts
      CHECK(g.overlap[b] == doctest::Approx(eps).epsilon(1e-9));
      // -(1/2) sum_j d_a f_a over two neighbours along y: -(s |F|) each axis
      CHECK(g.stress[1][b] == doctest::Approx(-s * std::fabs(F)).epsilon(1e-9));
      CHECK(g.stress[2][b] == doctest::Approx(-s * std::fabs(F)).epsilon(1e-9));
      CHECK(std::fabs(g.stress[0][b]) < 1e-12 * s * std::fabs(F));
      CHECK(std::fabs(g.stress[3][b]) < 1e-9 * s * std::fabs(F));
    }
  CHECK(p.size() == std::size_t(nx * ny * nz));
}

TEST_CASE("columns: mean height of the top N_h centres; N_h = w * bin / (pi R^2)") {
  auto sim = make(lattice());
  const ga::sensor_columns cols({.y_lo = 0, .y_hi = L, .bin = 0.005, .width = W});
  CHECK(cols.top_count(R) == std::size_t(std::llround(W * 0.005 / (3.14159265358979323846 * R * R))));
  const double ztop = 0.002 + (nz - 1) * s, znext = ztop - s;
  // with N_h equal to the top layer's members in a column (7 across, 2 along), the top layer exactly
  const ga::sensor_columns sixteen({.y_lo = 0.003 - s / 2, .y_hi = 0.003 + 13.5 * s, .bin = 2 * s, .top = 14, .width = W});
  const std::vector<double> h = sixteen.sample(sim.state());
  CHECK(sixteen.top_count(sim.state()) == 14);
  for (double x : h) CHECK(x == doctest::Approx(ztop).epsilon(1e-14));
  // the default mixes in the next layer
  const ga::sensor_columns deflt({.y_lo = 0.003 - s / 2, .y_hi = 0.003 + 13.5 * s, .bin = 2 * s, .width = W});
  const std::vector<double> hd = deflt.sample(sim.state());
  CHECK(deflt.top_count(sim.state()) == 20);
  for (double x : hd) CHECK(x == doctest::Approx((14 * ztop + 6 * znext) / 20).epsilon(1e-14));
}

TEST_CASE("the authors' grain line: the mean over 1 cm cells of the highest z + r, empty cells 0; rows down from it") {
  const double ztop = 0.002 + (nz - 1) * s;
  // y cells (0, 1], (1, 2], (2, 3] cm below max y = 3.55 cm; x measured from
  // the lowest centre, whose own column (x = 0) lies below every cell
  auto sim = make(lattice());
  CHECK(ga::grain_line_of(sim, {.width = W}) == doctest::Approx(ztop + R).epsilon(1e-15));
  // the middle cells emptied count 0: two of six cells
  gd::particles q;
  const gd::particles all = lattice();
  for (std::size_t i = 0; i < all.size(); ++i)
    if (!(all.position(i).y > 0.01 && all.position(i).y <= 0.02))
      q.add({.radius = R, .mass = all.mass(i), .position = all.position(i)});
  auto holed = make(std::move(q));
  CHECK(ga::grain_line_of(holed, {.width = W}) == doctest::Approx(4.0 / 6.0 * (ztop + R)).epsilon(1e-15));
  // whole bins down from it, the partial bin at the floor dropped
  CHECK(ga::rows_from_grain_line(0.0123, 0.005) == doctest::Approx(0.0023).epsilon(1e-12));
  CHECK_THROWS_WITH_AS(ga::rows_from_grain_line(0.004, 0.005), doctest::Contains("holds no whole bin"),
                       gd::configuration_error);
  // a record's layout: those rows, and the line in its meta as text that reads back exactly
  ga::record_layout l{.grid = {.y_lo = 0, .y_hi = 0.1, .z_lo = 0, .z_hi = 1.0, .bin = 0.005, .width = W}};
  ga::bin_from_grain_line(l, 0.0123);
  CHECK(l.grid.z_lo == doctest::Approx(0.0023).epsilon(1e-12));
  CHECK(l.grid.z_hi == 0.0123);
  CHECK(l.meta == "bins_from grain_line 0.0123\n");
  CHECK(l.nz() == 2);
  CHECK_THROWS_AS(ga::bin_from_grain_line(l, 0.004), gd::configuration_error);
}

TEST_CASE("tracked columns: the same top N_h particles from t = 0, two-sigma outliers left out") {
  // two columns of 0.5 cm, four particles each at known heights
  gd::particles p;
  const double z0[4] = {0.010, 0.011, 0.012, 0.013};
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < 4; ++k)
      p.add({.radius = R, .mass = 1e-5, .position = {0.01, 0.0025 + 0.005 * c, z0[k] + 0.001 * c}});
  const ga::column_spec spec{.y_lo = 0, .y_hi = 0.01, .bin = 0.005, .top = 3, .width = W};
  const std::size_t nc = 2;
  const ga::tracked_columns t(spec, 3, ga::tracked_columns::choose(nc, 3, ga::tracked_columns::candidates(spec, 3, p, p.size())));
  const ga::sensor_columns again(spec);
  auto h = t.sample(p);
  CHECK(h[0] == doctest::Approx(0.012));  // 11, 12, 13 mm
  CHECK(h[1] == doctest::Approx(0.013));
  // the top particle of column 0 is thrown up and lands in column 1, above
  // everything: re-selection raises column 1 and keeps column 0's next-highest,
  // the tracked heights follow the same three particles
  p.set_position(3, {0.01, 0.0075, 0.020});
  const auto re = again.sample(p);
  h = t.sample(p);
  CHECK(re[0] == doctest::Approx((0.010 + 0.011 + 0.012) / 3));
  CHECK(re[1] == doctest::Approx((0.020 + 0.014 + 0.013) / 3));
  CHECK(h[1] == doctest::Approx(0.013));  // column 1's own three have not moved
  // column 0's three: 11, 12 and 20 mm; none is two sigma off with three
  CHECK(h[0] == doctest::Approx((0.011 + 0.012 + 0.020) / 3));
  // with nine tracked particles one far outlier is left out
  gd::particles q;
  for (int k = 0; k < 9; ++k) q.add({.radius = R, .mass = 1e-5, .position = {0.01, 0.0025, 0.010 + 1e-5 * k}});
  const ga::column_spec one{.y_lo = 0, .y_hi = 0.005, .bin = 0.005, .top = 9, .width = W};
  const ga::tracked_columns nine(one, 9, ga::tracked_columns::choose(1, 9, ga::tracked_columns::candidates(one, 9, q, q.size())));
  q.set_position(0, {0.01, 0.0025, 0.030});
  double mean8 = 0;
  for (int k = 1; k < 9; ++k) mean8 += (0.010 + 1e-5 * k) / 8;
  CHECK(nine.sample(q)[0] == doctest::Approx(mean8));
  // a particle that left the bed (not present) is left out, not counted as 0
  gd::particles fewer = q;
  fewer.truncate(5);
  CHECK(std::isfinite(nine.sample(fewer)[0]));
  CHECK_THROWS_AS(ga::tracked_columns(one, 9, std::vector<std::int64_t>(3, 0)), gd::configuration_error);
}

TEST_CASE("sampling every 1 ms to 0.25 s, then every 10 ms; tracers by id") {
  const ga::sampling sc;
  std::size_t n = 0;
  for (long step = 0; step <= 1500000; ++step) n += sc.due(double(step) * 1e-6, 1e-6);
  CHECK(n == 251 + 125);
  auto sim = make(lattice());
  const ga::tracers tr({5, 77, 99999});
  const auto t = tr.sample(sim.state());
  CHECK(t[0].present);
  CHECK(t[0].position.x == sim.state().position(std::size_t(sim.state().index_of(5))).x);
  CHECK_FALSE(t[2].present);
}
