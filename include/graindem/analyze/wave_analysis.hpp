#pragma once
// The seed paper's wave analysis on sensor time series:
//   arrival_time      first local maximum of a bin's mean force that is at
//                     least `factor` (10) times the bin's initial value
//   wave_speed        c from a straight-line fit of arrival time against
//                     position over a window ([0, 15] cm for c_w, [30, 50] cm
//                     for c_p in a 2 m channel) with 2-sigma outlier rejection
//   peak              the largest value of a series after the arrival (delta_m, v_m)
//   surface_dilation  Delta z per column: the mean over the last `tail`
//                     seconds minus the initial height; mean and sigma over
//                     the measurement region; Delta rho = 100 Delta z / H
//   acoustic_speed    (sqrt(3)/2) c0 from Nesterenko's chain formula at the
//                     measured delta0, the paper's 3D prediction
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <graindem/analyze/linear_fit.hpp>
#include <graindem/analyze/theory.hpp>
#include <graindem/core/error.hpp>

namespace graindem::analyze {

inline constexpr double no_arrival = std::numeric_limits<double>::quiet_NaN();

// How a bin's arrival is picked from its force series F(t):
//   initial_sample  the first local maximum with F >= factor F(0) (the
//                   paper's text: "ten times the value at t = 0")
//   baseline        the first local maximum with (F - F0) / F0 > factor,
//                   F0 the mean of the first `baseline_samples` samples (the
//                   authors' MATLAB, which averages the first 1 to 25): one
//                   quiet or noisy sample at t = 0 does not decide the pick
//   front           the time F first reaches factor F(0), interpolated
//                   linearly between the sample below and the one at or
//                   above the level: the wave's leading edge rather than its
//                   first peak. On a weak wave the first local maximum at or
//                   above the level can trail the front by several
//                   milliseconds (docs/metre.md), so c_p from the maxima lags
//                   the speed the front runs at.
// Each gives NaN when no sample qualifies (the authors' code then takes
// the last peak; a bin the wave did not reach has no arrival here).
enum class arrival_rule { initial_sample, baseline, front };

struct arrival_params {
  arrival_rule rule = arrival_rule::initial_sample;
  double factor = 10;
  std::size_t baseline_samples = 5;
};

// The level a series is compared with under the rule; NaN when it has none.
inline double arrival_baseline(const std::vector<double>& series, const arrival_params& a) {
  if (series.empty()) return std::nan("");
  if (a.rule != arrival_rule::baseline) return series[0];
  const std::size_t n = std::min(std::max<std::size_t>(1, a.baseline_samples), series.size());
  double sum = 0;
  for (std::size_t k = 0; k < n; ++k) sum += series[k];
  return sum / double(n);
}

inline double arrival_time(const std::vector<double>& times, const std::vector<double>& series,
                           const arrival_params& a) {
  if (times.size() != series.size())
    throw configuration_error(graindem::message("arrival_time: ", times.size(), " times for ", series.size(),
                                                        " values"));
  if (!(a.factor > 0))
    throw configuration_error(graindem::message("arrival_time: factor ", a.factor, " must be positive"));
  const double f0 = arrival_baseline(series, a);
  if (series.size() < 3 || !(f0 > 0)) return no_arrival;
  const double level = a.rule == arrival_rule::baseline ? (1 + a.factor) * f0 : a.factor * f0;
  if (a.rule == arrival_rule::front) {
    for (std::size_t k = 1; k < series.size(); ++k)
      if (series[k] >= level) {
        const double below = series[k - 1];
        if (below >= level) return times[k - 1];  // only the t = 0 sample, for a factor <= 1
        // a sample that is not finite gives no slope to interpolate on
        if (!std::isfinite(below)) return times[k];
        return times[k - 1] + (times[k] - times[k - 1]) * (level - below) / (series[k] - below);
      }
    return no_arrival;
  }
  for (std::size_t k = 1; k + 1 < series.size(); ++k)
    if (series[k] >= level && series[k] >= series[k - 1] && series[k] >= series[k + 1] &&
        (a.rule == arrival_rule::initial_sample || series[k] > level))
      return times[k];
  return no_arrival;
}

// Time of the first local maximum of `series` that reaches factor x its first
// value; NaN if none (the wave never got there, or the bin was empty).
inline double arrival_time(const std::vector<double>& times, const std::vector<double>& series, double factor = 10) {
  return arrival_time(times, series, arrival_params{.rule = arrival_rule::initial_sample, .factor = factor});
}

struct speed_fit {
  double speed = std::numeric_limits<double>::quiet_NaN();  // [m/s]
  double speed_error = std::numeric_limits<double>::quiet_NaN();
  std::size_t points = 0, rejected = 0;
  // enough points kept and a small enough error to count as a speed (see fit_rules)
  bool reliable = false;
};

// When a fit counts as a measured speed, and a depth average as a result: a
// line through three points rejects nothing, and "89.966 +- 124.112 m/s over
// 4 depths" is not a speed.
struct fit_rules {
  std::size_t min_points = 5;     // kept after the outlier rejection
  double max_relative_error = 0.25;
  std::size_t min_depths = 3;     // reliable depth fits for a mean
};
inline bool reliable(const speed_fit& f, const fit_rules& r) {
  return std::isfinite(f.speed) && f.points >= r.min_points && f.speed_error <= r.max_relative_error * f.speed;
}

// Which variable a speed fit takes as dependent: the arrival time against
// position (t = y / c + t0, c = 1 / slope: the positions are exact and the
// times carry the picking's scatter), or position against time
// (y = c t + y0, the paper's figure and its authors' MATLAB). They agree on
// clean data; with scattered arrivals the second is pulled towards lower
// speeds (the error is in the regressor) and its outlier cut acts on y.
enum class speed_fit_axis { time_on_position, position_on_time };

// Speed from arrival times t(y) for y in [y_lo, y_hi], one line fit, points
// more than 2 sigma off rejected, then refitted.
inline speed_fit wave_speed(const std::vector<double>& y, const std::vector<double>& t, double y_lo, double y_hi,
                            speed_fit_axis axis = speed_fit_axis::time_on_position) {
  if (y.size() != t.size())
    throw configuration_error(graindem::message("wave_speed: ", y.size(), " positions for ", t.size(), " times"));
  std::vector<double> ys, ts;
  for (std::size_t i = 0; i < y.size(); ++i)
    if (y[i] >= y_lo && y[i] <= y_hi && std::isfinite(t[i])) {
      ys.push_back(y[i]);
      ts.push_back(t[i]);
    }
  speed_fit s;
  if (ys.size() < 3) return s;
  const bool on_time = axis == speed_fit_axis::position_on_time;
  const line_fit f = on_time ? fit_line_rejecting_outliers(ts, ys, 2.0) : fit_line_rejecting_outliers(ys, ts, 2.0);
  s.points = f.points;
  s.rejected = ys.size() - f.points;
  if (!(f.slope > 0)) return s;
  s.speed = on_time ? f.slope : 1 / f.slope;
  s.speed_error = on_time ? f.slope_error : f.slope_error / (f.slope * f.slope);
  return s;
}

// Largest value of the series at or after time t0.
inline double peak(const std::vector<double>& times, const std::vector<double>& series, double t0 = -1e300) {
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < series.size() && k < times.size(); ++k)
    if (times[k] >= t0 && std::isfinite(series[k])) m = std::max(m, series[k]);
  return std::isfinite(m) ? m : std::numeric_limits<double>::quiet_NaN();
}

