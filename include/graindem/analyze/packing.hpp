#pragma once
// Packing fraction on the paper's yz sensor grid (0.5 cm x 0.5 cm bins
// spanning the channel's whole periodic width in x), with each particle's
// volume split exactly across the bins it straddles: spherical caps across
// one boundary, and the corner pieces where two boundaries cross it. Contact
// overlaps are ignored, as in the paper. Also the mean contact overlap
// delta0 against depth, with Coste's 1D prediction for the overburden load
// F0 = rho phi z pi R^2 g beside it.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <graindem/analyze/theory.hpp>
#include <graindem/core/domain.hpp>
#include <graindem/core/error.hpp>
#include <graindem/core/rounding.hpp>
#include <graindem/neighbor/verlet_list.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::analyze {

namespace detail {
using theory::pi;

// Volume of the ball of radius r (centred at 0) with y > h.
inline double cap_above(double r, double h) {
  if (h >= r) return 0;
  if (h <= -r) return 4.0 / 3.0 * pi * r * r * r;
  const double t = r - h;
  return pi * t * t * (3 * r - t) / 3;
}

// Area of the disc of radius rho with z > b.
inline double segment_above(double rho, double b) {
  if (b >= rho) return 0;
  if (b <= -rho) return pi * rho * rho;
  return rho * rho * std::acos(b / rho) - b * std::sqrt(rho * rho - b * b);
}

// 32-point Gauss-Legendre nodes and weights on [-1, 1].
struct gauss_legendre {
  static constexpr int n = 32;
  std::array<double, n> x{}, w{};
  gauss_legendre() {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = 0;
        for (int k = 1; k <= n; ++k) {
          const double p2 = p1;
          p1 = p0;
          p0 = ((2 * k - 1) * z * p1 - (k - 1) * p2) / k;
        }
        dp = n * (z * p0 - p1) / (z * z - 1);
        const double dz = p0 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-16) break;
      }
      x[std::size_t(i)] = z;
      w[std::size_t(i)] = 2 / ((1 - z * z) * dp * dp);
    }
  }
};

// Integral over [y0, y1] of segment_above(sqrt(r^2 - y^2), b) with the
// substitution y = m - h cos(theta), which smooths the square-root ends.
inline double integrate_segments(double r, double b, double y0, double y1) {
  static const gauss_legendre gl;
  if (!(y1 > y0)) return 0;
  const double m = 0.5 * (y0 + y1), h = 0.5 * (y1 - y0);
  double s = 0;
  for (int k = 0; k < gauss_legendre::n; ++k) {
    const double th = 0.5 * pi * (gl.x[std::size_t(k)] + 1);
    const double y = m - h * std::cos(th);
    const double rho = std::sqrt(std::max(0.0, r * r - y * y));
    s += gl.w[std::size_t(k)] * segment_above(rho, b) * h * std::sin(th);
  }
  return s * 0.5 * pi;
}
}  // namespace detail

// Volume of the ball of radius r centred at 0 with y > a and z > b.
inline double ball_quadrant_volume(double r, double a, double b) {
  using namespace detail;
  if (a >= r || b >= r) return 0;
  if (a <= -r) return cap_above(r, b);
  if (b <= -r) return cap_above(r, a);
  if (a * a + b * b >= r * r) {
    // the edge line (y = a, z = b) misses the ball: at most plain caps
    if (a >= 0 && b >= 0) return 0;
    if (a < 0 && b >= 0) return cap_above(r, b);
    if (b < 0 && a >= 0) return cap_above(r, a);
    return 4.0 / 3.0 * pi * r * r * r - cap_above(r, -a) - cap_above(r, -b);
  }
  // split where the integrand has kinks, |y| = sqrt(r^2 - b^2)
  const double k = std::sqrt(r * r - b * b);
  double v = 0, lo = a;
  for (double edge : {-k, k, r}) {
    if (edge <= lo) continue;
    v += integrate_segments(r, b, lo, edge);
    lo = edge;
  }
  return v;
}

// Volume of the ball of radius r centred at (cy, cz) inside y in [y0, y1],
// z in [z0, z1] (x unbounded).
inline double ball_in_rectangle(double r, double cy, double cz, double y0, double y1, double z0, double z1) {
  const double a0 = y0 - cy, a1 = y1 - cy, b0 = z0 - cz, b1 = z1 - cz;
  return ball_quadrant_volume(r, a0, b0) - ball_quadrant_volume(r, a1, b0) - ball_quadrant_volume(r, a0, b1) +
         ball_quadrant_volume(r, a1, b1);
}

