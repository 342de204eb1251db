// Packing fraction with particle volume split exactly across bin boundaries,
// and the overlap-against-depth profile.
#include <doctest/doctest.h>

#include <cmath>

#include <graindem/graindem.hpp>

namespace gd = graindem;
namespace ga = graindem::analyze;

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double R = 1.25e-3;
const double V = 4.0 / 3.0 * pi * R * R * R;

// An independent value of the ball's volume in y > a, z > b: the chord length
// 2 sqrt(r^2 - y^2 - z^2) integrated on a fine midpoint grid.
double brute_quadrant(double r, double a, double b, int n = 2000) {
  const double y0 = std::max(a, -r), z0 = std::max(b, -r);
  const double hy = (r - y0) / n, hz = (r - z0) / n;
  double s = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const double y = y0 + (i + 0.5) * hy, z = z0 + (k + 0.5) * hz, q = r * r - y * y - z * z;
      if (q > 0) s += 2 * std::sqrt(q);
    }
  return s * hy * hz;
}

// Volume of a ball of radius r (centre c) with y in [lo, hi], cut by planes
// along y only: plain caps.
double slab_volume(double r, double c, double lo, double hi) {
  auto above = [&](double h) {
    if (h >= r) return 0.0;
    if (h <= -r) return 4.0 / 3.0 * pi * r * r * r;
    const double t = r - h;
    return pi * t * t * (3 * r - t) / 3;
  };
  return above(lo - c) - above(hi - c);
}
}  // namespace

TEST_CASE("ball volume in a quadrant: exact special cases and an independent integration") {
  CHECK(ga::ball_quadrant_volume(R, 0, 0) == doctest::Approx(V / 4).epsilon(1e-13));
  CHECK(ga::ball_quadrant_volume(R, -2 * R, 0) == doctest::Approx(V / 2).epsilon(1e-13));
  // y and z play the same role, though the integration runs along y only
  CHECK(ga::ball_quadrant_volume(R, -0.3 * R, -0.4 * R) ==
        doctest::Approx(ga::ball_quadrant_volume(R, -0.4 * R, -0.3 * R)).epsilon(1e-12));
  CHECK(ga::ball_quadrant_volume(R, 0.5 * R, 0.2 * R) ==
        doctest::Approx(ga::ball_quadrant_volume(R, 0.2 * R, 0.5 * R)).epsilon(1e-12));
  for (double a : {-0.9, -0.5, -0.1, 0.0, 0.2, 0.6})
    for (double b : {-0.7, -0.2, 0.1, 0.5}) {
      const double exact = ga::ball_quadrant_volume(R, a * R, b * R);
      CHECK(exact == doctest::Approx(brute_quadrant(R, a * R, b * R)).epsilon(2e-5).scale(V));
    }
  // the pieces of a ball cut by a grid add up to the ball, wherever it sits
  gd::random_stream rng(3);
  for (int t = 0; t < 200; ++t) {
    const double cy = rng.uniform(0.01, 0.02), cz = rng.uniform(0.01, 0.02), bin = 0.005 * rng.uniform(0.3, 1.2);
    double sum = 0;
    const int n = int(0.03 / bin) + 1;  // the bins cover [0, 0.03] and more
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) sum += ga::ball_in_rectangle(R, cy, cz, j * bin, (j + 1) * bin, k * bin, (k + 1) * bin);
    CHECK(sum == doctest::Approx(V).epsilon(1e-12));
  }
}

