#pragma once
// The seed paper's 1D validation: a wave started by a normal impact on a line
// of spheres, its arrival at each particle of the line, and the wave speed
// fitted from the arrivals.
//
// Two layouts:
//  - square_grid: the paper's case (after Abd-Elhady et al. 2010): a square
//    grid of `width` x `length` spheres standing on a floor under gravity, in
//    static equilibrium; an incident sphere strikes the top of the middle column
//    at v_im and the wave runs down that column.
//  - straight: a horizontal chain of `length` spheres, optionally held together
//    by a static force F0 at both ends; the incident sphere strikes one end.
//
// The arrival time at a particle is the time of the peak of its net force
// along the propagation direction (refined between steps by a parabola); the
// wave speed is the slope of a straight line fitted to distance against
// arrival time, with the paper's 2-sigma outlier rejection.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <graindem/analyze/linear_fit.hpp>
#include <graindem/analyze/theory.hpp>
#include <graindem/boundary/gravity.hpp>
#include <graindem/boundary/group_force.hpp>
#include <graindem/boundary/plane_wall.hpp>
#include <graindem/contact/contact_law.hpp>
#include <graindem/integrate/velocity_verlet.hpp>
#include <graindem/system.hpp>

namespace graindem::validation {

struct chain_material {
  std::string name;
  double youngs_modulus = 0;  // [Pa]
  double poisson_ratio = 0;
  double friction = 0;
  double radius = 0;          // [m]
  double density = 0;         // [kg/m^3]
  double dt = 0;              // [s], the paper's time step for this material
  double restitution = 1.0;   // not given in the paper: elastic by default

  double mass() const { return sphere_mass(radius, density); }
};

// One row of the paper's table of 1D properties, with its measured values.
struct chain_reference {
  chain_material material;
  double material_sound_speed = 0;  // c_m [m/s] as printed
  double sound_speed = 0;           // c_0 [m/s] measured by the paper
  double sound_speed_sigma = 0;
};

// Reads the seed paper's 1D property table (data/paper/chain1d_properties.csv).
inline std::vector<chain_reference> read_chain_references(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io_error(graindem::message("cannot open chain property table '", path, "'"));
  std::vector<chain_reference> out;
  std::string line;
  bool header = true;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (cells.size() != 10)
      throw io_error(graindem::message(path, ":", number, ": expected 10 columns, found ", cells.size()));
    auto num = [&](std::size_t k) {
      try {
        return std::stod(cells[k]);
      } catch (const std::exception&) {
        throw io_error(graindem::message(path, ":", number, ": '", cells[k], "' is not a number"));
      }
    };
    chain_reference r;
    r.material = {cells[0], num(1), num(3), num(4), num(5) * 1e-3, num(6), num(2)};
    r.material_sound_speed = num(7);
    r.sound_speed = num(8);
    r.sound_speed_sigma = num(9);
    out.push_back(r);
  }
  return out;
}

enum class chain_layout { square_grid, straight };

// What marks the wave's arrival at a particle:
//  net_force  the peak of its net force along the line (LIGGGHTS' per-atom f),
//             the paper's measure;
//  overlap    the peak of its overlap with the next particle of the line, which
//             follows the compression itself and suits long, smooth pulses.
enum class arrival_measure { net_force, overlap };

// How the wave is started (straight chains):
//  incident_particle  an equal sphere strikes the first one at v_im;
//  smooth_push        the first sphere is driven forward and back by
//                     A (1 - cos(2 pi t / T)) / 2 over one period T: a long,
//                     smooth, small compression pulse, for sound speeds free of
//                     the dispersion a sharp impact suffers.
enum class excitation { incident_particle, smooth_push };

struct impact_case {
  chain_material material;
  chain_layout layout = chain_layout::square_grid;
  int length = 5;                // particles along the impacted line
  int width = 5;                 // columns of the grid (square_grid)
  double impact_speed = 1.0;     // v_im [m/s]
  double precompression = 0.0;   // straight: static force F0 at both ends [N]
  double gravity = 9.81;         // square_grid: along the column, the grid on a floor [m/s^2]
  double dt = 0.0;               // 0: the material's time step
  int skip = 0;                  // first line particles left out of the fit (where the wave forms)
  int tail = 0;                  // last line particles left out (where the end reflects it)
  arrival_measure measure = arrival_measure::net_force;
  excitation start = excitation::incident_particle;
  double push_spacings = 30;    // smooth_push: T in units of the time sound needs per spacing, 2R / c0
  double push_amplitude = 1e-3; // smooth_push: A in units of the static overlap delta0(F0)
};