struct packing_grid {
  double y_lo = 0, y_hi = 0;  // [m] along the channel
  double z_lo = 0, z_hi = 0;  // [m] floor to the fill height
  double bin = 0.005;         // [m] the paper's 0.5 cm
  double width = 0;           // [m] x extent the bins span (the periodic width)
};

struct packing_report {
  std::size_t ny = 0, nz = 0;
  std::vector<double> phi;            // [ny * nz], row-major in z: phi[k * ny + j]
  std::vector<double> z_center;       // [nz]
  std::vector<double> row_mean;       // [nz] mean over y at each height
  std::vector<double> row_sigma;      // [nz]
  double mean = 0, sigma = 0;         // over all bins below the surface row
  std::size_t bins_used = 0;
  double at(std::size_t j, std::size_t k) const { return phi[k * ny + j]; }
};

// The volume of particles [0, n) inside each bin of the grid (row-major in
// z), and the grid's rows and columns.
struct packing_volumes {
  std::size_t ny = 0, nz = 0;
  std::vector<double> volume;  // [m^3] per bin, [k * ny + j]
};
inline packing_volumes volumes_in_bins(const particles& p, std::size_t n, const packing_grid& g) {
  if (!(g.bin > 0) || !(g.y_hi > g.y_lo) || !(g.z_hi > g.z_lo) || !(g.width > 0))
    throw configuration_error(graindem::message("packing grid: bin ", g.bin, " m, y [", g.y_lo, ", ", g.y_hi,
                                                        "], z [", g.z_lo, ", ", g.z_hi, "], width ", g.width,
                                                        " m must be non-empty"));
  packing_volumes r;
  r.ny = std::size_t(std::ceil((g.y_hi - g.y_lo) / g.bin - 1e-9));
  r.nz = std::size_t(std::ceil((g.z_hi - g.z_lo) / g.bin - 1e-9));
  std::vector<double>& vol = r.volume;
  vol.assign(r.ny * r.nz, 0.0);
  auto edge_y = [&](std::size_t j) { return std::min(g.y_hi, g.y_lo + double(j) * g.bin); };
  auto edge_z = [&](std::size_t k) { return std::min(g.z_hi, g.z_lo + double(k) * g.bin); };
  for (std::size_t i = 0; i < n; ++i) {
    const vec3d c = p.position(i);
    const double rad = p.radius(i);
    const long j0 = std::max(0L, graindem::detail::clamped_floor((c.y - rad - g.y_lo) / g.bin, -1, long(r.ny)));
    const long j1 = std::min(long(r.ny) - 1, graindem::detail::clamped_floor((c.y + rad - g.y_lo) / g.bin, -1, long(r.ny)));
    const long k0 = std::max(0L, graindem::detail::clamped_floor((c.z - rad - g.z_lo) / g.bin, -1, long(r.nz)));
    const long k1 = std::min(long(r.nz) - 1, graindem::detail::clamped_floor((c.z + rad - g.z_lo) / g.bin, -1, long(r.nz)));
    for (long k = k0; k <= k1; ++k)
      for (long j = j0; j <= j1; ++j)
        vol[std::size_t(k) * r.ny + std::size_t(j)] +=
            ball_in_rectangle(rad, c.y, c.z, edge_y(std::size_t(j)), edge_y(std::size_t(j) + 1), edge_z(std::size_t(k)),
                              edge_z(std::size_t(k) + 1));
  }
  return r;
}

// Packing fraction per bin from the volumes in the bins; the top row (the
// surface bin) is reported but left out of mean and sigma, as in the paper.
// Rows or columns listed in `skip_y` bins from either end can be left out too.
inline packing_report packing_from_volumes(const packing_volumes& v, const packing_grid& g, std::size_t skip_y = 0) {
  packing_report r;
  r.ny = v.ny;
  r.nz = v.nz;
  const std::vector<double>& vol = v.volume;
  auto edge_y = [&](std::size_t j) { return std::min(g.y_hi, g.y_lo + double(j) * g.bin); };
  auto edge_z = [&](std::size_t k) { return std::min(g.z_hi, g.z_lo + double(k) * g.bin); };
  r.phi.resize(vol.size());
  r.z_center.resize(r.nz);
  r.row_mean.assign(r.nz, 0.0);
  r.row_sigma.assign(r.nz, 0.0);
  double sum = 0, sum2 = 0;
  for (std::size_t k = 0; k < r.nz; ++k) {
    const double hz = edge_z(k + 1) - edge_z(k);
    r.z_center[k] = 0.5 * (edge_z(k) + edge_z(k + 1));
    double s = 0, s2 = 0;
    std::size_t n = 0;
    for (std::size_t j = 0; j < r.ny; ++j) {
      const double hy = edge_y(j + 1) - edge_y(j);
      const double phi = vol[k * r.ny + j] / (hy * hz * g.width);
      r.phi[k * r.ny + j] = phi;
      if (j < skip_y || j + skip_y >= r.ny) continue;
      s += phi;
      s2 += phi * phi;
      ++n;
    }
    if (n) {
      r.row_mean[k] = s / double(n);
      r.row_sigma[k] = std::sqrt(std::max(0.0, s2 / double(n) - r.row_mean[k] * r.row_mean[k]));
    }
    if (k + 1 < r.nz) {
      sum += s;
      sum2 += s2;
      r.bins_used += n;
    }
  }
  if (r.bins_used) {
    r.mean = sum / double(r.bins_used);
    r.sigma = std::sqrt(std::max(0.0, sum2 / double(r.bins_used) - r.mean * r.mean));
  }
  return r;
}

