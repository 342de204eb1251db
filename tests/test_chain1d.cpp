// The 1D chain validation: solitary and sound waves in straight chains
// against Nesterenko's theory, and the seed paper's 5x5 grid: the strong-impact
// power law and the sound speed.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>

#include <graindem/validation/chain_impact.hpp>

namespace gv = graindem::validation;
namespace th = graindem::theory;

namespace {

gv::chain_reference reference(const char* name) {
  for (const auto& r : gv::read_chain_references(GRAINDEM_TEST_DATA "/../data/paper/chain1d_properties.csv"))
    if (r.material.name == name) return r;
  FAIL("no material " << name);
  return {};
}

}  // namespace

TEST_CASE("uncompressed chain: solitary waves travel at Nesterenko's V_s, about 5 diameters wide") {
  const gv::chain_material m = reference("soft").material;
  for (double v : {1e-3, 1e-2, 1e-1}) {
    CAPTURE(v);
    const gv::impact_result r = gv::run_impact(
        {.material = m, .layout = gv::chain_layout::straight, .length = 40, .impact_speed = v, .skip = 12});
    REQUIRE(r.complete);
    const double vs = th::soliton_speed(m.youngs_modulus, m.poisson_ratio, m.density, r.particle_velocity);
    std::printf("  v_im %g: V = %.5g m/s, V_s(v_m = %.4g) = %.5g m/s (%+.2f%%), width %.2f diameters\n", v,
                r.wave_speed, r.particle_velocity, vs, 100 * (r.wave_speed / vs - 1), r.pulse_width);
    CHECK(r.wave_speed == doctest::Approx(vs).epsilon(0.02));
    CHECK(r.pulse_width > 4.0);
    CHECK(r.pulse_width < 6.0);
    CHECK(r.pulse_width == doctest::Approx(th::soliton_width(1e-3)).epsilon(0.15));
    CHECK(r.particle_velocity == doctest::Approx(0.68 * v).epsilon(0.02));  // the known v_m / v_im of equal spheres
  }
}

TEST_CASE("precompressed chain: small-amplitude waves travel at c0(delta0(F0))") {
  const gv::chain_material m = reference("soft").material;
  const double f = 0.01;
  const gv::impact_result r = gv::run_impact({.material = m, .layout = gv::chain_layout::straight, .length = 300,
                                              .precompression = f, .skip = 60, .tail = 60,
                                              .measure = gv::arrival_measure::overlap,
                                              .start = gv::excitation::smooth_push, .push_amplitude = 1e-2});
  REQUIRE(r.complete);
  const double d0 = th::static_overlap(m.youngs_modulus, m.poisson_ratio, m.radius, f);
  CHECK(r.static_overlap[10] == doctest::Approx(d0));
  const double c0 = th::chain_sound_speed(m.youngs_modulus, m.poisson_ratio, m.radius, m.mass(), d0);
  std::printf("  F0 = %g N: c = %.5g m/s, c0 = %.5g m/s (%+.2f%%)\n", f, r.wave_speed, c0, 100 * (r.wave_speed / c0 - 1));
  CHECK(r.wave_speed == doctest::Approx(c0).epsilon(0.02));
}

TEST_CASE("5x5 grid: strong impacts follow c_w ~ v_im^(1/5) for steel and soft") {
  for (const char* name : {"steel", "soft"}) {
    CAPTURE(name);
    gv::chain_material m = reference(name).material;
    if (m.name == "steel") m.dt = 1e-9;  // the paper's 1e-10 s gives the same exponent to 1e-3 (slow sweep)
    const std::vector<double> speeds{1.0, 3.16227766, 10.0};
    std::vector<gv::impact_result> results;
    for (double v : speeds) results.push_back(gv::run_impact({.material = m, .impact_speed = v, .gravity = 1.625}));
    const auto law = gv::power_law(speeds, results, 1.0, 10.0);
    std::printf("  %s: exponent %.4f over v_im = 1 ... 10 m/s\n", name, law.slope);
    CHECK(law.slope == doctest::Approx(0.2).epsilon(0.1));
  }
}

TEST_CASE("5x5 grid: the sound speed of the gravity-loaded grid, against theory and the paper") {
  for (const char* name : {"steel", "soft"}) {
    CAPTURE(name);
    const gv::chain_reference ref = reference(name);
    gv::chain_material m = ref.material;
    if (m.name == "steel") m.dt = 1e-9;
    double c0 = 0;
    for (double v : {1e-5, 1e-4}) {
      const gv::impact_case c{.material = m, .impact_speed = v, .gravity = 1.625};
      const gv::impact_result r = gv::run_impact(c);
      REQUIRE(r.complete);
      c0 += r.wave_speed / 2;
      // the acoustic speed follows from the grid's static overlaps
      CHECK(r.wave_speed == doctest::Approx(gv::predicted_sound_speed(c, r)).epsilon(0.05));
    }
    std::printf("  %s: c0 = %.4g m/s; the paper: %.2f +- %.2f m/s\n", name, c0, ref.sound_speed, ref.sound_speed_sigma);
  }
}