struct impact_result {
  std::vector<double> distance;       // of each line particle from the struck one [m]
  std::vector<double> arrival;        // time of its force peak [s]
  std::vector<double> peak_force;     // peak height of the arrival signal: net force [N] or overlap [m]
  std::vector<double> peak_velocity;  // [m/s] along the propagation direction
  std::vector<double> static_overlap; // overlap with the next line particle before impact [m]
  analyze::line_fit fit;              // distance against arrival: slope = wave speed
  double wave_speed = 0;              // c_w [m/s]
  double particle_velocity = 0;       // mean peak particle velocity over the fitted particles (v_m)
  double pulse_width = 0;             // in diameters: c_w times how long the middle fitted particle
                                      // moves faster than 1e-3 of its peak velocity, over 2R
  long steps = 0;
  bool complete = false;              // every line particle had its peak
};

namespace detail {

using chain_law = contact_law<hertz, tangential_history<coulomb::total_force>>;

inline material_table chain_materials(const chain_material& m) {
  return material_table({{.youngs_modulus = m.youngs_modulus, .poisson_ratio = m.poisson_ratio}},
                        {.restitution = m.restitution, .friction = m.friction});
}

// Overlap of a sphere pressed onto a flat wall of the same material by F.
inline double wall_overlap(const chain_material& m, double F) {
  const double yeff = m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  return std::pow(3 * F / (4 * yeff * std::sqrt(m.radius)), 2.0 / 3.0);
}

// Tracks, for each line particle, the first peak of its signal (net force
// along the line, or overlap with the next particle) above its value before
// the impact, and the peak of its velocity; keeps the velocity history of one
// watched particle. A peak is a sample that is the largest of the window of
// 2h+1 samples around it; its time is the vertex of a least-squares parabola
// through that window, which stays accurate for peaks thousands of steps wide.
// It counts once the signal has fallen back below half of it and is at least
// 1e-3 of the largest peak seen so far; later maxima (reflections) are ignored.
class peak_tracker {
 public:
  peak_tracker(std::vector<std::size_t> line, vec3d direction, std::size_t last, std::size_t watched,
               arrival_measure measure)
      : line_(std::move(line)), d_(direction), measure_(measure), last_(last), watched_(watched),
        base_(line_.size(), 0), best_(line_.size(), 0), at_(line_.size(), 0), vpeak_(line_.size(), 0),
        found_(line_.size(), false), window_(line_.size() * width, 0.0) {}

  template <class Sim>
  void sample(const Sim& sim) {
    const particles& p = sim.state();
    const double t = sim.time(), dt = sim.dt();
    for (std::size_t k = 0; k < line_.size(); ++k) {
      const std::size_t i = line_[k];
      double f = 0;
      if (measure_ == arrival_measure::net_force) f = dot(p.force(i), d_);
      else if (k + 1 < line_.size())
        f = p.radius(i) + p.radius(line_[k + 1]) - norm(p.position(line_[k + 1]) - p.position(i));
      if (samples_ == 0) base_[k] = f;
      f -= base_[k];
      double* w = window_.data() + k * width;  // ring buffer of the last `width` samples
      w[std::size_t(samples_) % width] = f;
      if (!found_[k] && samples_ + 1 >= long(width)) {
        // the sample at the centre of the window, h steps ago
        const std::size_t centre = std::size_t(samples_ - long(half)) % width;
        const double y0 = w[centre];
        if (y0 > best_[k] && std::all_of(w, w + width, [&](double y) { return y <= y0; })) {
          best_[k] = y0;
          at_[k] = t - double(half) * dt + vertex_offset(w, std::size_t(samples_)) * dt;
        }
        if (best_[k] > 1e-3 * largest_ && best_[k] > 0 && f < 0.5 * best_[k]) {
          found_[k] = true;
          largest_ = std::max(largest_, best_[k]);
        }
      }
      const double v = dot(p.velocity(i), d_);
      vpeak_[k] = std::max(vpeak_[k], v);
      if (k == watched_) history_.push_back({t, v});
    }
    ++samples_;
  }

  // The last particle of interest has had its peak.
  bool done() const { return found_[last_]; }

  static constexpr std::size_t half = 25, width = 2 * half + 1;