TEST_CASE("packing fraction of regular lattices placed across bin boundaries is exact") {
  const double w = 0.02, bin = 0.005;
  auto lattice = [&](double sy, double oy, double sz, double oz, int ny, int nz) {
    gd::particles p;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k)
          p.add({.radius = R, .mass = 1, .position = {(i + 0.5) * w / 8, oy + j * sy, oz + k * sz}});
    return p;
  };
  SUBCASE("touching simple cubic lattice, offset: pi/6 in every bin") {
    const gd::particles p = lattice(2 * R, 0.0003, 2 * R, 0.0007, 40, 24);
    const ga::packing_report r = ga::packing_fraction(p, {.y_lo = 0.01, .y_hi = 0.08, .z_lo = 0.01, .z_hi = 0.055, .bin = bin, .width = w});
    CHECK(r.ny == 14);
    CHECK(r.nz == 9);
    for (std::size_t j = 0; j < r.ny; ++j)
      for (std::size_t k = 0; k < r.nz; ++k) CHECK(r.at(j, k) == doctest::Approx(pi / 6).epsilon(1e-12));
    CHECK(r.mean == doctest::Approx(pi / 6).epsilon(1e-12));
    CHECK(r.sigma < 1e-9);
  }
  SUBCASE("3 mm spacing along y across 5 mm bins: the cap volumes, bin by bin") {
    // z at the bin centres, so only the y boundaries cut spheres
    const gd::particles p = lattice(0.003, 0.0004, bin, 0.0025, 30, 4);
    const ga::packing_report r = ga::packing_fraction(p, {.y_lo = 0, .y_hi = 0.08, .z_lo = 0, .z_hi = 0.02, .bin = bin, .width = w});
    for (std::size_t j = 0; j < r.ny; ++j) {
      double v = 0;
      for (int q = 0; q < 30; ++q) v += 8 * slab_volume(R, 0.0004 + q * 0.003, j * bin, (j + 1) * bin);
      for (std::size_t k = 0; k < r.nz; ++k) CHECK(r.at(j, k) == doctest::Approx(v / (bin * bin * w)).epsilon(1e-12));
    }
    // centre counting would not give this: the bins differ
    CHECK(std::fabs(r.at(0, 0) - r.at(1, 0)) > 0.01);
  }
  SUBCASE("centres on the bin corners: four quarter spheres per bin and row") {
    const gd::particles p = lattice(bin, 0.0, bin, 0.0, 9, 5);
    const ga::packing_report r = ga::packing_fraction(p, {.y_lo = 0, .y_hi = 0.04, .z_lo = 0, .z_hi = 0.02, .bin = bin, .width = w});
    for (std::size_t j = 0; j < r.ny; ++j)
      for (std::size_t k = 0; k < r.nz; ++k) CHECK(r.at(j, k) == doctest::Approx(8 * V / (bin * bin * w)).epsilon(1e-12));
  }
}

TEST_CASE("overlap against depth: a stacked column with known overlaps") {
  // a vertical chain, overlaps growing downwards by 1 um per contact
  gd::particles p;
  double z = 0.05;
  std::vector<double> overlap;
  for (int k = 0; k < 40; ++k) {
    p.add({.radius = R, .mass = 1, .position = {0.01, 0.02, z}});
    const double d = 1e-6 * (k + 1);
    overlap.push_back(d);
    z -= 2 * R - d;
  }
  const gd::domain d = gd::domain::channel(0.02, 0.04);
  const double surface = 0.05 + R;
  const ga::overlap_profile o = ga::overlap_by_depth(p, d, z, surface, 0.005, 5e6, 0.2, 2500, 0.55, 1.625);
  // each contact is counted once, in the row of its midpoint
  std::size_t total = 0;
  for (std::size_t c : o.contacts) total += c;
  CHECK(total == 39);
  double weighted = 0;
  for (std::size_t k = 0; k < o.contacts.size(); ++k) weighted += o.mean_overlap[k] * double(o.contacts[k]);
  double expect = 0;
  for (int k = 0; k < 39; ++k) expect += overlap[std::size_t(k)];
  CHECK(weighted == doctest::Approx(expect).epsilon(1e-9));
  // Coste's prediction grows with depth as F0^(2/3)
  CHECK(o.coste.front() > o.coste.back());
  const double F0 = 2500 * 0.55 * (surface - o.z_center[0]) * pi * R * R * 1.625;
  CHECK(o.coste[0] == doctest::Approx(gd::theory::static_overlap(5e6, 0.2, R, F0)));
}
