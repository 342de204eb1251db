// The authors' MATLAB measurement (analyze/authors_rules.hpp), rule by rule,
// on series and a synthetic record whose answers are known.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include <graindem/analyze/authors_rules.hpp>
#include <graindem/analyze/dump_series.hpp>
#include <graindem/analyze/sensor_record.hpp>
#include <graindem/analyze/tracked_columns.hpp>

namespace gd = graindem;
namespace ga = graindem::analyze;
namespace ad = graindem::analyze::authors_detail;

TEST_CASE("findpeaks as MATLAB's: strict maxima, a plateau once at its start, no ends, none beside NaN") {
  using v = std::vector<double>;
  CHECK(ad::find_peaks(v{0, 1, 0, 2, 2, 1, 3}) == std::vector<std::size_t>{1, 3});  // the end point 3 is no peak
  CHECK(ad::find_peaks(v{5, 1, 2}).empty());
  CHECK(ad::find_peaks(v{0, 2, 2, 3, 0}) == std::vector<std::size_t>{3});  // a shelf on the way up is no peak
  CHECK(ad::find_peaks(v{0, NAN, 4, 0, 1, 0}) == std::vector<std::size_t>{4});
  CHECK(ad::find_peaks(v{}).empty());
}

TEST_CASE("the baseline's samples by column and speed (HP l.1793-1821)") {
  CHECK(ad::baseline_samples(1, false) == 1);
  CHECK(ad::baseline_samples(5, false) == 1);
  CHECK(ad::baseline_samples(6, false) == 2);
  CHECK(ad::baseline_samples(15, false) == 2);
  CHECK(ad::baseline_samples(16, false) == 4);
  CHECK(ad::baseline_samples(300, false) == 4);
  CHECK(ad::baseline_samples(6, true) == 1);
  CHECK(ad::baseline_samples(7, true) == 2);
  CHECK(ad::baseline_samples(35, true) == 2);
  CHECK(ad::baseline_samples(36, true) == 8);
  CHECK(ad::baseline_samples(46, true) == 15);
  CHECK(ad::baseline_samples(66, true) == 25);
}

TEST_CASE("arrival: the first peak past the threshold, else the last peak; a sample later in columns 31-54") {
  // baseline 1 (column 2, one sample): a small peak at 2, the wave at 6, a later one at 9
  const std::vector<double> f{1, 1, 5, 1, 1, 1, 40, 1, 1, 60, 1};
  CHECK(ad::arrival_index(f, 2, false) == 6);   // |40 - 1| / 1 > 10, 5 is not
  CHECK(ad::arrival_index(f, 2, true) == 9);    // at 10 m/s the threshold is 100: none passes, the last peak
  CHECK(ad::arrival_index(f, 31, false) == 7);  // the sample after the peak
  CHECK(ad::arrival_index(f, 54, false) == 7);
  CHECK(ad::arrival_index(f, 30, false) == 6);
  CHECK(ad::arrival_index(f, 55, false) == 6);
  // one peak only: taken untested, however small
  CHECK(ad::arrival_index({1, 1, 1.5, 1}, 2, false) == 2);
  // F0 = 0: every positive peak is infinitely far above it, the first is taken
  CHECK(ad::arrival_index({0, 0, 3, 0, 9, 0}, 2, false) == 2);
  // no peak at all: none
  CHECK(ad::arrival_index({1, 2, 3, 4}, 2, false) == std::size_t(-1));
  // the baseline: column 2 takes the first sample (F0 = 1, the peak of 12.5
  // passes), column 20 the first four (F0 = 6.75: no peak passes, the last is taken)
  const std::vector<double> g{1, 12.5, 1, 12.5, 1, 34, 1, 40, 1};
  CHECK(ad::arrival_index(g, 2, false) == 1);
  CHECK(ad::arrival_index(g, 20, false) == 7);
}