  // Offset, in steps from the window centre, of the vertex of the
  // least-squares parabola through the window ending at sample `newest`.
  static double vertex_offset(const double* w, std::size_t newest) {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, y0 = 0, y1 = 0, y2 = 0;
    for (std::size_t j = 0; j < width; ++j) {
      const double u = double(j) - double(half);  // position relative to the centre
      const double y = w[(newest + 1 + j) % width];
      s0 += 1; s1 += u; s2 += u * u; s3 += u * u * u; s4 += u * u * u * u;
      y0 += y; y1 += u * y; y2 += u * u * y;
    }
    Eigen::Matrix3d a;
    a << s4, s3, s2, s3, s2, s1, s2, s1, s0;
    const Eigen::Vector3d c = a.colPivHouseholderQr().solve(Eigen::Vector3d(y2, y1, y0));
    if (!(c(0) < 0)) return 0.0;  // not concave: keep the sampled maximum
    return std::clamp(-c(1) / (2 * c(0)), -double(half), double(half));
  }

  // How long the watched particle moved faster than `level` times its peak
  // velocity, with crossings interpolated linearly.
  double duration_above(double level) const {
    const double cut = level * vpeak_[watched_];
    double begin = -1, end = -1;
    for (std::size_t s = 1; s < history_.size(); ++s) {
      const auto [t0, v0] = history_[s - 1];
      const auto [t1, v1] = history_[s];
      if (begin < 0 && v0 <= cut && v1 > cut) begin = t0 + (cut - v0) / (v1 - v0) * (t1 - t0);
      if (begin >= 0 && v0 > cut && v1 <= cut) {
        end = t0 + (v0 - cut) / (v0 - v1) * (t1 - t0);
        break;
      }
    }
    return begin >= 0 && end > begin ? end - begin : 0.0;
  }

  const std::vector<double>& arrival() const { return at_; }
  // Peak heights above the value before the impact.
  const std::vector<double>& peak() const { return best_; }
  const std::vector<double>& peak_velocity() const { return vpeak_; }
  bool all_found() const { return std::all_of(found_.begin(), found_.begin() + long(last_) + 1, [](bool f) { return f; }); }

 private:
  std::vector<std::size_t> line_;
  vec3d d_;
  arrival_measure measure_;
  std::size_t last_, watched_;
  std::vector<double> base_, best_, at_, vpeak_;
  std::vector<bool> found_;
  std::vector<double> window_;
  std::vector<std::pair<double, double>> history_;
  double largest_ = 0;
  long samples_ = 0;
};

}  // namespace detail

// A generous bound on how long the wave takes to cross the line: the slower
// of the sonic-vacuum soliton speed at a tenth of v_im and the sound speed of
// the least compressed contact, with a factor four to spare.
inline double crossing_time_bound(const impact_case& c, double smallest_overlap) {
  const chain_material& m = c.material;
  const double line = 2 * m.radius * c.length;
  double speed = theory::soliton_speed(m.youngs_modulus, m.poisson_ratio, m.density, 0.1 * c.impact_speed);
  if (smallest_overlap > 0)
    speed = std::max(speed, theory::chain_sound_speed(m.youngs_modulus, m.poisson_ratio, m.radius, m.mass(),
                                                      smallest_overlap));
  const double yeff = m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  const double contact = theory::hertz_contact_time(m.mass() / 2, m.radius / 2, yeff, c.impact_speed);
  return 4 * (line / speed + contact);
}

