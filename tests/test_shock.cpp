// Sensor records on disk, the shock analysis on synthetic records with known
// answers, the lofting depth by hand, and a small shocked channel end to end.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <graindem/analyze/sensor_record.hpp>
#include <graindem/analyze/shock_analysis.hpp>
#include <graindem/drive/wave_generator.hpp>
#include <graindem/graindem.hpp>
#include <graindem/prepare/channel.hpp>

namespace gd = graindem;
namespace ga = graindem::analyze;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("graindem_test_shock_" + name);
  fs::remove(p);
  return p;
}

// A record on a 0.2 m x 4 cm grid whose force pulses arrive at y / c(z)
// (+ jitter), with outliers, known peaks and known column heights.
struct synthetic {
  double c_near = 15, c_far = 9;  // [m/s] for y < 5 cm and beyond (a decaying front)
  double delta0 = 4e-6, delta_m = 12e-6, v_m = 0.05;
  double dz = 1e-3;              // [m] at-rest rise of the columns
  // with_inside: the record also holds the authors' measures, whose wholly-inside
  // particles peak lower (delta_m_in, v_m_in) than every centre's
  double delta_m_in = 10e-6, v_m_in = 0.04;
  ga::sensor_record rec;
  explicit synthetic(bool with_inside = false) {
    ga::record_layout l{.grid = {.y_lo = 0, .y_hi = 0.2, .z_lo = 0, .z_hi = 0.04, .bin = 0.005, .width = 0.02,
                                 .inside_bins = with_inside},
                        .columns = {.y_lo = 0, .y_hi = 0.2, .bin = 0.005, .width = 0.02},
                        .top = 10,
                        .meta = "wave P\nspeed 1\n"};
    rec = ga::sensor_record(l);
    const std::size_t ny = rec.ny(), nz = rec.nz(), nb = ny * nz;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> jitter(-1e-5, 1e-5);
    std::vector<double> arrival(nb);
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < ny; ++j) {
        const double y = (double(j) + 0.5) * 0.005;
        double t = y < 0.05 ? y / c_near : 0.05 / c_near + (y - 0.05) / c_far;
        t += 5e-4 + jitter(rng);  // the source's delay, and noise
        // outliers, late picks: one in ten near the source, up to two in twenty beyond
        if ((j == 2 && k % 2 == 0) || j == 17 || (j == 26 && k % 2 == 1)) t += 3e-3;
        arrival[k * ny + j] = t;
      }
    const double dt = 2e-5;
    for (int s = 0; s <= 3000; ++s) {
      const double t = s * dt;
      ga::grid_sample g;
      g.time = t;
      g.count.assign(nb, 9);
      for (auto* v : {&g.force, &g.force_y, &g.overlap, &g.vx, &g.vy, &g.vz, &g.speed}) v->assign(nb, 0.0);
      for (auto& v : g.stress) v.assign(nb, 0.0);
      for (std::size_t b = 0; b < nb; ++b) {
        const double u = (t - arrival[b]) / 2e-4;
        const double pulse = std::exp(-u * u);
        g.force[b] = 1e-9 + 1e-4 * pulse;
        g.overlap[b] = delta0 + (delta_m - delta0) * (t >= arrival[b] ? std::exp(-(t - arrival[b]) / 1e-2) : 0.0) *
                                    (1 - std::exp(-std::max(0.0, t - arrival[b]) / 1e-4));
        g.speed[b] = v_m * pulse;
        g.vy[b] = g.speed[b];
      }
      if (with_inside) {
        g.overlap_pp = g.overlap;
        for (auto* v : g.inside.all()) v->assign(nb, 0.0);
        for (std::size_t b = 0; b < nb; ++b) {
          const double scale = (delta_m_in - delta0) / (delta_m - delta0);
          g.inside.count[b] = 3;
          g.inside.force[b] = g.force[b];
          g.inside.overlap[b] = g.overlap[b];
          g.inside.overlap_pp[b] = delta0 + scale * (g.overlap[b] - delta0);
          // the wholly-inside particles move less, and not all the same way along z
          g.inside.vy[b] = v_m_in / v_m * g.vy[b];
          g.inside.vz[b] = 0;
          g.inside.speed[b] = 1.5 * g.inside.vy[b];
        }
      }
      std::vector<double> h(rec.columns(), 0.04);
      if (t > 0.02)
        for (double& x : h) x += dz;
      rec.append(g, h, {});
    }
  }
  ga::shock_analysis_params params() const {
    return {.length = 0.2, .fill_height = 0.04, .cw_window = {0.0, 0.05}, .cp_window = {0.07, 0.17}, .margin = 0.02,
            .tail = 0.02};
  }
};

}  // namespace

