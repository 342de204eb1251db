// The wave analysis on synthetic series with known answers.
#include <doctest/doctest.h>

#include <cmath>

#include <graindem/analyze/wave_analysis.hpp>
#include <graindem/core/random.hpp>

namespace ga = graindem::analyze;

TEST_CASE("arrival: the first local maximum at least 10x the initial value") {
  std::vector<double> t, f;
  for (int k = 0; k < 200; ++k) {
    t.push_back(1e-3 * k);
    // a small precursor bump (5x) at 20 ms, the wave (40x) peaking at 73 ms, a later bigger reflection
    const double x = 1e-3 * k;
    f.push_back(1e-8 * (1 + 4 * std::exp(-std::pow((x - 0.02) / 0.002, 2)) + 39 * std::exp(-std::pow((x - 0.073) / 0.004, 2)) +
                        80 * std::exp(-std::pow((x - 0.15) / 0.004, 2))));
  }
  CHECK(ga::arrival_time(t, f) == doctest::Approx(0.073));
  CHECK(ga::arrival_time(t, f, 60) == doctest::Approx(0.15));
  CHECK(std::isnan(ga::arrival_time(t, f, 1000)));
  std::vector<double> empty(200, 0.0);
  CHECK(std::isnan(ga::arrival_time(t, empty)));
  CHECK_THROWS_AS(ga::arrival_time(t, std::vector<double>(3, 1.0)), graindem::configuration_error);
}

// A bin's force: a steady pre-wave level with noise, the wave (30x the level)
// peaking at t_arrival, then a decay.
std::vector<double> bin_force(const std::vector<double>& t, double level, double t_arrival, double first_sample,
                              double bump_at = -1, double bump = 0) {
  graindem::random_stream rng(11);
  std::vector<double> f;
  for (double x : t) {
    double v = level * (1 + 0.2 * (rng.uniform() - 0.5)) + 29 * level * std::exp(-std::pow((x - t_arrival) / 0.003, 2));
    if (bump_at > 0) v += bump * level * std::exp(-std::pow((x - bump_at) / 0.001, 2));
    f.push_back(v);
  }
  f[0] = first_sample * level;
  return f;
}

TEST_CASE("arrival rules: the t = 0 sample against a baseline over the first samples, on known arrivals") {
  std::vector<double> t;
  for (int k = 0; k < 300; ++k) t.push_back(5e-4 * k);
  const ga::arrival_params initial{.rule = ga::arrival_rule::initial_sample, .factor = 10};
  const ga::arrival_params baseline{.rule = ga::arrival_rule::baseline, .factor = 10, .baseline_samples = 8};
  SUBCASE("a clean bin: both rules find the wave") {
    const auto f = bin_force(t, 1e-10, 0.0735, 1.0);
    CHECK(ga::arrival_time(t, f, initial) == doctest::Approx(0.0735));
    CHECK(ga::arrival_time(t, f, baseline) == doctest::Approx(0.0735));
  }
  SUBCASE("a quiet sample at t = 0 (a tenth of the level): the first rule takes pre-wave noise for the wave") {
    const auto f = bin_force(t, 1e-10, 0.0735, 0.1, 0.02, 3.0);
    CHECK(ga::arrival_time(t, f, initial) < 0.025);
    CHECK(ga::arrival_time(t, f, baseline) == doctest::Approx(0.0735));
  }
  SUBCASE("a loud sample at t = 0 (five times the level): the first rule misses the wave") {
    const auto f = bin_force(t, 1e-10, 0.0735, 5.0);
    CHECK(std::isnan(ga::arrival_time(t, f, initial)));
    CHECK(ga::arrival_time(t, f, baseline) == doctest::Approx(0.0735));
  }
  SUBCASE("a wave below the factor over the baseline: no arrival under either rule") {
    auto f = bin_force(t, 1e-10, 0.0735, 1.0);
    for (double& v : f) v = 1e-10 + (v - 1e-10) * 0.2;  // a 6x peak
    CHECK(std::isnan(ga::arrival_time(t, f, initial)));
    CHECK(std::isnan(ga::arrival_time(t, f, baseline)));
  }
  CHECK_THROWS_AS(ga::arrival_time(t, bin_force(t, 1, 0.05, 1), ga::arrival_params{.factor = 0}),
                  graindem::configuration_error);
}

TEST_CASE("arrival rules: the front is the leading edge, the paper's pick the first maximum behind it") {
  // a bin at rest (F = 1), then a linear rise of 4 per ms from t0 to its
  // peak of 25 at t0 + 6 ms and a decay: the front rule finds the crossing of
  // 10 between two samples (exact on a straight rise), the paper's the peak's
  // sample, 3.75 ms behind it
  std::vector<double> t, f;
  const double t0 = 0.0203, dt = 5e-4, t_peak = t0 + 0.006;
  for (int k = 0; k < 200; ++k) {
    const double x = dt * k;
    t.push_back(x);
    f.push_back(x <= t0 ? 1.0 : x <= t_peak ? 1 + 4e3 * (x - t0) : std::max(1.0, 25 - 8e3 * (x - t_peak)));
  }
  const ga::arrival_params front{.rule = ga::arrival_rule::front, .factor = 10};
  const ga::arrival_params initial{.rule = ga::arrival_rule::initial_sample, .factor = 10};
  CHECK(ga::arrival_time(t, f, front) == doctest::Approx(t0 + 9 / 4e3).epsilon(1e-9));
  CHECK(ga::arrival_time(t, f, initial) == doctest::Approx(0.026));
  SUBCASE("never reaching tenfold: no arrival") {
    for (double& v : f) v = std::min(v, 9.5);
    CHECK(std::isnan(ga::arrival_time(t, f, front)));
  }
  SUBCASE("a jump within one sample: the crossing interpolated on the jump") {
    std::vector<double> g(t.size(), 1.0);
    for (std::size_t k = 100; k < g.size(); ++k) g[k] = 19;
    CHECK(ga::arrival_time(t, g, front) == doctest::Approx(t[99] + dt * 0.5));
  }
  SUBCASE("an empty bin (F(0) = 0): no arrival") {
    std::vector<double> g(t.size(), 0.0);
    g[50] = 1;
    CHECK(std::isnan(ga::arrival_time(t, g, front)));
  }
}