namespace detail {

// Runs the prepared simulation until the wave has passed the last line
// particle (or the time bound), then fits the arrivals.
template <class Sim>
impact_result measure(Sim& sim, const impact_case& c, const std::vector<std::size_t>& line,
                      const vec3d& direction, std::vector<double> overlaps, double t_max) {
  impact_result r;
  const particles& p0 = sim.state();
  for (std::size_t k = 0; k < line.size(); ++k)
    r.distance.push_back(dot(p0.position(line[k]) - p0.position(line.front()), direction));
  r.static_overlap = std::move(overlaps);
  // With the overlap measure the last particle has no next one: it is not fitted.
  const std::size_t last = line.size() - 1 - std::size_t(c.tail) - (c.measure == arrival_measure::overlap ? 1 : 0);
  const std::size_t watched = (std::size_t(c.skip) + last) / 2;
  peak_tracker tracker(line, direction, last, watched, c.measure);
  if (c.measure == arrival_measure::overlap)  // the arrival is at the contact, half a spacing further on
    for (std::size_t k = 0; k + 1 < r.distance.size(); ++k) r.distance[k] = 0.5 * (r.distance[k] + r.distance[k + 1]);
  const long max_steps = long(std::ceil(t_max / sim.dt()));
  sim.run(0);
  for (r.steps = 0; r.steps < max_steps && !tracker.done(); ++r.steps) {
    sim.run(1);
    tracker.sample(sim);
  }
  r.complete = tracker.all_found();
  r.arrival = tracker.arrival();
  r.peak_force = tracker.peak();
  r.peak_velocity = tracker.peak_velocity();
  if (!r.complete) return r;

  const std::vector<double> t(r.arrival.begin() + c.skip, r.arrival.begin() + long(last) + 1);
  const std::vector<double> x(r.distance.begin() + c.skip, r.distance.begin() + long(last) + 1);
  r.fit = analyze::fit_line_rejecting_outliers(t, x);
  r.wave_speed = r.fit.slope;
  double vsum = 0;
  std::size_t vn = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (r.fit.used[k]) {
      vsum += r.peak_velocity[k + std::size_t(c.skip)];
      ++vn;
    }
  r.particle_velocity = vn ? vsum / double(vn) : 0.0;
  r.pulse_width = r.wave_speed * tracker.duration_above(1e-3) / (2 * c.material.radius);
  return r;
}

}  // namespace detail

inline impact_result run_impact(const impact_case& c) {
  const chain_material& m = c.material;
  auto refuse = [](auto... what) { throw configuration_error(graindem::message("impact_case: ", what...)); };
  if (c.length < 3) refuse("length ", c.length, " must be at least 3");
  if (!(c.impact_speed > 0)) refuse("impact speed ", c.impact_speed, " m/s must be positive");
  if (c.precompression < 0) refuse("precompression ", c.precompression, " N must not be negative");
  if (c.skip < 0 || c.tail < 0 || c.skip + c.tail > c.length - 3)
    refuse("skip ", c.skip, " and tail ", c.tail, " must leave at least two of ", c.length, " particles to fit");
  const double R = m.radius, mass = m.mass();
  using law = detail::chain_law;
  simulation_options o{.dt = c.dt > 0 ? c.dt : m.dt, .skin = 0.05 * R};
  o.guard.expected_speed = c.impact_speed;
  const material_table materials = detail::chain_materials(m);

  particles p;
  std::vector<std::size_t> line;
  std::vector<double> overlaps;  // between consecutive line particles, from the struck one on

  if (c.layout == chain_layout::square_grid) {
    if (c.width < 1 || c.width % 2 == 0) refuse("grid width ", c.width, " must be odd and positive");
    if (c.gravity < 0) refuse("gravity ", c.gravity, " m/s^2 must not be negative");
    // Every column in static equilibrium on the floor: the contact below row k
    // (counted from the floor) carries the weight of the length - k spheres above it.
    const double w = mass * c.gravity;
    std::vector<double> z(std::size_t(c.length));
    z[0] = R - detail::wall_overlap(m, c.length * w);
    for (int k = 1; k < c.length; ++k) {
      const double d = theory::static_overlap(m.youngs_modulus, m.poisson_ratio, R, (c.length - k) * w);
      z[std::size_t(k)] = z[std::size_t(k) - 1] + 2 * R - d;
      overlaps.insert(overlaps.begin(), d);
    }
    const int middle = c.width / 2;
    for (int col = 0; col < c.width; ++col)
      for (int k = c.length - 1; k >= 0; --k) {
        const std::size_t i = p.add({.radius = R, .mass = mass, .position = {2 * R * col, 0, z[std::size_t(k)]}});
        if (col == middle) line.push_back(i);
      }
    p.add({.radius = R, .mass = mass, .position = {2 * R * middle, 0, z.back() + 2 * R},
           .velocity = {0, 0, -c.impact_speed}});
    const vec3d down{0, 0, -1};
    const double smallest = c.gravity > 0 ? overlaps.front() : 0.0;
    auto sim = make_simulation(std::move(p), domain{}, materials, law{}, velocity_verlet{}, o,
                               gravity{down * c.gravity}, plane_wall<law>({.normal = axis::z, .position = 0.0}));
    return detail::measure(sim, c, line, down, overlaps, crossing_time_bound(c, smallest));
  }

  const double d0 = c.precompression > 0 ? theory::static_overlap(m.youngs_modulus, m.poisson_ratio, R, c.precompression)
                                         : 0.0;
  const std::uint32_t first = p.define_group("first"), last = p.define_group("last");
  for (int k = 0; k < c.length; ++k) {
    line.push_back(p.add({.radius = R, .mass = mass, .position = {(2 * R - d0) * k, 0, 0}}));
    if (k + 1 < c.length) overlaps.push_back(d0);
  }
  p.groups()[line.front()] |= first;
  p.groups()[line.back()] |= last;
  const vec3d along{1, 0, 0};
  const bool push = c.start == excitation::smooth_push;
  if (push && !(c.precompression > 0)) refuse("a smooth push needs a precompressed chain (precompression > 0)");
  if (!push) p.add({.radius = R, .mass = mass, .position = {-2 * R, 0, 0}, .velocity = {c.impact_speed, 0, 0}});
  // The static force F0 pushes the two ends towards each other.
  auto sim = make_simulation(std::move(p), domain{}, materials, law{}, velocity_verlet{}, o,
                             group_force{first, along * c.precompression},
                             group_force{last, along * -c.precompression});
  double t_max = crossing_time_bound(c, d0);
  if (push) {
    const double c0 = theory::chain_sound_speed(m.youngs_modulus, m.poisson_ratio, R, mass, d0);
    const double period = c.push_spacings * (2 * R - d0) / c0, amplitude = c.push_amplitude * d0;
    const double w = 2 * theory::pi / period;
    sim.drive(first, prescribed_trajectory{
                         [=](double t) { return along * (t < period ? 0.5 * amplitude * (1 - std::cos(w * t)) : 0.0); },
                         [=](double t) { return along * (t < period ? 0.5 * amplitude * w * std::sin(w * t) : 0.0); }});
    t_max = 2 * (period + (2 * R) * c.length / c0);
  }
  return detail::measure(sim, c, line, along, overlaps, t_max);
}