TEST_CASE("sensor record: written as the run goes, read back exactly; damage is refused with its place") {
  const synthetic s;
  const fs::path p = scratch("record.gdsn");
  s.rec.write(p.string());
  const ga::sensor_record r = ga::sensor_record::read(p.string());
  REQUIRE(r.samples() == s.rec.samples());
  CHECK(r.ny() == s.rec.ny());
  CHECK(r.nz() == s.rec.nz());
  CHECK(r.layout().top == 10);
  CHECK(r.meta().at("wave") == "P");
  for (std::size_t k = 0; k < r.samples(); k += 37) {
    CHECK(r.times()[k] == s.rec.times()[k]);
    for (std::size_t q = 0; q < r.quantity_names().size(); ++q)
      for (std::size_t b = 0; b < r.bins(); b += 13) CHECK(r.value(k, q, b) == s.rec.value(k, q, b));
    CHECK(r.height(k, 3) == s.rec.height(k, 3));
  }
  CHECK_THROWS_WITH_AS(r.quantity("pressure"), doctest::Contains("count force force_y"), gd::configuration_error);

  const auto size = fs::file_size(p);
  SUBCASE("a truncated last sample: refused, or the complete samples kept") {
    fs::resize_file(p, size - 100);
    CHECK_THROWS_WITH_AS(ga::sensor_record::read(p.string()), doctest::Contains("is truncated"), gd::io_error);
    std::size_t dropped = 0;
    const ga::sensor_record kept = ga::sensor_record::read(p.string(), true, &dropped);
    CHECK(kept.samples() == s.rec.samples() - 1);
    CHECK(dropped > 0);
    CHECK(kept.value(kept.samples() - 1, 1, 5) == s.rec.value(kept.samples() - 1, 1, 5));
  }
  SUBCASE("a flipped byte inside a sample: checksum mismatch naming the sample") {
    {
      std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(std::streamoff(size / 2));
      char c;
      f.read(&c, 1);
      c = char(c ^ 0x10);
      f.seekp(std::streamoff(size / 2));
      f.write(&c, 1);
    }
    CHECK_THROWS_WITH_AS(ga::sensor_record::read(p.string(), true), doctest::Contains("checksum mismatch"),
                         gd::io_error);
  }
  SUBCASE("not a record, another version") {
    {
      std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(8);
      const std::uint32_t v = 99;
      f.write(reinterpret_cast<const char*>(&v), 4);
    }
    CHECK_THROWS_WITH_AS(ga::sensor_record::read(p.string()), doctest::Contains("format version 99"), gd::io_error);
    std::ofstream(p) << "ITEM: TIMESTEP\n";
    CHECK_THROWS_WITH_AS(ga::sensor_record::read(p.string()), doctest::Contains("not a graindem sensor record"),
                         gd::io_error);
  }
  fs::remove(p);
}

