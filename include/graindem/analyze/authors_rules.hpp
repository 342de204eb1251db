#pragma once
// The seed paper's authors' MATLAB measurement (efrizz-umd/SID_runout,
// matlab_code/analysis/Prod_pub), rule by rule, applied to a sensor record,
// so a run can be measured both by graindem's analysis (shock_analysis.hpp)
// and as the authors measured theirs. Columns ii count from the piston wall
// (ii = 1 at y = 0) and rows jj from the surface (jj = 1 the top row), as in
// their code; HP = HarvestAndPlotFun_production_loadonly.m, CS =
// comp_script_loadonly_production_nd_decay.m.
//
//   arrival   MATLAB findpeaks on |mean F_y| of the bin (strict maxima, a
//             plateau at its first sample, no end points); the first peak with
//             |(F - F0) / F0| > 10 (100 at v_p = 10 m/s), F0 the mean |F_y| of
//             the first 1, 2 or 4 samples by column (1 to 25 at 10 m/s), and
//             the last peak when none passes (HP l.1774-1849); no peak: NaN;
//             for 30 < ii < 55 the sample after the peak (HP l.1856-1896)
//   speeds    per row 1 < jj <= N_z - 3 with every arrival of both windows
//             present (the evident intent of HP l.2735; column 1, the
//             piston's, never fitted): position (the bin's
//             left edge) fitted against time, residuals beyond 2 sample
//             standard deviations dropped, fitted again, c the slope
//             (least_fit_fun_nearestneighbor.m); the mean and N - 1 sigma of
//             rows 3..N_z - 3 (CS l.1366-1377)
//   delta_m,  per bin the maximum over the whole series of the overlap and
//   v_m       of |mean v|; per column the mean over rows 1..N_z - 3; the mean
//             and N - 1 sigma over columns 61..71 (CS l.1350-1354)
//   delta0    the t = 0 overlap of columns 10..N_y - 10, the mean over every
//             row (HP l.174-189, CS l.1356)
//   Delta z   per column the mean of the last 6 samples of the tracked height
//             (their cut: tracked_columns::authors_heights) minus its t = 0
//             value; the mean and N - 1 sigma over columns 61..71 (HP
//             l.3140-3227, CS l.1340-1348)
// The windows of the speed fits are the caller's (the paper's text gives
// [0, 15] and [30, 50] cm; the code's own are columns 2..12 or 2..35 and
// 20..40). The authors count rows down from the grain line; a record's rows
// are those its sensors were given: up from the floor (graindem's, which in
// a bed trimmed at H puts the bins a fraction of a millimetre lower) or down
// from the grain line (shock --bins-from grain-line, analyze/grain_line.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <graindem/analyze/shock_analysis.hpp>

namespace graindem::analyze {

struct authors_rule_params {
  double source_speed = 0;     // v_p [m/s]: the baseline schedule and threshold differ at 10 m/s
  std::size_t first_column = 61, last_column = 71;  // the summary columns of delta_m, v_m, Delta z (1-based)
  std::size_t delta0_margin_columns = 10;           // delta0 over columns 10..N_y - 10
  std::size_t final_samples = 6;                    // Delta z: the mean of the last samples
  double velocity_step = 10;   // v_p at and above which the 10 m/s schedule applies (their `vel == 10`)
};

namespace authors_detail {

// MATLAB's findpeaks without options: indices of strict local maxima, a flat
// top counted once at its first sample when the signal rises into it and
// falls after it; the end points and samples next to NaN are never peaks.
inline std::vector<std::size_t> find_peaks(const std::vector<double>& s) {
  std::vector<std::size_t> peaks;
  const std::size_t n = s.size();
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (!std::isfinite(s[k]) || !std::isfinite(s[k - 1]) || !(s[k] > s[k - 1])) continue;
    std::size_t e = k;
    while (e + 1 < n && s[e + 1] == s[k]) ++e;
    if (e + 1 < n && std::isfinite(s[e + 1]) && s[e + 1] < s[k]) peaks.push_back(k);
    k = e;
  }
  return peaks;
}

// Samples the baseline F0 averages for column ii (1-based), HP l.1793-1821.
inline std::size_t baseline_samples(std::size_t ii, bool top_speed) {
  if (!top_speed) return ii < 6 ? 1 : (ii <= 15 ? 2 : 4);
  if (ii < 7) return 1;
  if (ii > 65) return 25;
  if (ii > 45) return 15;
  if (ii > 35) return 8;
  return 2;
}

// Sample index of the arrival in a bin's |F_y| series, or npos.
inline std::size_t arrival_index(const std::vector<double>& f, std::size_t ii, bool top_speed) {
  constexpr std::size_t none = std::size_t(-1);
  const std::vector<std::size_t> peaks = find_peaks(f);
  if (peaks.empty()) return none;
  const std::size_t nb = std::min(baseline_samples(ii, top_speed), f.size());
  double f0 = 0;
  for (std::size_t k = 0; k < nb; ++k) f0 += f[k];
  f0 /= double(nb);
  const double threshold = top_speed ? 100 : 10;
  // their loop: while not found and index < count, so the last peak is taken untested
  std::size_t pick = 0;
  while (pick + 1 < peaks.size() && !(std::fabs((f[peaks[pick]] - f0) / f0) > threshold)) ++pick;
  std::size_t at = peaks[pick];
  if (ii > 30 && ii < 55 && at + 1 < f.size()) ++at;  // "correct to the second to last step"
  return at;
}

// MATLAB's mean and std (N - 1) of the finite values (nanmean, nanstd).
inline mean_sigma nan_mean_std(const std::vector<double>& v) {
  mean_sigma m;
  double s = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      ++m.n;
    }
  if (!m.n) return m;
  m.mean = s / double(m.n);
  double ss = 0;
  for (double x : v)
    if (std::isfinite(x)) ss += (x - m.mean) * (x - m.mean);
  m.sigma = m.n > 1 ? std::sqrt(ss / double(m.n - 1)) : 0.0;
  return m;
}