// The wave speed theory predicts for the line's static state: arrival times
// accumulated contact by contact at the local sound speed c0(delta_k) of each
// precompressed contact, fitted like the measured ones. Zero if some contact
// carries no load (a sonic vacuum has no sound speed).
inline double predicted_sound_speed(const impact_case& c, const impact_result& r) {
  const chain_material& m = c.material;
  std::vector<double> t{0.0};
  for (std::size_t k = 0; k + 1 < r.distance.size(); ++k) {
    const double d = r.static_overlap[k];
    if (!(d > 0)) return 0.0;
    const double c0 = theory::chain_sound_speed(m.youngs_modulus, m.poisson_ratio, m.radius, m.mass(), d);
    t.push_back(t.back() + (r.distance[k + 1] - r.distance[k]) / c0);
  }
  const std::size_t last = r.distance.size() - 1 - std::size_t(c.tail);
  return analyze::fit_line(std::vector<double>(t.begin() + c.skip, t.begin() + long(last) + 1),
                           std::vector<double>(r.distance.begin() + c.skip, r.distance.begin() + long(last) + 1))
      .slope;
}

// n per decade from lo to hi, both included.
inline std::vector<double> log_spaced(double lo, double hi, int per_decade) {
  if (!(lo > 0) || !(hi >= lo) || per_decade < 1)
    throw configuration_error(graindem::message("log_spaced: need 0 < lo <= hi and per_decade >= 1, got ", lo,
                                                        ", ", hi, ", ", per_decade));
  std::vector<double> v;
  const int n = int(std::lround(std::log10(hi / lo) * per_decade));
  for (int k = 0; k <= n; ++k) v.push_back(lo * std::pow(10.0, double(k) / per_decade));
  return v;
}

// The exponent b of c_w ~ v_im^b: a straight-line fit of log c_w against
// log v_im over the impacts with from <= v_im <= to.
inline analyze::line_fit power_law(const std::vector<double>& speeds, const std::vector<impact_result>& results,
                                   double from, double to) {
  std::vector<double> x, y;
  for (std::size_t k = 0; k < speeds.size(); ++k)
    if (speeds[k] >= from * (1 - 1e-9) && speeds[k] <= to * (1 + 1e-9) && results[k].complete) {
      x.push_back(std::log(speeds[k]));
      y.push_back(std::log(results[k].wave_speed));
    }
  return analyze::fit_line(x, y);
}

}  // namespace graindem::validation