TEST_CASE("fit reliability: too few points or too large an error is not a speed") {
  const ga::fit_rules rules{};
  CHECK(ga::reliable({.speed = 7, .speed_error = 0.5, .points = 12}, rules));
  CHECK_FALSE(ga::reliable({.speed = 7, .speed_error = 0.5, .points = 4}, rules));
  CHECK_FALSE(ga::reliable({.speed = 90, .speed_error = 124, .points = 12}, rules));
  CHECK_FALSE(ga::reliable({}, rules));
}

TEST_CASE("wave speed: a line through the window, outliers rejected") {
  graindem::random_stream rng(4);
  std::vector<double> y, t;
  for (int k = 0; k < 60; ++k) {
    y.push_back(0.0025 + 0.005 * k);
    t.push_back(0.001 + y.back() / 80.0 + 1e-6 * (rng.uniform() - 0.5));
  }
  t[5] += 0.01;  // a misfired picker
  t[40] = ga::no_arrival;
  const ga::speed_fit s = ga::wave_speed(y, t, 0.0, 0.15);
  CHECK(s.speed == doctest::Approx(80).epsilon(1e-3));
  CHECK(s.rejected >= 1);
  CHECK(s.points == 30 - s.rejected);
  CHECK(std::isnan(ga::wave_speed(y, t, 1.0, 2.0).speed));
}

TEST_CASE("wave speed, position fitted against time: the same speed on clean data, lower on scattered times") {
  graindem::random_stream rng(5);
  std::vector<double> y, t, noisy;
  for (int k = 0; k < 60; ++k) {
    y.push_back(0.0025 + 0.005 * k);
    t.push_back(0.001 + y.back() / 80.0 + 1e-7 * (rng.uniform() - 0.5));
    noisy.push_back(t.back() + 4e-4 * (rng.uniform() - 0.5));
  }
  const ga::speed_fit a = ga::wave_speed(y, t, 0.0, 0.15), b = ga::wave_speed(y, t, 0.0, 0.15, ga::speed_fit_axis::position_on_time);
  CHECK(b.speed == doctest::Approx(80).epsilon(1e-3));
  CHECK(b.speed == doctest::Approx(a.speed).epsilon(1e-3));
  CHECK(b.speed_error > 0);
  // scatter in the times: regression dilution pulls the y-on-t slope down, not the t-on-y one
  const ga::speed_fit c = ga::wave_speed(y, noisy, 0.0, 0.3), d =
      ga::wave_speed(y, noisy, 0.0, 0.3, ga::speed_fit_axis::position_on_time);
  CHECK(d.speed < c.speed);
  CHECK(c.speed == doctest::Approx(80).epsilon(0.05));
}

TEST_CASE("surface dilation: last 0.2 s against the start, over the measurement region") {
  std::vector<double> times;
  for (int k = 0; k <= 150; ++k) times.push_back(0.01 * k);
  std::vector<double> y;
  std::vector<std::vector<double>> h;
  for (int c = 0; c < 40; ++c) {
    y.push_back(0.025 + 0.05 * c);
    std::vector<double> col;
    const double rise = (c < 10 || c >= 30) ? 1e-3 : 3e-3;  // the ends rise less, excluded by the margin
    for (double t : times) col.push_back(0.2 + (t > 0.5 ? rise : 0.0) + (t > 1.3 ? 1e-5 * std::sin(100 * t) : 0.0));
    h.push_back(col);
  }
  const ga::dilation d = ga::surface_dilation(times, h, y, 2.0, 0.5, 0.2);
  CHECK(d.columns == 20);
  CHECK(d.mean == doctest::Approx(3e-3).epsilon(2e-3));
  CHECK(d.sigma < 1e-6);
  CHECK(d.density_change == doctest::Approx(1.5).epsilon(2e-3));
  CHECK(d.dz[0] == doctest::Approx(1e-3).epsilon(1e-2));
}

TEST_CASE("acoustic prediction is sqrt(3)/2 of the chain's c0") {
  const double c = ga::acoustic_speed(5e6, 0.2, 1.25e-3, 2.045e-5, 4.8e-6);
  CHECK(c == doctest::Approx(std::sqrt(3.0) / 2 * graindem::theory::chain_sound_speed(5e6, 0.2, 1.25e-3, 2.045e-5, 4.8e-6)));
  // the paper's loose bed (delta0 4.82 um) has c0 = 6.55 m/s measured; the formula gives the same order
  CHECK(c > 5);
  CHECK(c < 12);
}
