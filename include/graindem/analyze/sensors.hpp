#pragma once
// In-situ sensors of the seed paper, sampled from a running simulation so no
// full dumps are needed:
//   sensor_grid     0.5 cm x 0.5 cm yz bins over the channel's whole width;
//                   per bin, over the particles whose centre lies in it: count,
//                   mean net force magnitude and y component (LIGGGHTS' f:
//                   contacts + walls + gravity), mean overlap of their
//                   contacts, mean velocity components and speed, mean
//                   per-particle virial stress (LIGGGHTS compute stress/atom:
//                   -(m v_a v_b + 1/2 sum_j r_ij,a F_ij,b), pressure x volume,
//                   pair contributions only), and optionally the packing
//                   fraction with volumes split exactly across bins; with
//                   grid_spec::inside_bins also the authors' measures: the
//                   mean overlap per particle (a particle without contact
//                   counting 0), and the count, forces, overlaps and
//                   velocities over the particles wholly inside a bin only
//                   (centre at least r from every y and z edge: the central
//                   2.5 x 2.5 mm of a 5 mm bin, as the paper's text and its
//                   authors' MATLAB define a bin's particles)
//   sensor_columns  0.5 cm columns along y: mean height of the top N_h
//                   particle centres, N_h = column area / particle cross-section
//                   = w * 0.5 cm / (pi R^2) by default
//   tracers         chosen particles' own positions, velocities and forces
//   sampling        every 1 ms for the first 0.25 s, every 10 ms after
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <graindem/analyze/packing.hpp>
#include <graindem/contact/contact.hpp>
#include <graindem/core/error.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::analyze {

struct sampling {
  double fine_every = 1e-3, fine_until = 0.25, coarse_every = 1e-2;  // [s]
  // True when a sample is due at time t (measured from t0), to within dt/2.
  bool due(double t, double dt) const {
    const double every = t < fine_until - 0.5 * dt ? fine_every : coarse_every;
    const double base = t < fine_until - 0.5 * dt ? 0.0 : fine_until;
    const double k = std::round((t - base) / every);
    return std::fabs(t - base - k * every) < 0.5 * dt;
  }
};

struct grid_spec {
  double y_lo = 0, y_hi = 0, z_lo = 0, z_hi = 0;  // [m]
  double bin = 0.005;                            // [m]
  double width = 0;                              // [m] periodic x extent
  bool packing = false;                          // also the exact packing fraction (costly)
  bool inside_bins = false;                      // also the authors' measures (see the top)
};

// The measures over the particles wholly inside each bin (grid_spec::inside_bins).
struct inside_sample {
  std::vector<double> count, force, force_y, overlap, overlap_pp, vx, vy, vz, speed;
  // the sums in their fixed order (for reductions and records); count first
  std::array<std::vector<double>*, 9> all() {
    return {&count, &force, &force_y, &overlap, &overlap_pp, &vx, &vy, &vz, &speed};
  }
  std::array<const std::vector<double>*, 9> all() const {
    return {&count, &force, &force_y, &overlap, &overlap_pp, &vx, &vy, &vz, &speed};
  }
};

// One sample of every bin; arrays are [ny * nz], index k * ny + j.
struct grid_sample {
  double time = 0;
  std::vector<std::uint32_t> count;
  std::vector<double> force, force_y, overlap, vx, vy, vz, speed;
  std::array<std::vector<double>, 6> stress;  // xx yy zz xy xz yz [N m]
  std::vector<double> phi;                    // empty unless grid_spec::packing
  // empty unless grid_spec::inside_bins: the mean per-particle overlap over
  // every centre in the bin, and the wholly-inside particles' measures
  std::vector<double> overlap_pp;
  inside_sample inside;
};

// Per-particle sums over a particle's contacts: overlap, contact count and the
// pair virial 1/2 sum_j r_ij,a F_ij,b (xx yy zz xy xz yz) [N m].
struct particle_measures {
  std::vector<double> overlap_sum, contacts;
  std::vector<std::array<double, 6>> virial;
  void resize(std::size_t n) {
    overlap_sum.assign(n, 0.0);
    contacts.assign(n, 0.0);
    virial.assign(n, std::array<double, 6>{});
  }
  // A contact's overlap, counted for both particles.
  void add_overlap(std::size_t i, std::size_t j, double overlap) {
    overlap_sum[i] += overlap;
    overlap_sum[j] += overlap;
    contacts[i] += 1;
    contacts[j] += 1;
  }
  // One contact between i and j: r_i - r_j = d, force f on i (-f on j).
  void add(std::size_t i, std::size_t j, double overlap, const vec3d& d, const vec3d& f) {
    add_overlap(i, j, overlap);
    const std::array<double, 6> v{d.x * f.x, d.y * f.y, d.z * f.z, d.x * f.y, d.x * f.z, d.y * f.z};
    for (std::size_t q = 0; q < 6; ++q) {
      virial[i][q] += 0.5 * v[q];
      virial[j][q] += 0.5 * v[q];
    }
  }
};

