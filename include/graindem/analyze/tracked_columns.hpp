#pragma once
// Column heights from the same particles all along a run, as the seed
// paper's authors measured them (SID_runout's findHeights_overlaps_init.m and
// _allother.m): at t = 0 each 0.5 cm column records the ids of its top N_h
// particles; every later sample averages the current heights of those ids,
// leaving out any more than two standard deviations from their mean.
//
// sensor_columns re-selects the top N_h at every sample instead, which can
// only raise a column's height when grains are thrown up and fall back
// elsewhere; the record keeps both, so Delta z is given both ways.
//
// Two cuts of the same heights: graindem's (population sigma, a height more
// than 2 sigma off left out, at every sample) and the authors' to the letter
// (findHeights_overlaps_allother.m: MATLAB's std, with N - 1, a height at 2
// sigma or more off left out; findHeights_overlaps_init.m: no cut at t = 0).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <graindem/analyze/sensors.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::analyze {

class tracked_columns {
 public:
  tracked_columns() = default;
  // Columns following `ids` (columns x nh, -1 for an empty slot).
  tracked_columns(const column_spec& c, std::size_t nh, std::vector<std::int64_t> ids)
      : nh_(nh), ids_(std::move(ids)) {
    n_ = sensor_columns(c).columns();
    if (ids_.size() != n_ * nh_)
      throw configuration_error(graindem::message("tracked columns: ", ids_.size(), " ids for ", n_,
                                                          " columns of ", nh_));
    index();
  }

  // Each column's top nh (height, id) among particles [0, n) of p, highest
  // first, ties broken by id so the choice does not depend on storage order
  // (a distributed run gathers every process's candidates and passes them to choose).
  static std::vector<std::pair<double, std::int64_t>> candidates(const column_spec& c, std::size_t nh,
                                                                 const particles& p, std::size_t n) {
    const std::size_t nc = sensor_columns(c).columns();
    std::vector<std::vector<std::pair<double, std::int64_t>>> z(nc);
    for (std::size_t i = 0; i < n; ++i) {
      const vec3d x = p.position(i);
      const double f = (x.y - c.y_lo) / c.bin;
      if (!(f >= 0) || x.y >= c.y_hi) continue;
      z[std::min(nc - 1, std::size_t(f))].push_back({x.z, p.id()[i]});
    }
    std::vector<std::pair<double, std::int64_t>> out(nc * nh, {std::nan(""), -1});
    for (std::size_t col = 0; col < nc; ++col) {
      auto& v = z[col];
      std::sort(v.begin(), v.end(), higher);
      for (std::size_t k = 0; k < std::min(nh, v.size()); ++k) out[col * nh + k] = v[k];
    }
    return out;
  }
  // The top nh per column of several candidate lists (one per process), as ids.
  static std::vector<std::int64_t> choose(std::size_t columns, std::size_t nh,
                                          const std::vector<std::pair<double, std::int64_t>>& all) {
    std::vector<std::int64_t> ids(columns * nh, -1);
    const std::size_t per = columns * nh;
    std::vector<std::vector<std::pair<double, std::int64_t>>> by_column(columns);
    for (std::size_t k = 0; k < all.size(); ++k)
      if (all[k].second >= 0) by_column[(k % per) / nh].push_back(all[k]);
    for (std::size_t col = 0; col < columns; ++col) {
      auto& v = by_column[col];
      std::sort(v.begin(), v.end(), higher);
      for (std::size_t k = 0; k < std::min(nh, v.size()); ++k) ids[col * nh + k] = v[k].second;
    }
    return ids;
  }

  template <class Sim>
  static tracked_columns of(const column_spec& c, std::size_t nh, const Sim& sim) {
    const std::size_t nc = sensor_columns(c).columns();
    auto mine = candidates(c, nh, sim.state(), sim.share_count());
    // every process's candidates (ids below 2^53 travel exactly as doubles)
    std::vector<double> flat;
    for (const auto& [z, id] : mine) flat.insert(flat.end(), {z, double(id)});
    const std::vector<double> all = sim.decomposition().allgather(std::move(flat));
    mine.clear();
    for (std::size_t k = 0; k + 1 < all.size(); k += 2) mine.push_back({all[k], std::int64_t(all[k + 1])});
    return tracked_columns(c, nh, choose(nc, nh, mine));
  }

  std::size_t columns() const { return n_; }
  std::size_t top() const { return nh_; }
  const std::vector<std::int64_t>& ids() const { return ids_; }