TEST_CASE("the speed fit: position against time, residuals beyond 2 N-1 sigma dropped, refitted") {
  std::vector<double> t, y;
  for (int k = 0; k < 12; ++k) {
    y.push_back(0.005 * k);
    t.push_back(1e-3 + 0.005 * k / 8.0);
  }
  t[5] += 4e-3;  // a late pick
  const ga::speed_fit f = ad::fit_position_on_time(t, y);
  CHECK(f.speed == doctest::Approx(8.0).epsilon(1e-9));
  CHECK(f.rejected == 1);
  CHECK(ad::nan_mean_std({1, 2, 3, NAN}).sigma == doctest::Approx(1.0));  // N - 1
}

TEST_CASE("tracked heights under the authors' cut: none at t = 0, N - 1 sigma and >= 2 sigma dropped later") {
  const ga::column_spec one{.y_lo = 0, .y_hi = 0.005, .bin = 0.005, .top = 9, .width = 0.02};
  std::vector<std::int64_t> ids(9);
  for (int k = 0; k < 9; ++k) ids[std::size_t(k)] = k;
  const ga::tracked_columns t(one, 9, ids);
  std::vector<double> z(9);
  for (int k = 0; k < 9; ++k) z[std::size_t(k)] = 0.010 + 1e-5 * k;
  z[0] = 0.030;
  double all = 0, eight = 0;
  for (double v : z) all += v / 9;
  for (int k = 1; k < 9; ++k) eight += z[std::size_t(k)] / 8;
  CHECK(t.authors_heights(z, true)[0] == doctest::Approx(all).epsilon(1e-12));
  CHECK(t.authors_heights(z, false)[0] == doctest::Approx(eight).epsilon(1e-12));
  CHECK(t.heights(z)[0] == doctest::Approx(eight).epsilon(1e-12));
  // two values: each is exactly 1/sqrt(2) N-1 sigmas off, both kept; equal values all kept
  CHECK(t.authors_heights(std::vector<double>{0.01, 0.02, NAN, NAN, NAN, NAN, NAN, NAN, NAN}, false)[0] ==
        doctest::Approx(0.015));
  CHECK(t.authors_heights(std::vector<double>(9, 0.01), false)[0] == doctest::Approx(0.01));
}

namespace {
// A 0.4 m x 4 cm record (80 columns, 8 rows): |F_y| pulses arriving at
// 1 ms + (left edge) / c on sample times, per-column overlap and velocity
// peaks, and tracked heights that rise by a known amount per column.
struct authors_record {
  static constexpr double c = 10, dt = 1e-4;
  ga::sensor_record rec;
  static double delta_m(std::size_t j, std::size_t k) { return k < 3 ? 1e-3 : 1e-5 * (1 + 0.01 * double(j)); }
  static double dz(std::size_t col) { return 1e-4 * double(col % 7); }
  authors_record() {
    ga::record_layout l{.grid = {.y_lo = 0, .y_hi = 0.4, .z_lo = 0, .z_hi = 0.04, .bin = 0.005, .width = 0.02},
                        .columns = {.y_lo = 0, .y_hi = 0.4, .bin = 0.005, .top = 2, .width = 0.02},
                        .top = 2,
                        .meta = "wave P\nspeed 1\n"};
    l.tracked_ids.assign(80 * 2, 0);
    rec = ga::sensor_record(l);
    const std::size_t ny = rec.ny(), nz = rec.nz(), nb = ny * nz;
    for (int s = 0; s <= 700; ++s) {
      const double t = s * dt;
      ga::grid_sample g;
      g.time = t;
      g.count.assign(nb, 9);
      for (auto* v : {&g.force, &g.force_y, &g.overlap, &g.vx, &g.vy, &g.vz, &g.speed}) v->assign(nb, 0.0);
      for (auto& v : g.stress) v.assign(nb, 0.0);
      for (std::size_t k = 0; k < nz; ++k)
        for (std::size_t j = 0; j < ny; ++j) {
          const std::size_t b = k * ny + j;
          const long at = std::lround((1e-3 + 0.005 * double(j) / c) / dt);
          const double u = double(s - at) / 3.0;
          g.force_y[b] = -(1e-9 + 1e-4 * std::exp(-u * u));  // the sign is dropped (|mean F_y|)
          g.force[b] = std::fabs(g.force_y[b]);
          g.overlap[b] = 4e-6 + (delta_m(j, k) - 4e-6) * std::exp(-u * u);
          g.vy[b] = 0.02 * std::exp(-u * u);
          g.vz[b] = -0.01 * std::exp(-u * u);
        }
      std::vector<double> h(80, 0.04), ha(80, 0.04);
      if (t > 0.05)
        for (std::size_t col = 0; col < 80; ++col) ha[col] += dz(col);
      rec.append(g, h, {}, h, ha);
    }
  }
};
}  // namespace