struct mean_sigma {
  double mean = std::nan(""), sigma = std::nan("");
  std::size_t n = 0;
};

inline mean_sigma mean_and_sigma(const std::vector<double>& v) {
  mean_sigma m;
  double s = 0, s2 = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      s2 += x * x;
      ++m.n;
    }
  if (!m.n) return m;
  m.mean = s / double(m.n);
  m.sigma = std::sqrt(std::max(0.0, s2 / double(m.n) - m.mean * m.mean));
  return m;
}

struct dilation {
  std::vector<double> dz;        // [m] per column, NaN where undefined
  double mean = 0, sigma = 0;    // [m] over the measurement region
  double density_change = 0;     // [%] 100 mean / H
  std::size_t columns = 0;
  // How far the surface still moved over the tail (mean over the region of
  // the last height minus the height at the tail's start) [m]; the bed is at
  // rest when that is within 5 % of |mean| or 0.02 particle radii, whichever
  // is larger (lofted particles still in flight are not).
  double drift = 0;
  bool at_rest = true;
};

// heights[c][k]: column c at times[k]; columns centred at y[c]; the region
// excludes `margin` from each end of [0, length].
inline dilation surface_dilation(const std::vector<double>& times, const std::vector<std::vector<double>>& heights,
                                 const std::vector<double>& y, double length, double margin, double fill_height,
                                 double tail = 0.2, double radius = 1.25e-3) {
  if (heights.size() != y.size())
    throw configuration_error(graindem::message("surface_dilation: ", heights.size(), " columns for ", y.size(),
                                                        " positions"));
  if (times.empty()) throw configuration_error(graindem::message("surface_dilation: no samples"));
  dilation d;
  d.dz.assign(heights.size(), std::numeric_limits<double>::quiet_NaN());
  const double t_end = times.back();
  std::vector<double> region;
  double drift = 0;
  for (std::size_t c = 0; c < heights.size(); ++c) {
    const auto& h = heights[c];
    if (h.size() != times.size() || !std::isfinite(h[0])) continue;
    double sum = 0, first = std::nan("");
    std::size_t n = 0;
    for (std::size_t k = 0; k < h.size(); ++k)
      if (times[k] >= t_end - tail - 1e-12 && std::isfinite(h[k])) {
        if (!n) first = h[k];
        sum += h[k];
        ++n;
      }
    if (!n) continue;
    d.dz[c] = sum / double(n) - h[0];
    if (y[c] < margin || y[c] > length - margin) continue;
    region.push_back(d.dz[c]);
    if (std::isfinite(h.back())) drift += h.back() - first;
  }
  const mean_sigma m = mean_and_sigma(region);
  d.columns = m.n;
  if (d.columns) {
    d.mean = m.mean;
    d.sigma = m.sigma;
    d.density_change = fill_height > 0 ? 100 * d.mean / fill_height : 0;
    d.drift = drift / double(d.columns);
    d.at_rest = std::fabs(d.drift) <= std::max(0.05 * std::fabs(d.mean), 0.02 * radius);
  }
  return d;
}

// The paper's acoustic prediction for the 3D bed: (sqrt(3)/2) c0(delta0).
inline double acoustic_speed(double E, double nu, double R, double m, double delta0) {
  return std::sqrt(3.0) / 2 * theory::chain_sound_speed(E, nu, R, m, delta0);
}

}  // namespace graindem::analyze