TEST_CASE("shock analysis recovers the speeds, peaks and dilation of a synthetic record with outliers") {
  const synthetic s;
  const ga::shock_result r = ga::analyze_shock(s.rec, s.params());
  REQUIRE(r.rows.size() == s.rec.nz());
  for (const ga::depth_row& row : r.rows) {
    CHECK(row.cw.speed == doctest::Approx(s.c_near).epsilon(0.03));
    CHECK(row.cp.speed == doctest::Approx(s.c_far).epsilon(0.03));
    CHECK(row.delta0 == doctest::Approx(s.delta0).epsilon(1e-6));
  }
  CHECK(r.cw.mean == doctest::Approx(s.c_near).epsilon(0.02));
  CHECK(r.cp.mean == doctest::Approx(s.c_far).epsilon(0.02));
  CHECK(r.cp.sigma < 0.3);
  // the late picks were there and were rejected
  std::size_t rejected = 0;
  for (const ga::depth_row& row : r.rows) rejected += row.cw.rejected + row.cp.rejected;
  CHECK(rejected > 0);
  CHECK(r.cw_depths == r.rows.size());
  // a window of three bins gives no reliable fit at any depth: no c_w at all
  ga::shock_analysis_params narrow = s.params();
  narrow.cw_window = {0.0, 0.015};
  const ga::shock_result u = ga::analyze_shock(s.rec, narrow);
  CHECK(u.cw_depths == 0);
  CHECK(std::isnan(u.cw.mean));
  CHECK(u.cp.mean == doctest::Approx(s.c_far).epsilon(0.02));
  // the baseline rule finds the same fronts on this record
  ga::shock_analysis_params base = s.params();
  base.arrival = ga::arrival_rule::baseline;
  const ga::shock_result b = ga::analyze_shock(s.rec, base);
  CHECK(b.cw.mean == doctest::Approx(s.c_near).epsilon(0.02));
  CHECK(b.cp.mean == doctest::Approx(s.c_far).epsilon(0.02));
  // sampled peaks: within the sampling's reach of the true ones
  CHECK(r.v_m_mean.mean == doctest::Approx(s.v_m).epsilon(0.02));
  CHECK(r.delta_m_mean.mean == doctest::Approx(s.delta_m).epsilon(0.02));
  CHECK(r.dz.mean == doctest::Approx(s.dz).epsilon(1e-5));
  CHECK(r.dz.sigma < 1e-9);
  CHECK(r.dz.density_change == doctest::Approx(100 * s.dz / 0.04).epsilon(1e-5));
  CHECK(r.dz.columns == 32);  // 0.2 m less 2 cm each end: 16 cm of 0.5 cm columns
}

TEST_CASE("shock analysis: the paper's measures where the record has them, graindem's first ones on request") {
  const synthetic s(true);
  const ga::shock_result r = ga::analyze_shock(s.rec, s.params());
  CHECK(r.wholly_inside);
  CHECK(r.overlap_per_particle);
  CHECK(r.delta_m_mean.mean == doctest::Approx(s.delta_m_in).epsilon(0.02));
  CHECK(r.v_m_mean.mean == doctest::Approx(s.v_m_in).epsilon(0.02));  // |mean v|, not the mean speed
  CHECK(r.cp.mean == doctest::Approx(s.c_far).epsilon(0.02));
  ga::shock_analysis_params p = s.params();
  p.measures.speed_of_mean_velocity = false;
  CHECK(ga::analyze_shock(s.rec, p).v_m_mean.mean == doctest::Approx(1.5 * s.v_m_in).epsilon(0.02));
  p.measures = ga::centre_binned_measures();
  const ga::shock_result c = ga::analyze_shock(s.rec, p);
  CHECK_FALSE(c.wholly_inside);
  CHECK_FALSE(c.overlap_per_particle);
  CHECK(c.delta_m_mean.mean == doctest::Approx(s.delta_m).epsilon(0.02));
  CHECK(c.v_m_mean.mean == doctest::Approx(s.v_m).epsilon(0.02));
  // a record without them is measured over every centre, and says so
  const synthetic old;
  const ga::shock_result o = ga::analyze_shock(old.rec, old.params());
  CHECK_FALSE(o.wholly_inside);
  CHECK(o.delta_m_mean.mean == doctest::Approx(old.delta_m).epsilon(0.02));
  // written and read back, the measures survive
  const fs::path path = scratch("inside.gdsn");
  s.rec.write(path.string());
  const ga::sensor_record back = ga::sensor_record::read(path.string());
  CHECK(back.layout().grid.inside_bins);
  CHECK(back.value(100, back.quantity("overlap_pp_in"), 7) == s.rec.value(100, s.rec.quantity("overlap_pp_in"), 7));
  fs::remove(path);
}