TEST_CASE("the authors' analysis of a record: speeds, the shifted columns, delta_m, v_m and Delta z over 61-71") {
  const authors_record a;
  ga::shock_analysis_params p{.length = 0.4, .fill_height = 0.04, .cw_window = {0.0, 0.14}, .cp_window = {0.30, 0.39}};
  const ga::shock_result r = ga::analyze_shock_authors(a.rec, p, {.source_speed = 1});
  // column 40 (30 < ii < 55) one sample late, column 30 on time
  CHECK(r.arrival[2 * 80 + 39] == doctest::Approx(1e-3 + 0.005 * 39 / 10 + 1e-4));
  CHECK(r.arrival[2 * 80 + 29] == doctest::Approx(1e-3 + 0.005 * 29 / 10));
  CHECK(r.cw.mean == doctest::Approx(10).epsilon(1e-9));
  CHECK(r.cp.mean == doctest::Approx(10).epsilon(1e-9));
  CHECK(r.cw_depths == 3);  // rows jj = 3..nz-3 of 8: 3, 4, 5
  double dm = 0;
  for (std::size_t j = 60; j <= 70; ++j) dm += authors_record::delta_m(j, 5) / 11;
  CHECK(r.delta_m_mean.mean == doctest::Approx(dm).epsilon(1e-6));  // the bottom rows' 1e-3 left out
  CHECK(r.v_m_mean.mean == doctest::Approx(std::hypot(0.02, 0.01)).epsilon(1e-6));
  double dz = 0;
  for (std::size_t col = 60; col <= 70; ++col) dz += authors_record::dz(col) / 11;
  CHECK(r.dz.mean == doctest::Approx(dz).epsilon(1e-5));
  CHECK(r.dz.columns == 11);
  CHECK(r.delta0.mean == doctest::Approx(4e-6).epsilon(1e-4));
  CHECK_THROWS_AS(ga::analyze_shock_authors(a.rec, p, {.source_speed = 0}), gd::configuration_error);
  // written and read back, the authors' heights survive (record version 4)
  const auto path = std::filesystem::temp_directory_path() / "graindem_test_authors.gdsn";
  a.rec.write(path.string());
  const ga::sensor_record back = ga::sensor_record::read(path.string());
  REQUIRE(back.has_tracked_authors());
  CHECK(back.tracked_authors_height_series(65).back() == a.rec.tracked_authors_height_series(65).back());
  CHECK(ga::analyze_shock_authors(back, p, {.source_speed = 1}).dz.mean == r.dz.mean);
  std::filesystem::remove(path);
}