// Packing fraction per bin of the particles (see packing_from_volumes).
inline packing_report packing_fraction(const particles& p, const packing_grid& g, std::size_t skip_y = 0) {
  return packing_from_volumes(volumes_in_bins(p, p.size(), g), g, skip_y);
}

// The packing fraction of a simulation's whole bed; under a distributed
// decomposition every process calls it: each sums the volumes of its own
// particles in the bins, the sums are reduced, and every process gets the
// whole bed's report.
template <class Sim>
packing_report packing_fraction_of(const Sim& sim, const packing_grid& g, std::size_t skip_y = 0) {
  packing_volumes v = volumes_in_bins(sim.state(), sim.share_count(), g);
  sim.decomposition().sum_in_place(v.volume);
  return packing_from_volumes(v, g, skip_y);
}

struct overlap_profile {
  std::vector<double> z_center;       // [m]
  std::vector<double> mean_overlap;   // [m] mean delta over the contacts centred in the row
  std::vector<double> coordination;   // contacts per particle of the row
  std::vector<std::size_t> contacts;
  std::vector<double> coste;          // [m] Coste's delta0 for F0 = rho phi (H - z) pi R^2 g
};

// Mean particle-particle overlap against height in rows of `bin`, between
// z_lo and the surface height `surface`.
inline overlap_profile overlap_by_depth(const particles& p, const domain& d, double z_lo, double surface, double bin,
                                        double youngs, double poisson, double density, double phi, double gravity) {
  overlap_profile o;
  const std::size_t nz = std::size_t(std::ceil((surface - z_lo) / bin - 1e-9));
  o.z_center.resize(nz);
  o.mean_overlap.assign(nz, 0.0);
  o.coordination.assign(nz, 0.0);
  o.contacts.assign(nz, 0);
  o.coste.assign(nz, 0.0);
  std::vector<std::size_t> members(nz, 0);
  verlet_list list;
  list.build(p, d, 0.0);
  const image_shifts sh(d);
  double rsum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    rsum += p.radius(i);
    const long k = graindem::detail::clamped_floor((p.position(i).z - z_lo) / bin, -1, long(nz));
    if (k >= 0 && k < long(nz)) ++members[std::size_t(k)];
    for (std::uint32_t e = list.begin(i); e < list.end(i); ++e) {
      const std::size_t j = list.partner(e);
      const vec3d s = sh.shift[list.image(e)];
      const vec3d a = p.position(i), b = p.position(j);
      const double dx = a.x - (b.x + s.x), dy = a.y - (b.y + s.y), dz = a.z - (b.z + s.z);
      const double delta = p.radius(i) + p.radius(j) - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (!(delta > 0)) continue;
      const long kc = graindem::detail::clamped_floor((0.5 * (a.z + b.z + s.z) - z_lo) / bin, -1, long(nz));
      if (kc < 0 || kc >= long(nz)) continue;
      o.mean_overlap[std::size_t(kc)] += delta;
      ++o.contacts[std::size_t(kc)];
    }
  }
  const double R = p.size() ? rsum / double(p.size()) : 0;
  for (std::size_t k = 0; k < nz; ++k) {
    o.z_center[k] = std::min(surface, z_lo + (double(k) + 0.5) * bin);
    if (o.contacts[k]) o.mean_overlap[k] /= double(o.contacts[k]);
    if (members[k]) o.coordination[k] = 2.0 * double(o.contacts[k]) / double(members[k]);
    const double depth = surface - o.z_center[k];
    const double F0 = density * phi * depth * detail::pi * R * R * gravity;
    o.coste[k] = F0 > 0 && R > 0 ? theory::static_overlap(youngs, poisson, R, F0) : 0.0;
  }
  return o;
}

}  // namespace graindem::analyze