// least_fit_fun_nearestneighbor.m: y = c t + y0 by least squares, points
// with |residual| > 2 std(residuals) dropped, fitted again.
inline speed_fit fit_position_on_time(const std::vector<double>& t, const std::vector<double>& y) {
  speed_fit s;
  if (t.size() < 3) return s;
  const line_fit first = fit_line(t, y);
  std::vector<double> res(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) res[i] = first.slope * t[i] + first.intercept - y[i];
  const double sd = nan_mean_std(res).sigma;
  std::vector<bool> keep(t.size());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < t.size(); ++i) kept += keep[i] = std::fabs(res[i]) <= 2 * sd;
  const line_fit f = kept >= 2 ? fit_line(t, y, keep) : first;
  s.points = f.points;
  s.rejected = t.size() - f.points;
  if (!(f.slope != 0) || !std::isfinite(f.slope)) return s;  // their c = 0 is NaN
  s.speed = f.slope;
  s.speed_error = f.slope_error;
  s.reliable = true;
  return s;
}

}  // namespace authors_detail

inline shock_result analyze_shock_authors(const sensor_record& r, shock_analysis_params params,
                                          const authors_rule_params& a) {
  using namespace authors_detail;
  if (r.samples() < 3)
    throw configuration_error(graindem::message("authors' analysis: the record has ", r.samples(),
                                                        " samples; at least 3 are needed"));
  if (!(a.source_speed > 0))
    throw configuration_error(graindem::message("authors' analysis: the source speed ", a.source_speed,
                                                        " m/s must be positive (their rules depend on it)"));
  shock_result out;
  out.params = params = resolve(params, r.layout().grid.bin);
  const std::size_t ny = r.ny(), nz = r.nz(), nb = r.bins();
  const double bin = r.layout().grid.bin;
  out.wholly_inside = r.has_quantity("count_in");
  out.overlap_per_particle = r.has_quantity("overlap_pp");
  const std::string in = out.wholly_inside ? "_in" : "";
  out.count_quantity = "count" + in;
  out.overlap_quantity = (out.overlap_per_particle ? "overlap_pp" : "overlap") + in;
  const std::size_t q_count = r.quantity(out.count_quantity), q_fy = r.quantity("force_y" + in),
                    q_overlap = r.quantity(out.overlap_quantity), q_vx = r.quantity("vx" + in),
                    q_vy = r.quantity("vy" + in), q_vz = r.quantity("vz" + in),
                    q_overlap_contact = r.quantity("overlap" + in);
  const bool top_speed = a.source_speed >= a.velocity_step;
  const std::vector<double>& t = r.times();
  const std::size_t ns = r.samples();
  // an empty bin's means are 0/0 in their code
  auto bin_series = [&](std::size_t q, std::size_t b) {
    std::vector<double> s(ns);
    for (std::size_t k = 0; k < ns; ++k) s[k] = r.value(k, q_count, b) > 0 ? r.value(k, q, b) : std::nan("");
    return s;
  };
  out.arrival.assign(nb, std::nan(""));
  out.delta_m.assign(nb, std::nan(""));
  out.v_m.assign(nb, std::nan(""));
  for (std::size_t b = 0; b < nb; ++b) {
    const std::size_t ii = b % ny + 1;
    std::vector<double> f = bin_series(q_fy, b);
    for (double& v : f) v = std::fabs(v);
    const std::size_t at = arrival_index(f, ii, top_speed);
    if (at != std::size_t(-1)) out.arrival[b] = t[at];
    out.delta_m[b] = peak(t, bin_series(q_overlap, b));
    std::vector<double> v(ns);
    for (std::size_t k = 0; k < ns; ++k)
      v[k] = r.value(k, q_count, b) > 0 ? std::hypot(r.value(k, q_vx, b), r.value(k, q_vy, b), r.value(k, q_vz, b))
                                        : std::nan("");
    out.v_m[b] = peak(t, v);
  }
  // rows: jj = nz - k (1 the top); the fits over 1 < jj <= nz - 3, the summary over 3..nz - 3
  auto left_edge = [&](std::size_t j) { return r.layout().grid.y_lo + double(j) * bin; };
  std::vector<double> cws, cps;
  for (std::size_t k = 0; k < nz; ++k) {
    const std::size_t jj = nz - k;
    if (!(jj > 1 && jj + 3 <= nz)) continue;
    depth_row row;
    row.k = k;
    row.z = r.z_center(k);
    row.depth = params.fill_height - row.z;
    std::vector<double> tw, yw, tp, yp;
    bool gap = false;
    for (std::size_t j = 0; j < ny; ++j) {
      const double y = left_edge(j), ta = out.arrival[k * ny + j];
      row.arrivals += std::isfinite(ta);
      if (j == 0) continue;  // their fits begin at column 2 (HP l.2737)
      if (y >= params.cw_window[0] - 1e-12 && y <= params.cw_window[1] + 1e-12) {
        gap = gap || !std::isfinite(ta);
        tw.push_back(ta);
        yw.push_back(y);
      }
      if (y >= params.cp_window[0] - 1e-12 && y <= params.cp_window[1] + 1e-12) {
        gap = gap || !std::isfinite(ta);
        tp.push_back(ta);
        yp.push_back(y);
      }
    }
    if (!gap) {
      row.cw = fit_position_on_time(tw, yw);
      row.cp = fit_position_on_time(tp, yp);
    }
    if (jj >= 3) {
      cws.push_back(row.cw.speed);
      cps.push_back(row.cp.speed);
    }
    out.rows.push_back(row);
  }
  out.cw = nan_mean_std(cws);
  out.cp = nan_mean_std(cps);
  out.cw_depths = out.cw.n;
  out.cp_depths = out.cp.n;
  // per column the mean over rows 1..nz - 3, then over the summary columns
  std::vector<double> dm_cols, vm_cols;
  for (std::size_t ii = a.first_column; ii <= a.last_column && ii <= ny; ++ii) {
    std::vector<double> dm, vm;
    for (std::size_t k = 3; k < nz; ++k) {
      dm.push_back(out.delta_m[k * ny + ii - 1]);
      vm.push_back(out.v_m[k * ny + ii - 1]);
    }
    dm_cols.push_back(nan_mean_std(dm).mean);
    vm_cols.push_back(nan_mean_std(vm).mean);
  }
  out.delta_m_mean = nan_mean_std(dm_cols);
  out.v_m_mean = nan_mean_std(vm_cols);
  // delta0: t = 0, columns 10..ny - 10, per row, then over every row
  std::vector<double> d0_rows, d0c_rows;
  for (std::size_t k = 0; k < nz; ++k) {
    std::vector<double> d0, d0c;
    for (std::size_t ii = a.delta0_margin_columns; ii + a.delta0_margin_columns <= ny; ++ii) {
      const std::size_t b = k * ny + ii - 1;
      if (!(r.value(0, q_count, b) > 0)) continue;
      d0.push_back(r.value(0, q_overlap, b));
      d0c.push_back(r.value(0, q_overlap_contact, b));
    }
    d0_rows.push_back(nan_mean_std(d0).mean);
    d0c_rows.push_back(nan_mean_std(d0c).mean);
  }
  out.delta0 = nan_mean_std(d0_rows);
  out.delta0_per_contact = nan_mean_std(d0c_rows);
  for (depth_row& row : out.rows) row.delta0 = d0_rows[row.k];

  // Delta z: the last samples of the tracked heights minus t = 0, over the summary columns
  out.dz_tracked = r.has_tracked_authors();
  std::vector<std::vector<double>> heights(r.columns());
  for (std::size_t c = 0; c < r.columns(); ++c)
    heights[c] = out.dz_tracked ? r.tracked_authors_height_series(c) : r.height_series(c);
  dilation& d = out.dz;
  d.dz.assign(r.columns(), std::nan(""));
  const std::size_t last = std::min(a.final_samples, ns);
  std::vector<double> region;
  double drift = 0;
  for (std::size_t c = 0; c < r.columns(); ++c) {
    const auto& h = heights[c];
    double s = 0;
    std::size_t n = 0;
    for (std::size_t k = ns - last; k < ns; ++k)
      if (std::isfinite(h[k])) {
        s += h[k];
        ++n;
      }
    if (!n || !std::isfinite(h[0])) continue;
    d.dz[c] = s / double(n) - h[0];
    const std::size_t ii = c + 1;
    if (ii < a.first_column || ii > a.last_column) continue;
    region.push_back(d.dz[c]);
    if (std::isfinite(h[ns - last])) drift += h.back() - h[ns - last];
  }
  const mean_sigma m = nan_mean_std(region);
  d.columns = m.n;
  d.mean = d.sigma = std::nan("");  // no summary column in a short channel
  if (m.n) {
    d.mean = m.mean;
    d.sigma = m.sigma;
    d.density_change = 100 * d.mean / params.fill_height;
    d.drift = drift / double(m.n);
    const double radius = params.material.radius > 0 ? params.material.radius : 1.25e-3;
    d.at_rest = std::fabs(d.drift) <= std::max(0.05 * std::fabs(d.mean), 0.02 * radius);
  }
  return out;
}

}  // namespace graindem::analyze