// The measures of a simulation's particle-particle contacts (walls excluded,
// as in LIGGGHTS' stress/atom pair term).
template <class Sim>
particle_measures contact_measures(const Sim& sim) {
  particle_measures pm;
  pm.resize(sim.state().size());
  sim.visit_contacts([&](std::size_t i, std::size_t j, std::size_t, const contact<double, particle_pair>& c) {
    pm.add(i, j, c.deltan, c.delta, c.force_i);
  });
  return pm;
}

// The per-particle virial stress of LIGGGHTS compute stress/atom (pressure x
// volume, [N m]): -(m v_a v_b + virial_ab), xx yy zz xy xz yz.
inline std::array<double, 6> particle_stress(const particles& p, std::size_t i, const particle_measures& pm) {
  const vec3d v = p.velocity(i);
  const double m = p.mass(i);
  const std::array<double, 6> kin{m * v.x * v.x, m * v.y * v.y, m * v.z * v.z, m * v.x * v.y, m * v.x * v.z, m * v.y * v.z};
  std::array<double, 6> s{};
  for (std::size_t c = 0; c < 6; ++c) s[c] = -(kin[c] + pm.virial[i][c]);
  return s;
}

class sensor_grid {
 public:
  explicit sensor_grid(grid_spec g) : g_(g) {
    if (!(g_.bin > 0) || !(g_.y_hi > g_.y_lo) || !(g_.z_hi > g_.z_lo) || !(g_.width > 0))
      throw configuration_error(graindem::message("sensor grid: bin ", g_.bin, " m over y [", g_.y_lo, ", ",
                                                          g_.y_hi, "], z [", g_.z_lo, ", ", g_.z_hi, "], width ",
                                                          g_.width, " m"));
    ny_ = std::size_t(std::ceil((g_.y_hi - g_.y_lo) / g_.bin - 1e-9));
    nz_ = std::size_t(std::ceil((g_.z_hi - g_.z_lo) / g_.bin - 1e-9));
  }
  std::size_t ny() const { return ny_; }
  std::size_t nz() const { return nz_; }
  const grid_spec& spec() const { return g_; }

  // The bin of a particle centre, or -1 outside the grid.
  std::ptrdiff_t bin_of(const vec3d& x) const {
    const double fy = (x.y - g_.y_lo) / g_.bin, fz = (x.z - g_.z_lo) / g_.bin;
    if (!(fy >= 0) || !(fz >= 0) || x.y >= g_.y_hi || x.z >= g_.z_hi) return -1;
    const std::size_t j = std::min(ny_ - 1, std::size_t(fy)), k = std::min(nz_ - 1, std::size_t(fz));
    return std::ptrdiff_t(k * ny_ + j);
  }

  // A sample of the simulation's current state (after a step). Under a
  // distributed decomposition every process calls it: each sums its owned
  // particles (their contact measures are complete: a process evaluates
  // every contact of its particles) and the sums are reduced over the
  // processes, so every process gets the sample of the whole bed.
  template <class Sim>
  grid_sample sample(const Sim& sim) const {
    const particles& p = sim.state();
    const particle_measures pm = contact_measures(sim);
    grid_sample s;
    std::vector<double> ocnt, ocnt_in;
    accumulate(p, pm, sim.share_count(), s, ocnt, ocnt_in);
    // the exact packing fraction from each process's volumes in the bins, in the same reduction
    packing_volumes pv;
    if (g_.packing) pv = volumes_in_bins(p, sim.share_count(), packing_grid_of());
    std::vector<double> all;
    std::vector<double> count(s.count.begin(), s.count.end());
    std::vector<std::vector<double>*> sums{&count,        &s.force,      &s.force_y,    &s.overlap,   &s.vx,
                                           &s.vy,         &s.vz,         &s.speed,      &s.stress[0], &s.stress[1],
                                           &s.stress[2],  &s.stress[3],  &s.stress[4],  &s.stress[5], &ocnt,
                                           &pv.volume,    &s.overlap_pp, &ocnt_in};
    for (std::vector<double>* v : s.inside.all()) sums.push_back(v);
    for (const std::vector<double>* v : sums) all.insert(all.end(), v->begin(), v->end());
    sim.decomposition().sum_in_place(all);
    std::size_t at = 0;
    for (std::vector<double>* v : sums) {
      std::copy(all.begin() + std::ptrdiff_t(at), all.begin() + std::ptrdiff_t(at + v->size()), v->begin());
      at += v->size();
    }
    for (std::size_t q = 0; q < count.size(); ++q) s.count[q] = std::uint32_t(count[q]);
    normalise(s, ocnt, ocnt_in);
    if (g_.packing) s.phi = packing_from_volumes(pv, packing_grid_of()).phi;
    s.time = sim.time();
    return s;
  }

