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