TEST_CASE("shock analysis: windows scale with the channel; impossible windows are refused") {
  const ga::shock_analysis_params p = ga::resolve({.length = 2.0, .fill_height = 0.2}, 0.005);
  CHECK(p.cw_window[0] == 0);
  CHECK(p.cw_window[1] == doctest::Approx(0.15));
  CHECK(p.cp_window[0] == doctest::Approx(0.30));
  CHECK(p.cp_window[1] == doctest::Approx(0.50));
  CHECK(p.margin == doctest::Approx(0.5));
  const ga::shock_analysis_params q = ga::resolve({.length = 0.1, .fill_height = 0.05}, 0.005);
  CHECK(q.cw_window[1] == doctest::Approx(0.04));  // at least eight bins
  CHECK(q.cp_window[0] == doctest::Approx(0.04));
  CHECK(q.cp_window[1] - q.cp_window[0] == doctest::Approx(0.03));  // and six
  CHECK_THROWS_WITH_AS(ga::resolve({.length = 0.1, .fill_height = 0.05, .cp_window = {0.05, 0.3}}, 0.005),
                       doctest::Contains("inside the channel"), gd::configuration_error);
  CHECK_THROWS_WITH_AS(ga::resolve({.length = 0.1, .fill_height = 0.05, .margin = 0.05}, 0.005),
                       doctest::Contains("no measurement region"), gd::configuration_error);
}

TEST_CASE("lofting depth by hand: the paper's force balance") {
  // E 5 MPa, nu 0.2, R 1.25 mm, rho 2500, e 0.5, k_c 1000, phi 0.62, delta0 4.23 um, delta_m = 4 delta0
  const gd::theory::lofting_inputs in{.youngs_modulus = 5e6, .poisson_ratio = 0.2, .radius = 1.25e-3,
                                      .density = 2500, .restitution = 0.5, .cohesion_energy_density = 1000,
                                      .packing_fraction = 0.62, .delta_m = 4 * 4.23e-6, .delta0 = 4.23e-6,
                                      .normal_speed = 0.1, .gravity = 1.625};
  const double pi = gd::theory::pi, R = 1.25e-3;
  const double Ys = 5e6 / (2 * (1 - 0.04)), Rs = R / 2, ms = 4.0 / 3 * pi * R * R * R * 2500 / 2;
  const double dm = 4 * 4.23e-6, ex = 3 * 4.23e-6;
  const double spring = 4.0 / 3 * Ys * std::sqrt(Rs) * std::pow(ex, 1.5);
  const double beta = std::log(0.5) / std::sqrt(std::log(0.5) * std::log(0.5) + pi * pi);
  const double damp = 2 * std::sqrt(5.0 / 6) * -beta * std::sqrt(2 * Ys * std::sqrt(Rs * dm) * ms) * 0.1;
  const double coh = 1000 * pi * (R * dm - dm * dm / 4);
  const double fwf = spring + damp - coh;
  CHECK(gd::theory::wave_front_force(in) == doctest::Approx(fwf).epsilon(1e-12));
  const double z = (std::sin(pi / 180) * fwf - 4.0 / 3 * pi * R * R * R * 2500 * 1.625) / (0.62 * pi * 2500 * 1.625 * R * R);
  CHECK(gd::theory::lofting_depth(in) == doctest::Approx(z).epsilon(1e-12));
  // the balance holds there: sin(theta) F_WF equals the overburden's weight
  const double fgrav = (0.62 * pi * R * R * z + 4.0 / 3 * pi * R * R * R) * 2500 * 1.625;
  CHECK(std::sin(pi / 180) * fwf == doctest::Approx(fgrav).epsilon(1e-12));
  CHECK(z > 0);
}