  // A sample from particle data and per-particle contact measures (from a
  // simulation, or from a dump: see analyze/dump_series.hpp).
  grid_sample sample(const particles& p, const particle_measures& pm, double time) const {
    if (pm.overlap_sum.size() != p.size() || pm.contacts.size() != p.size() || pm.virial.size() != p.size())
      throw configuration_error(graindem::message("sensor grid: contact measures for ", pm.overlap_sum.size(),
                                                          " particles, the particle data has ", p.size()));
    grid_sample s;
    std::vector<double> ocnt, ocnt_in;
    accumulate(p, pm, p.size(), s, ocnt, ocnt_in);
    normalise(s, ocnt, ocnt_in);
    s.time = time;
    if (g_.packing) s.phi = packing_fraction(p, packing_grid_of()).phi;
    return s;
  }

 private:
  packing_grid packing_grid_of() const {
    return {.y_lo = g_.y_lo, .y_hi = g_.y_hi, .z_lo = g_.z_lo, .z_hi = g_.z_hi, .bin = g_.bin, .width = g_.width};
  }

  // The sums per bin over particles [0, n), and the contact counts behind
  // the overlaps (of every centre in the bin, and of the wholly-inside
  // particles), before they become means.
  void accumulate(const particles& p, const particle_measures& pm, std::size_t n, grid_sample& s,
                  std::vector<double>& ocnt, std::vector<double>& ocnt_in) const {
    const std::size_t nb = ny_ * nz_;
    s.count.assign(nb, 0);
    for (auto* v : {&s.force, &s.force_y, &s.overlap, &s.vx, &s.vy, &s.vz, &s.speed}) v->assign(nb, 0.0);
    for (auto& v : s.stress) v.assign(nb, 0.0);
    const auto& osum = pm.overlap_sum;
    const auto& ocount = pm.contacts;
    ocnt.assign(nb, 0.0);
    ocnt_in.clear();
    if (g_.inside_bins) {
      s.overlap_pp.assign(nb, 0.0);
      for (std::vector<double>* v : s.inside.all()) v->assign(nb, 0.0);
      ocnt_in.assign(nb, 0.0);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::ptrdiff_t b = bin_of(p.position(i));
      if (b < 0) continue;
      const std::size_t q = std::size_t(b);
      const vec3d f = p.force(i), v = p.velocity(i);
      ++s.count[q];
      s.force[q] += std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
      s.force_y[q] += f.y;
      s.overlap[q] += osum[i];
      ocnt[q] += ocount[i];
      s.vx[q] += v.x;
      s.vy[q] += v.y;
      s.vz[q] += v.z;
      s.speed[q] += std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
      const std::array<double, 6> sigma = particle_stress(p, i, pm);
      for (std::size_t c = 0; c < 6; ++c) s.stress[c][q] += sigma[c];
      if (!g_.inside_bins) continue;
      const double own = ocount[i] > 0 ? osum[i] / ocount[i] : 0.0;
      s.overlap_pp[q] += own;
      if (!wholly_inside(p.position(i), p.radius(i), q)) continue;
      inside_sample& in = s.inside;
      in.count[q] += 1;
      in.force[q] += std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
      in.force_y[q] += f.y;
      in.overlap[q] += osum[i];
      ocnt_in[q] += ocount[i];
      in.overlap_pp[q] += own;
      in.vx[q] += v.x;
      in.vy[q] += v.y;
      in.vz[q] += v.z;
      in.speed[q] += std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    }
  }
  // True when the sphere at x of radius r lies within bin q's y and z edges.
  bool wholly_inside(const vec3d& x, double r, std::size_t q) const {
    const std::size_t j = q % ny_, k = q / ny_;
    const double y0 = g_.y_lo + double(j) * g_.bin, z0 = g_.z_lo + double(k) * g_.bin;
    return x.y - r >= y0 && x.y + r <= y0 + g_.bin && x.z - r >= z0 && x.z + r <= z0 + g_.bin;
  }
  static void normalise(grid_sample& s, const std::vector<double>& ocnt, const std::vector<double>& ocnt_in) {
    const bool inside = !ocnt_in.empty();
    for (std::size_t q = 0; q < s.count.size(); ++q) {
      if (ocnt[q] > 0) s.overlap[q] /= ocnt[q];
      if (inside) {
        inside_sample& in = s.inside;
        if (ocnt_in[q] > 0) in.overlap[q] /= ocnt_in[q];
        if (in.count[q] > 0)
          for (auto* v : {&in.force, &in.force_y, &in.overlap_pp, &in.vx, &in.vy, &in.vz, &in.speed})
            (*v)[q] /= in.count[q];
      }
      if (s.count[q] == 0) continue;
      const double n = double(s.count[q]);
      for (auto* v : {&s.force, &s.force_y, &s.vx, &s.vy, &s.vz, &s.speed}) (*v)[q] /= n;
      for (auto& v : s.stress) v[q] /= n;
      if (inside) s.overlap_pp[q] /= n;
    }
  }