  // Heights [m] per column now (NaN where none of its particles is left);
  // collective when distributed (every process gets the whole bed's).
  template <class Sim>
  std::vector<double> sample_of(const Sim& sim) const {
    return heights(gathered_slot_heights(sim));
  }
  // Every tracked id's current height over the whole bed (NaN where absent);
  // collective when distributed.
  template <class Sim>
  std::vector<double> gathered_slot_heights(const Sim& sim) const {
    std::vector<double> z = slot_heights(sim.state(), sim.share_count());
    // each slot is filled on the one process that owns the particle
    std::vector<double> have(z.size());
    for (std::size_t k = 0; k < z.size(); ++k) have[k] = std::isnan(z[k]) ? 0.0 : 1.0;
    for (double& v : z)
      if (std::isnan(v)) v = 0.0;
    sim.decomposition().sum_in_place(z);
    sim.decomposition().sum_in_place(have);
    for (std::size_t k = 0; k < z.size(); ++k)
      if (have[k] == 0) z[k] = std::nan("");
    return z;
  }

  // From the slot heights (NaN for a particle not present): per column the
  // mean of those within two standard deviations of the column's mean.
  std::vector<double> heights(const std::vector<double>& z) const {
    std::vector<double> h(n_, std::nan(""));
    for (std::size_t c = 0; c < n_; ++c) {
      double s = 0, s2 = 0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < nh_; ++k) {
        const double v = z[c * nh_ + k];
        if (std::isnan(v)) continue;
        s += v;
        s2 += v * v;
        ++n;
      }
      if (!n) continue;
      const double mean = s / double(n), sigma = std::sqrt(std::max(0.0, s2 / double(n) - mean * mean));
      double kept = 0;
      std::size_t m = 0;
      for (std::size_t k = 0; k < nh_; ++k) {
        const double v = z[c * nh_ + k];
        if (std::isnan(v) || std::fabs(v - mean) > 2 * sigma) continue;
        kept += v;
        ++m;
      }
      h[c] = m ? kept / double(m) : mean;
    }
    return h;
  }
  std::vector<double> sample(const particles& p) const { return heights(slot_heights(p, p.size())); }

  // The authors' cut of the same slot heights: at the first sample (t = 0)
  // the plain mean of the column's heights; later the mean of those with
  // |h - mean| / s < 2, s the sample standard deviation (N - 1); where s is
  // 0 every ratio is 0/0, NaN, which MATLAB's ">= 2" does not drop, so the
  // whole column is kept, as here.
  std::vector<double> authors_heights(const std::vector<double>& z, bool first_sample) const {
    std::vector<double> h(n_, std::nan(""));
    for (std::size_t c = 0; c < n_; ++c) {
      double s = 0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < nh_; ++k)
        if (const double v = z[c * nh_ + k]; !std::isnan(v)) {
          s += v;
          ++n;
        }
      if (!n) continue;
      const double mean = s / double(n);
      if (first_sample || n < 2) {
        h[c] = mean;
        continue;
      }
      double ss = 0;
      for (std::size_t k = 0; k < nh_; ++k)
        if (const double v = z[c * nh_ + k]; !std::isnan(v)) ss += (v - mean) * (v - mean);
      const double sd = std::sqrt(ss / double(n - 1));
      double kept = 0;
      std::size_t m = 0;
      for (std::size_t k = 0; k < nh_; ++k) {
        const double v = z[c * nh_ + k];
        if (std::isnan(v) || (sd > 0 && !(std::fabs(v - mean) < 2 * sd))) continue;
        kept += v;
        ++m;
      }
      h[c] = m ? kept / double(m) : mean;
    }
    return h;
  }

 private:
  static bool higher(const std::pair<double, std::int64_t>& a, const std::pair<double, std::int64_t>& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  }
  // The current height of each tracked id among particles [0, n) (NaN where absent).
  std::vector<double> slot_heights(const particles& p, std::size_t n) const {
    std::vector<double> z(ids_.size(), std::nan(""));
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = slot_.find(p.id()[i]);
      if (it != slot_.end()) z[it->second] = p.position(i).z;
    }
    return z;
  }
  void index() {
    slot_.clear();
    for (std::size_t k = 0; k < ids_.size(); ++k)
      if (ids_[k] >= 0) slot_[ids_[k]] = k;
  }
  std::size_t n_ = 0, nh_ = 0;
  std::vector<std::int64_t> ids_;
  std::unordered_map<std::int64_t, std::size_t> slot_;
};

}  // namespace graindem::analyze