// The authors' overlaps: LIGGGHTS' own delta of every contact (compute
// pair/gran/local id delta, dumped as the authors' script dumps it beside
// frames at LAMMPS' default 6 digits), on the packing case of
// tests/liggghts (in.pairs; regenerate.sh).
TEST_CASE("the contacts' dump local gives a 6-digit frame the overlaps of its 17-digit twin; its positions do not") {
  const std::string ref = GRAINDEM_TEST_DATA "/liggghts/reference/";
  const std::vector<gd::io::dump_frame> exact = gd::io::read_dump(ref + "pairs_exact.dump");
  const std::vector<gd::io::dump_frame> six = gd::io::read_dump(ref + "pairs_frames.dump");
  const std::vector<gd::io::dump_frame> local = gd::io::read_dump(ref + "pairs_local.dump");
  REQUIRE(exact.size() == 3);
  REQUIRE(six.size() == 3);
  REQUIRE(local.size() == 3);
  CHECK(local[2].local);
  CHECK_FALSE(six[2].local);
  CHECK(local[2].atoms() > 100);  // contacts at the last frame
  const gd::particles pe = ga::frame_particles(exact[2]), p6 = ga::frame_particles(six[2]);
  const ga::particle_measures me = ga::frame_measures(pe, exact[2].box(), exact[2]);
  const ga::particle_measures ml = ga::frame_measures(p6, six[2].box(), six[2], &local[2]);
  const ga::particle_measures m6 = ga::frame_measures(p6, six[2].box(), six[2]);
  // the 17-digit frame is sorted by id; the 6-digit one is not
  std::map<std::int64_t, std::size_t> row;
  for (std::size_t i = 0; i < p6.size(); ++i) row[p6.id()[i]] = i;
  double worst_listed = 0, worst_positions = 0;
  std::size_t touching = 0;
  for (std::size_t i = 0; i < pe.size(); ++i) {
    const std::size_t k = row.at(pe.id()[i]);
    CHECK(ml.contacts[k] == me.contacts[i]);
    if (me.contacts[i] == 0) continue;
    ++touching;
    worst_listed = std::max(worst_listed, std::fabs(ml.overlap_sum[k] / me.overlap_sum[i] - 1));
    worst_positions = std::max(worst_positions, std::fabs(m6.overlap_sum[k] / me.overlap_sum[i] - 1));
  }
  CHECK(touching > 150);
  CHECK(worst_listed < 1e-5);     // LAMMPS' %g: 6 digits of each delta
  CHECK(worst_positions > 1e-2);  // 6-digit positions: overlaps off by percents

  // through a record: the authors' per-bin overlap of the 6-digit frames with
  // their dump local is the 17-digit frames' to 6 digits
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "graindem_pairs_test";
  std::filesystem::create_directories(dir);
  ga::record_layout layout{.grid = {.y_lo = 0, .y_hi = 0.015, .z_lo = 0, .z_hi = 0.02, .bin = 0.005, .width = 0.015,
                                    .inside_bins = true},
                           .columns = {.y_lo = 0, .y_hi = 0.015, .bin = 0.005, .width = 0.015}};
  const ga::sensor_record re = ga::record_from_dumps({ref + "pairs_exact.dump"}, layout, {.dt = 1e-6});
  const ga::sensor_record rl =
      ga::record_from_dumps({ref + "pairs_frames.dump"}, layout, {.dt = 1e-6, .pair_files = {ref + "pairs_local.dump"}});
  REQUIRE(re.samples() == 3);
  REQUIRE(rl.samples() == 3);
  std::size_t bins = 0;
  const std::size_t q = re.quantity("overlap_pp_in");
  for (std::size_t b = 0; b < re.bins(); ++b) {
    const double a = re.value(2, q, b), l = rl.value(2, q, b);
    if (!(a > 0)) continue;
    ++bins;
    CHECK(l == doctest::Approx(a).epsilon(1e-5));
  }
  CHECK(bins > 5);

  // a dump local missing a frame's step, or naming a particle the frame lacks, is refused by name
  const std::string missing = (dir / "missing.dump").string(), stranger = (dir / "stranger.dump").string();
  {
    std::ofstream f(missing);
    f << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n0\nITEM: BOX BOUNDS pp pp ff\n0 0.015\n0 0.015\n0 0.06\n"
         "ITEM: ENTRIES c_d[1] c_d[2] c_d[4]\n";
    std::ofstream g(stranger);
    g << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n1\nITEM: BOX BOUNDS pp pp ff\n0 0.015\n0 0.015\n0 0.06\n"
         "ITEM: ENTRIES c_d[1] c_d[2] c_d[4]\n1 99999 1e-6\n";
  }
  CHECK_THROWS_WITH_AS(ga::record_from_dumps({ref + "pairs_frames.dump"}, layout, {.dt = 1e-6, .pair_files = {missing}}),
                       doctest::Contains("end before the frame of step 10000"), gd::io_error);
  CHECK_THROWS_WITH_AS(
      ga::record_from_dumps({ref + "pairs_frames.dump"}, layout, {.dt = 1e-6, .pair_files = {stranger}}),
      doctest::Contains("names particle 99999, which the frame does not hold"), gd::io_error);
  // a contacts' file is no frame of atoms
  CHECK_THROWS_WITH_AS(ga::frame_particles(local[2]), doctest::Contains("is a dump local"), gd::io_error);
  std::filesystem::remove_all(dir);
}