  grid_spec g_;
  std::size_t ny_ = 0, nz_ = 0;
};

struct column_spec {
  double y_lo = 0, y_hi = 0;  // [m]
  double bin = 0.005;         // [m]
  std::size_t top = 0;        // N_h; 0: w * bin / (pi R^2) rounded, R the mean radius
  double width = 0;           // [m]
};

// Mean height of the top N_h particle centres in each column.
class sensor_columns {
 public:
  explicit sensor_columns(column_spec c) : c_(c) {
    if (!(c_.bin > 0) || !(c_.y_hi > c_.y_lo) || !(c_.width > 0))
      throw configuration_error(graindem::message("sensor columns: bin ", c_.bin, " m over y [", c_.y_lo, ", ",
                                                          c_.y_hi, "], width ", c_.width, " m"));
    n_ = std::size_t(std::ceil((c_.y_hi - c_.y_lo) / c_.bin - 1e-9));
  }
  std::size_t columns() const { return n_; }

  // N_h for particles of radius R.
  std::size_t top_count(double R) const {
    if (c_.top) return c_.top;
    return std::max<std::size_t>(1, std::size_t(std::llround(c_.width * c_.bin / (3.14159265358979323846 * R * R))));
  }

  // N_h for these particles: the spec's, or from their mean radius.
  std::size_t top_count(const particles& p) const {
    if (c_.top || p.empty()) return top_count(1.0);
    double rsum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) rsum += p.radius(i);
    return top_count(rsum / double(p.size()));
  }

  // N_h for a simulation's whole bed: the spec's, or from the whole bed's
  // mean radius (collective when distributed: a process may hold only its share).
  template <class Sim>
  std::size_t top_count_of(const Sim& sim) const {
    const double rsum = sim.decomposition().sum([&] {
      double r = 0;
      for (std::size_t i = 0; i < sim.share_count(); ++i) r += sim.state().radius(i);
      return r;
    }());
    const double n = double(sim.total_count());
    return top_count(n > 0 ? rsum / n : 1.0);
  }

  // Heights [m] per column of a simulation's particles; under a
  // distributed decomposition every process calls it and gets the heights
  // of the whole bed (each process's highest N_h per column are gathered).
  template <class Sim>
  std::vector<double> sample_of(const Sim& sim, std::size_t nh) const {
    std::vector<std::vector<double>> z = tops(sim.state(), sim.share_count(), nh);
    std::vector<double> mine(n_ * nh, std::nan(""));
    for (std::size_t c = 0; c < n_; ++c) std::copy(z[c].begin(), z[c].end(), mine.begin() + std::ptrdiff_t(c * nh));
    const std::vector<double> all = sim.decomposition().allgather(std::move(mine));
    for (auto& v : z) v.clear();
    for (std::size_t k = 0; k < all.size(); ++k)
      if (!std::isnan(all[k])) z[(k % (n_ * nh)) / nh].push_back(all[k]);
    // gathered from several processes, a column's heights are summed in an
    // order that does not depend on which process held them
    return heights(z, nh, sim.decomposition().size() > 1);
  }

  // Heights [m] per column (NaN for a column with no particle).
  std::vector<double> sample(const particles& p) const {
    const std::size_t nh = top_count(p);
    return heights(tops(p, p.size(), nh), nh);
  }

 private:
  // The highest nh centre heights of particles [0, n) in each column.
  std::vector<std::vector<double>> tops(const particles& p, std::size_t n, std::size_t nh) const {
    std::vector<std::vector<double>> z(n_);
    for (std::size_t i = 0; i < n; ++i) {
      const vec3d x = p.position(i);
      const double f = (x.y - c_.y_lo) / c_.bin;
      if (!(f >= 0) || x.y >= c_.y_hi) continue;
      z[std::min(n_ - 1, std::size_t(f))].push_back(x.z);
    }
    for (auto& v : z) {
      const std::size_t k = std::min(nh, v.size());
      if (k == 0) continue;
      std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k - 1), v.end(), std::greater<>());
      v.resize(k);
    }
    return z;
  }
  // The mean of the highest nh of each column's heights (`sorted`: summed
  // from the highest down, so the order they were gathered in cannot matter).
  std::vector<double> heights(std::vector<std::vector<double>> z, std::size_t nh, bool sorted = false) const {
    std::vector<double> h(n_, std::nan(""));
    for (std::size_t c = 0; c < n_; ++c) {
      auto& v = z[c];
      if (v.empty()) continue;
      const std::size_t k = std::min(nh, v.size());
      std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k - 1), v.end(), std::greater<>());
      if (sorted) std::sort(v.begin(), v.begin() + std::ptrdiff_t(k), std::greater<>());
      double s = 0;
      for (std::size_t q = 0; q < k; ++q) s += v[q];
      h[c] = s / double(k);
    }
    return h;
  }

 public:

  // The fill height of a resting bed: the mean over the columns of their
  // top-layer centre height, plus the largest radius (0 without particles).
  double surface_height(const particles& p) const {
    const double h = mean_height(sample(p));
    return std::isnan(h) ? 0.0 : h + p.max_radius();
  }
  // The same for a simulation's whole bed (collective when distributed).
  template <class Sim>
  double surface_height_of(const Sim& sim) const {
    const double h = mean_height(sample_of(sim, top_count_of(sim)));
    const double radius = sim.decomposition().max(sim.state().max_radius());
    return std::isnan(h) ? 0.0 : h + radius;
  }

 private:
  // The mean over the columns holding particles, NaN if none does.
  static double mean_height(const std::vector<double>& heights) {
    double s = 0;
    std::size_t n = 0;
    for (double v : heights)
      if (std::isfinite(v)) s += v, ++n;
    return n ? s / double(n) : std::nan("");
  }

  column_spec c_;
  std::size_t n_ = 0;
};