namespace {
// A simple cubic lattice of touching spheres, 8 across the 2 cm width, 20
// along 5 cm, 8 high, on the floor: chains along y carry the piston's wave.
gd::particles touching_lattice(double spacing) {
  gd::particles p;
  const double R = gd::paper::radius;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 8; ++k)
        p.add({.radius = R, .mass = gd::sphere_mass(R, gd::paper::density),
               .position = {(i + 0.5) * 0.0025, R + j * spacing, R + k * spacing}});
  return p;
}
}  // namespace

TEST_CASE("a small shocked channel loses no particle and its front arrives later with distance") {
  const double R = gd::paper::radius, spacing = 2 * R - 2e-6, L = 2 * R + 19 * spacing + 1e-6;
  auto sim = gd::channel::make(touching_lattice(spacing), {.length = L, .width = 0.02}, gd::paper::materials());
  sim.run(200);  // contacts and forces in place
  const double H = R + 7 * spacing + R;
  ga::record_layout l{.grid = {.y_lo = 0, .y_hi = L, .z_lo = 0, .z_hi = 0.02, .bin = 0.005, .width = 0.02},
                      .columns = {.y_lo = 0, .y_hi = L, .bin = 0.005, .width = 0.02},
                      .tracer_ids = {sim.state().id()[0]}};
  const fs::path path = scratch("small.gdsn");
  ga::sensor_set sensors(l, sim.state(), {.fine_every = 2e-5, .fine_until = 1.0, .coarse_every = 1e-3}, path.string());
  const double t0 = sim.time();
  sensors.take(sim, t0);
  const std::size_t n0 = sim.state().size();
  // the same run as a LIGGGHTS user would dump it, at every fortieth sample
  const fs::path dumps = scratch("small.dump");
  gd::io::dump_writer dw(dumps.string(), {"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"});
  auto dump_frame = [&](const auto& s) {
    const ga::particle_measures pm = ga::contact_measures(s);
    std::array<std::vector<double>, 6> st;
    for (auto& v : st) v.resize(s.state().size());
    for (std::size_t i = 0; i < s.state().size(); ++i) {
      const auto x = ga::particle_stress(s.state(), i, pm);
      for (std::size_t c = 0; c < 6; ++c) st[c][i] = x[c];
    }
    std::vector<gd::io::extra_column> extra;
    for (std::size_t c = 0; c < 6; ++c) extra.push_back({"c_stress[" + std::to_string(c + 1) + "]", &st[c]});
    dw.write(s.state(), s.box(), s.step_count(), extra);
  };
  dump_frame(sim);  // t = 0, before the source moves
  const gd::wave::started st = gd::wave::virtual_piston{{.speed = 1.0}}.start(
      sim, {.length = L, .surface = H, .radius = R, .x_origin = 0, .width = 0.02});
  CHECK(st.source_particles == 8 * 7);  // the first y layer above the frozen floor layer
  std::size_t taken = 0;
  sim.run(8000, [&](auto& s) {
    if (sensors.observe(s, t0) && ++taken % 40 == 0) dump_frame(s);
  });
  CHECK(sim.state().size() == n0);
  CHECK(sim.lost().empty());
  const ga::sensor_record& rec = sensors.record();
  CHECK(rec.samples() == 401);
  CHECK(rec.times().front() == 0);
  CHECK(rec.times()[1] == doctest::Approx(2e-5));
  // what was streamed to the file is what is in memory
  const ga::sensor_record back = ga::sensor_record::read(path.string());
  REQUIRE(back.samples() == rec.samples());
  CHECK(back.value(150, rec.quantity("force"), 17) == rec.value(150, rec.quantity("force"), 17));
  CHECK(back.tracer(100, 0).id == sim.state().id()[sim.state().index_of(back.tracer(100, 0).id)]);

  SUBCASE("the dumps give the same record: overlaps from positions, stress from c_stress columns") {
    const ga::sensor_record fromdump = ga::record_from_dumps({dumps.string()}, l, {.dt = sim.dt()});
    REQUIRE(fromdump.samples() == 11);
    CHECK(fromdump.layout().top == rec.layout().top);
    for (std::size_t k = 0; k < fromdump.samples(); ++k) {
      const std::size_t s = 40 * k;  // the same sample in the simulation's record
      CHECK(fromdump.times()[k] == doctest::Approx(rec.times()[s]).epsilon(1e-12));
      for (const char* q : {"count", "force", "force_y", "overlap", "vy", "speed", "syy", "szz", "sxy"})
        for (std::size_t b = 0; b < rec.bins(); ++b) {
          const double a = fromdump.value(k, fromdump.quantity(q), b), e = rec.value(s, rec.quantity(q), b);
          CHECK_MESSAGE(a == doctest::Approx(e).epsilon(1e-6).scale(1e-30), q, " sample ", k, " bin ", b);
        }
      for (std::size_t c = 0; c < rec.columns(); ++c) CHECK(fromdump.height(k, c) == rec.height(s, c));
      CHECK(fromdump.tracer(k, 0).position.y == rec.tracer(s, 0).position.y);
    }
  }
  fs::remove(dumps);
  const ga::shock_result r = ga::analyze_shock(rec, {.length = L, .fill_height = H, .margin = 0.0});
  REQUIRE(!r.rows.empty());
  for (const ga::depth_row& row : r.rows) {
    if (row.k == 0) continue;  // the frozen floor row
    double last = -1;
    std::size_t arrived = 0;
    for (std::size_t j = 0; j < rec.ny(); ++j) {
      const double a = r.arrival[row.k * rec.ny() + j];
      if (!std::isfinite(a)) continue;
      CHECK_MESSAGE(a >= last, "row ", row.k, " bin ", j, ": arrival ", a, " s before ", last, " s upstream");
      last = a;
      ++arrived;
    }
    CHECK(arrived == rec.ny());  // the front crossed the whole channel
    CHECK(row.cw.speed > 0);
  }
  fs::remove(path);
}

