#pragma once
// The seed paper's analysis of a shock run, applied to a sensor record:
//   per bin    arrival time (first maximum of the mean force >= 10x its value
//              at t = 0, or above 10x a baseline averaged over the first
//              samples: arrival_rule), delta_m and v_m (the largest mean overlap and mean
//              speed from the arrival on)
//   per depth  c_w and c_p from straight-line fits of arrival time against y
//              over their windows with 2-sigma outlier rejection; the mean
//              delta0 (t = 0), delta_m and v_m over the measurement region
//   averages   over the depth rows: mean and sigma of c_w, c_p (of the rows
//              whose fit is reliable: fit_rules; none from too few rows),
//              delta_m, v_m
//   surface    Delta z per column (mean over the last 0.2 s minus the initial
//              height of the same top N_h particles, or, in records without
//              them, of the top N_h re-selected at each sample; both are
//              given), its mean and sigma over the measurement region,
//              Delta rho = 100 Delta z / H
//   theory     the acoustic prediction (sqrt(3)/2) c0(delta0), Mach c_p/c0,
//              Nesterenko's soliton speed at v_m, the lofting depth z_loft
// Windows default to the paper's for a 2 m channel ([0, 15] cm for c_w,
// [30, 50] cm for c_p, 0.5 m margins) scaled by length / 2 m, at least eight
// (c_w) and six (c_p) bins wide.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <graindem/analyze/sensor_record.hpp>
#include <graindem/analyze/theory.hpp>
#include <graindem/analyze/wave_analysis.hpp>
#include <graindem/core/error.hpp>