struct tracer_sample {
  std::int64_t id;
  vec3d position, velocity, force;
  bool present;  // false once the particle has left the simulation
};

// Chosen particles, followed by id.
class tracers {
 public:
  explicit tracers(std::vector<std::int64_t> ids) : ids_(std::move(ids)) {}
  const std::vector<std::int64_t>& ids() const { return ids_; }
  // Under a distributed decomposition every process calls it; the owner of
  // each tracer supplies it.
  template <class Sim>
  std::vector<tracer_sample> sample_of(const Sim& sim) const {
    const particles& p = sim.state();
    std::vector<double> v(10 * ids_.size(), 0.0);
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const std::ptrdiff_t i = p.index_of(ids_[k]);
      if (i < 0 || std::size_t(i) >= sim.share_count()) continue;
      const vec3d a = p.position(std::size_t(i)), b = p.velocity(std::size_t(i)), c = p.force(std::size_t(i));
      const double row[10] = {1, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z};
      std::copy(row, row + 10, v.begin() + std::ptrdiff_t(10 * k));
    }
    sim.decomposition().sum_in_place(v);
    std::vector<tracer_sample> out;
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const double* r = &v[10 * k];
      if (r[0] > 0) out.push_back({ids_[k], {r[1], r[2], r[3]}, {r[4], r[5], r[6]}, {r[7], r[8], r[9]}, true});
      else out.push_back({ids_[k], {}, {}, {}, false});
    }
    return out;
  }

  std::vector<tracer_sample> sample(const particles& p) const {
    std::vector<tracer_sample> out;
    out.reserve(ids_.size());
    for (std::int64_t id : ids_) {
      const std::ptrdiff_t i = p.index_of(id);
      if (i < 0) out.push_back({id, {}, {}, {}, false});
      else out.push_back({id, p.position(std::size_t(i)), p.velocity(std::size_t(i)), p.force(std::size_t(i)), true});
    }
    return out;
  }

 private:
  std::vector<std::int64_t> ids_;
};

}  // namespace graindem::analyze