TEST_CASE("the sensor record of a paper-scale 1.5 s run is under 1 GB") {
  // 2 m x 20 cm at 0.5 cm: 400 x 40 bins, 400 columns; the paper's schedule
  const ga::record_layout l{
      .grid = {.y_lo = 0, .y_hi = 2.0, .z_lo = 0, .z_hi = 0.2, .bin = 0.005, .width = 0.02, .inside_bins = true},
      .columns = {.y_lo = 0, .y_hi = 2.0, .bin = 0.005, .width = 0.02},
      .top = 20};
  ga::sensor_record rec(l);
  REQUIRE(rec.bins() == 16000);
  const ga::sampling when{};
  std::size_t samples = 0;
  for (long step = 0; step <= 1500000; ++step) samples += when.due(step * 1e-6, 1e-6);
  CHECK(samples == 376);
  ga::grid_sample g;
  g.count.assign(rec.bins(), 0);
  for (auto* v : {&g.force, &g.force_y, &g.overlap, &g.vx, &g.vy, &g.vz, &g.speed}) v->assign(rec.bins(), 0.0);
  for (auto& v : g.stress) v.assign(rec.bins(), 0.0);
  g.overlap_pp.assign(rec.bins(), 0.0);
  for (auto* v : g.inside.all()) v->assign(rec.bins(), 0.0);
  rec.append(g, std::vector<double>(rec.columns(), 0.1), {});
  const double bytes = double(rec.header_bytes().size() + 32) + double(samples) * double(rec.sample_bytes(0).size() + 16);
  MESSAGE("paper-scale record: ", bytes / 1e6, " MB");
  CHECK(bytes < 1e9);
  // 14 quantities over every centre, 10 of the authors' measures
  CHECK(bytes == doctest::Approx(376.0 * 16000 * 24 * 4).epsilon(0.01));
}