namespace graindem::analyze {

struct bed_material {
  double youngs_modulus = 0, poisson_ratio = 0, radius = 0, density = 0;
  double restitution = 0.5, cohesion_energy_density = 0;
  double gravity = 1.625;
};

// How each measured quantity is defined, where graindem's first definitions
// and the paper's (its text, and its authors' MATLAB) differ. The defaults
// are the paper's where its text states one (the bin's particles, the
// per-particle mean, the maximum over time, the fit of position against
// time) and its authors' where the text is silent (|mean v|); docs/metre.md
// tabulates each choice's effect on the metre-scale runs.
struct measure_choices {
  // a bin holds the particles wholly inside it ("all particles that are
  // wholly within the grid bounds"), not every centre in it; used where the
  // record has those measures (grid_spec::inside_bins), and the result says
  // which was used (likewise overlap_per_particle)
  bool wholly_inside = true;
  // a bin's overlap is the mean over its particles of each one's mean
  // contact overlap, a particle without contact counting 0 ("average
  // particle overlap"), not the sum over the number of contacts
  bool overlap_per_particle = true;
  // v_m from the magnitude of the bin's mean velocity (the authors'), not
  // the bin's mean speed, which random motion inflates at weak waves
  bool speed_of_mean_velocity = true;
  // delta_m and v_m: the maximum over the whole series ("the maximum delta
  // over time in each virtual sensor"), not only from the arrival on
  bool whole_series = true;
  speed_fit_axis fit = speed_fit_axis::position_on_time;
};

// graindem's first definitions, each the other choice of measure_choices.
inline measure_choices centre_binned_measures() {
  return {.wholly_inside = false,
          .overlap_per_particle = false,
          .speed_of_mean_velocity = false,
          .whole_series = false,
          .fit = speed_fit_axis::time_on_position};
}

struct shock_analysis_params {
  measure_choices measures{};
  double length = 0;        // [m] channel length (y of the far wall)
  double fill_height = 0;   // [m] H
  bed_material material{};
  double packing_fraction = 0;  // phi0 as a fraction, for z_loft (0: 0.6)
  std::array<double, 2> cw_window{std::nan(""), std::nan("")};  // [m] NaN: scaled from the paper's
  std::array<double, 2> cp_window{std::nan(""), std::nan("")};
  double margin = std::nan("");  // [m] near each end wall; NaN: 0.25 x length
  double arrival_factor = 10;
  arrival_rule arrival = arrival_rule::initial_sample;
  std::size_t baseline_samples = 5;  // for arrival_rule::baseline
  // the series arrivals are picked on: the bin's mean |F| (graindem), or
  // |mean F_y|, the magnitude of the mean force along the channel (the
  // authors' MATLAB); a bed at rest has both near zero
  bool arrival_on_force_y = false;
  fit_rules fits{};
  double tail = 0.2;             // [s] at-rest average of the heights
  double min_fill = 0.5;         // rows used: mean count at t = 0 at least this x the fullest row's
  // Rows reaching below this height are left out of the depth means [m]:
  // the frozen floor sheet 0 <= z < 2R is a boundary, not bed (its particles
  // do not move; LIGGGHTS dumps their force as 0, in-situ sensors as felt),
  // and the authors' analysis drops the partial row at the floor. 0: keep all.
  double floor_sheet = 0;
  double c0 = 0;                 // [m/s] reference acoustic speed for Mach (0: the prediction)
  double lofting_angle = theory::pi / 180;
};

struct depth_row {
  std::size_t k = 0;          // grid row
  double z = 0, depth = 0;    // [m] centre height, depth below H
  double count = 0;           // mean particles per bin at t = 0
  std::size_t arrivals = 0;   // bins with an arrival
  speed_fit cw, cp;
  double delta0 = 0, delta_m = 0, v_m = 0;  // [m], [m], [m/s] means over the measurement region
};

struct shock_result {
  shock_analysis_params params;  // with the windows and margin resolved
  // what the record allowed of params.measures: the bins held the wholly-inside
  // particles (else every centre), overlaps were per particle (else per contact)
  bool wholly_inside = false, overlap_per_particle = false;
  std::string count_quantity, overlap_quantity;  // the record's quantities these choices read
  std::vector<double> arrival, delta_m, v_m;  // per bin (k * ny + j); NaN where none
  std::vector<depth_row> rows;                // the rows used, floor first
  mean_sigma cw, cp, delta_m_mean, v_m_mean, delta0;  // cw, cp: NaN unless fits.min_depths depths were reliable
  // delta0 as the mean overlap per contact (over the same bins' particles),
  // whatever `measures` say: the chain's sound speed c0(delta0) is that of
  // a loaded contact, and a particle without contact carries no sound, so
  // the prediction uses it
  mean_sigma delta0_per_contact;
  std::size_t cw_depths = 0, cp_depths = 0;            // depths with a reliable fit
  // Delta z from the same N_h particles per column, chosen at t = 0 (the
  // authors' rule, where the record has them), and from the top N_h
  // re-selected at every sample
  dilation dz, dz_reselected;
  bool dz_tracked = false;
  double c0_predicted = std::nan(""), mach = std::nan(""), soliton = std::nan(""), z_loft = std::nan("");
};

// The windows and margin for a channel of this length, unless given.
inline shock_analysis_params resolve(shock_analysis_params p, double bin) {
  if (!(p.length > 0) || !(p.fill_height > 0))
    throw configuration_error(graindem::message("shock analysis: length ", p.length, " m and fill height ",
                                                        p.fill_height, " m must be positive"));
  // at least 8 bins for c_w and 6 for c_p: fewer points cannot reject an
  // outlier at 2 sigma, and the front's speed-up next to the source weighs
  // too much in a short window
  // too much in a short window; in a very short channel c_w takes the first
  // half and c_p the rest
  const double s = p.length / 2.0;
  if (!std::isfinite(p.cw_window[0])) p.cw_window = {0.0, std::min(std::max(0.15 * s, 8 * bin), 0.5 * p.length)};
  if (!std::isfinite(p.cp_window[0])) {
    const double lo = std::max(0.30 * s, p.cw_window[1]);
    p.cp_window = {lo, std::min(lo + std::max(0.20 * s, 6 * bin), p.length)};
  }
  if (!std::isfinite(p.margin)) p.margin = 0.25 * p.length;
  for (const auto& w : {p.cw_window, p.cp_window})
    if (!(w[1] > w[0]) || w[0] < 0 || w[1] > p.length + 1e-12)
      throw configuration_error(graindem::message("shock analysis: window [", w[0], ", ", w[1],
                                                          "] m must be increasing and inside the channel of length ",
                                                          p.length, " m"));
  if (!(p.margin >= 0) || 2 * p.margin >= p.length)
    throw configuration_error(graindem::message("shock analysis: margin ", p.margin,
                                                        " m leaves no measurement region in a channel of ", p.length,
                                                        " m"));
  return p;
}

inline shock_result analyze_shock(const sensor_record& r, shock_analysis_params params) {
  if (r.samples() < 3)
    throw configuration_error(graindem::message("shock analysis: the record has ", r.samples(),
                                                        " samples; at least 3 are needed"));
  shock_result out;
  out.params = params = resolve(params, r.layout().grid.bin);
  const std::size_t ny = r.ny(), nz = r.nz(), nb = r.bins();
  const measure_choices& mc = params.measures;
  // the record's quantity under the chosen bins (records without the
  // authors' measures have only the centre-binned, per-contact ones)
  out.wholly_inside = mc.wholly_inside && r.has_quantity("count_in");
  const std::string in = out.wholly_inside ? "_in" : "";
  out.overlap_per_particle = mc.overlap_per_particle && r.has_quantity("overlap_pp");
  out.count_quantity = "count" + in;
  out.overlap_quantity = (out.overlap_per_particle ? "overlap_pp" : "overlap") + in;
  const std::size_t q_count = r.quantity(out.count_quantity), q_force = r.quantity("force" + in),
                    q_overlap = r.quantity(out.overlap_quantity),
                    q_speed = r.quantity("speed" + in), q_force_y = r.quantity("force_y" + in),
                    q_vx = r.quantity("vx" + in), q_vy = r.quantity("vy" + in), q_vz = r.quantity("vz" + in),
                    q_overlap_contact = r.quantity("overlap" + in);
  auto velocity_series = [&](std::size_t b) {
    if (!mc.speed_of_mean_velocity) return r.series(q_speed, b);
    std::vector<double> v(r.samples());
    for (std::size_t k = 0; k < v.size(); ++k)
      v[k] = std::hypot(r.value(k, q_vx, b), r.value(k, q_vy, b), r.value(k, q_vz, b));
    return v;
  };
  const std::vector<double>& t = r.times();
  out.arrival.assign(nb, std::nan(""));
  out.delta_m.assign(nb, std::nan(""));
  out.v_m.assign(nb, std::nan(""));
  for (std::size_t b = 0; b < nb; ++b) {
    if (!(r.value(0, q_count, b) > 0)) continue;
    std::vector<double> signal = r.series(params.arrival_on_force_y ? q_force_y : q_force, b);
    if (params.arrival_on_force_y)
      for (double& v : signal) v = std::fabs(v);
    const double a = arrival_time(t, signal,
                                  {.rule = params.arrival, .factor = params.arrival_factor,
                                   .baseline_samples = params.baseline_samples});
    out.arrival[b] = a;
    if (!std::isfinite(a)) continue;
    const double from = mc.whole_series ? -1e300 : a;
    out.delta_m[b] = peak(t, r.series(q_overlap, b), from);
    out.v_m[b] = peak(t, velocity_series(b), from);
  }
  // rows: full enough at t = 0
  std::vector<double> row_count(nz, 0.0);
  for (std::size_t k = 0; k < nz; ++k) {
    for (std::size_t j = 0; j < ny; ++j) row_count[k] += r.value(0, q_count, k * ny + j);
    row_count[k] /= double(ny);
  }
  const double fullest = *std::max_element(row_count.begin(), row_count.end());
  auto in_region = [&](double y) { return y >= params.margin && y <= params.length - params.margin; };
  std::vector<double> cws, cps, dms, vms, d0s, d0cs;
  for (std::size_t k = 0; k < nz; ++k) {
    if (!(row_count[k] >= params.min_fill * fullest) || !(fullest > 0)) continue;
    if (r.z_center(k) - 0.5 * r.layout().grid.bin < params.floor_sheet - 1e-12) continue;
    depth_row row;
    row.k = k;
    row.z = r.z_center(k);
    row.depth = params.fill_height - row.z;
    row.count = row_count[k];
    std::vector<double> y(ny), ta(ny), d0, d0c, dm, vm;
    for (std::size_t j = 0; j < ny; ++j) {
      const std::size_t b = k * ny + j;
      y[j] = r.y_center(j);
      ta[j] = out.arrival[b];
      row.arrivals += std::isfinite(ta[j]);
      if (!in_region(y[j]) || !(r.value(0, q_count, b) > 0)) continue;
      d0.push_back(r.value(0, q_overlap, b));
      d0c.push_back(r.value(0, q_overlap_contact, b));
      dm.push_back(out.delta_m[b]);
      vm.push_back(out.v_m[b]);
    }
    row.cw = wave_speed(y, ta, params.cw_window[0], params.cw_window[1], mc.fit);
    row.cp = wave_speed(y, ta, params.cp_window[0], params.cp_window[1], mc.fit);
    row.cw.reliable = reliable(row.cw, params.fits);
    row.cp.reliable = reliable(row.cp, params.fits);
    row.delta0 = mean_and_sigma(d0).mean;
    row.delta_m = mean_and_sigma(dm).mean;
    row.v_m = mean_and_sigma(vm).mean;
    if (row.cw.reliable) cws.push_back(row.cw.speed);
    if (row.cp.reliable) cps.push_back(row.cp.speed);
    dms.push_back(row.delta_m);
    vms.push_back(row.v_m);
    d0s.push_back(row.delta0);
    d0cs.push_back(mean_and_sigma(d0c).mean);
    out.rows.push_back(row);
  }
  // only reliable depth fits enter the means, and too few of them give none
  out.cw = mean_and_sigma(cws);
  out.cp = mean_and_sigma(cps);
  out.cw_depths = out.cw.n;
  out.cp_depths = out.cp.n;
  for (mean_sigma* m : {&out.cw, &out.cp})
    if (m->n < params.fits.min_depths) m->mean = m->sigma = std::nan("");
  out.delta_m_mean = mean_and_sigma(dms);
  out.v_m_mean = mean_and_sigma(vms);
  out.delta0 = mean_and_sigma(d0s);
  out.delta0_per_contact = mean_and_sigma(d0cs);

  std::vector<std::vector<double>> heights(r.columns()), tracked(r.columns());
  std::vector<double> yc(r.columns());
  for (std::size_t c = 0; c < r.columns(); ++c) {
    heights[c] = r.height_series(c);
    if (r.has_tracked()) tracked[c] = r.tracked_height_series(c);
    yc[c] = r.column_center(c);
  }
  auto dilation_of = [&](const std::vector<std::vector<double>>& h) {
    return surface_dilation(t, h, yc, params.length, params.margin, params.fill_height,
                            std::min(params.tail, t.back() - t.front()),
                            params.material.radius > 0 ? params.material.radius : 1.25e-3);
  };
  out.dz_reselected = dilation_of(heights);
  out.dz_tracked = r.has_tracked();
  out.dz = out.dz_tracked ? dilation_of(tracked) : out.dz_reselected;

  const bed_material& m = params.material;
  if (m.youngs_modulus > 0 && m.radius > 0 && m.density > 0 && std::isfinite(out.delta0.mean)) {
    const double mass = 4.0 / 3.0 * theory::pi * m.radius * m.radius * m.radius * m.density;
    out.c0_predicted = acoustic_speed(m.youngs_modulus, m.poisson_ratio, m.radius, mass, out.delta0_per_contact.mean);
    const double c0 = params.c0 > 0 ? params.c0 : out.c0_predicted;
    out.mach = out.cp.mean / c0;
    if (out.v_m_mean.mean > 0)
      out.soliton = theory::soliton_speed(m.youngs_modulus, m.poisson_ratio, m.density, out.v_m_mean.mean);
    if (std::isfinite(out.delta_m_mean.mean))
      out.z_loft = theory::lofting_depth({.youngs_modulus = m.youngs_modulus,
                                          .poisson_ratio = m.poisson_ratio,
                                          .radius = m.radius,
                                          .density = m.density,
                                          .restitution = m.restitution,
                                          .cohesion_energy_density = m.cohesion_energy_density,
                                          .packing_fraction = params.packing_fraction > 0 ? params.packing_fraction : 0.6,
                                          .delta_m = out.delta_m_mean.mean,
                                          .delta0 = out.delta0.mean,
                                          .normal_speed = 0.1,
                                          .gravity = m.gravity,
                                          .angle = params.lofting_angle});
  }
  return out;
}

}  // namespace graindem::analyze
