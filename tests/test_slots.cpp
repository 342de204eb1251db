// Each contact slot on its own, against its formulas.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {

constexpr double pi = 3.14159265358979323846;
double* const no_history = nullptr;  // for slots without history

// every slot's coefficients (k.normal, k.tangential, ...) from one material
gd::paper_law<>::coefficients<double> coefficients(double e = 0.5, double mu = 0.5, double mu_r = 0.3,
                                                   double eta_r = 0.4, double kc = 1000) {
  gd::material_table m({{5e6, 0.2}}, {.restitution = e, .friction = mu, .rolling_friction = mu_r,
                                      .rolling_damping = eta_r, .cohesion_energy_density = kc});
  return gd::paper_law<>{}.derive(m, 1, 1);
}

// A pair contact along +x with overlap d between spheres of radii ri and rj.
gd::contact<double, gd::particle_pair> pair_contact(double d, double ri = 1e-3, double rj = 1.5e-3) {
  gd::contact<double, gd::particle_pair> c{};
  c.r = ri + rj - d;
  c.rinv = 1 / c.r;
  c.delta = {c.r, 0, 0};
  c.en = {1, 0, 0};
  c.deltan = d;
  c.radi = ri;
  c.radj = rj;
  c.reff = ri * rj / (ri + rj);
  c.mi = 1e-5;
  c.mj = 3e-5;
  c.meff = c.mi * c.mj / (c.mi + c.mj);
  c.cri = ri - d / 2;
  c.crj = rj - d / 2;
  c.dt = 1e-6;
  return c;
}

}  // namespace

TEST_CASE("hertz: stiffness, damping and force follow the hertz/material formulas") {
  const auto k = coefficients(0.5);
  auto c = pair_contact(2e-5);
  c.vn = -0.3;
  gd::hertz{}.apply(c, k.normal, no_history);
  const double s = std::sqrt(c.reff * c.deltan);
  const double beta = std::log(0.5) / std::sqrt(std::log(0.5) * std::log(0.5) + pi * pi);
  CHECK(c.kn == doctest::Approx(4.0 / 3.0 * k.normal.youngs_effective * s));
  CHECK(c.kt == doctest::Approx(8.0 * k.normal.shear_effective * s));
  CHECK(c.gamman == doctest::Approx(-2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2 * k.normal.youngs_effective * s * c.meff)));
  CHECK(c.gammat == doctest::Approx(-2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(8 * k.normal.shear_effective * s * c.meff)));
  CHECK(c.Fn == doctest::Approx(c.kn * c.deltan - c.gamman * c.vn));
  CHECK(c.force_i.x == doctest::Approx(c.Fn));
  CHECK(c.force_i.y == 0.0);

  SUBCASE("limit_force clips the attractive dashpot tail") {
    auto t = pair_contact(1e-9);
    t.vn = 1.0;  // separating fast: the dashpot outweighs the spring
    gd::hertz{}.apply(t, k.normal, no_history);
    CHECK(t.Fn < 0);
    auto u = pair_contact(1e-9);
    u.vn = 1.0;
    gd::hertz{{.limit_force = true}}.apply(u, k.normal, no_history);
    CHECK(u.Fn == 0.0);
  }
  SUBCASE("tangential_damping off removes gamma_t") {
    auto t = pair_contact(2e-5);
    gd::hertz{{.tangential_damping = false}}.apply(t, k.normal, no_history);
    CHECK(t.gammat == 0.0);
  }
  SUBCASE("e = 1 means no damping") {
    auto t = pair_contact(2e-5);
    gd::hertz{}.apply(t, coefficients(1.0).normal, no_history);
    CHECK(t.gamman == 0.0);
  }
}

TEST_CASE("tangential history: stick, slip and the two Coulomb limits") {
  const auto k = coefficients(0.5, 0.5);
  auto prepare = [&](double slip_speed) {
    auto c = pair_contact(2e-5);
    gd::hertz{}.apply(c, k.normal, no_history);
    c.force_i = {};
    c.vtr = {0, slip_speed, 0};
    return c;
  };

  SUBCASE("sticking: xi advances by u dt and F = -k_t xi - gamma_t u, for both limits") {
    double h[3] = {0, 1e-9, 0};
    auto c = prepare(1e-4);
    gd::tangential_history<gd::coulomb::spring_only>{}.apply(c, k.tangential, h);
    CHECK(h[1] == doctest::Approx(1e-9 + 1e-4 * c.dt));
    CHECK(c.force_i.y == doctest::Approx(-c.kt * h[1] - c.gammat * 1e-4));
    double g[3] = {0, 1e-9, 0};
    auto d = prepare(1e-4);
    gd::tangential_history<gd::coulomb::total_force>{}.apply(d, k.tangential, g);
    CHECK(g[1] == doctest::Approx(h[1]));
    CHECK(d.force_i.y == doctest::Approx(c.force_i.y));
  }
  SUBCASE("xi is projected onto the contact plane") {
    double h[3] = {2e-9, 1e-9, 0};  // has a normal component along en = x
    auto c = prepare(0);
    gd::tangential_history<>{}.apply(c, k.tangential, h);
    CHECK(h[0] == 0.0);
    CHECK(h[1] == doctest::Approx(1e-9));
  }
  SUBCASE("spring_only slipping: spring force capped at mu |F_n|, no dashpot, xi rescaled") {
    double h[3] = {0, 1e-3, 0};  // far beyond the Coulomb limit
    auto c = prepare(0.2);
    gd::tangential_history<gd::coulomb::spring_only>{}.apply(c, k.tangential, h);
    CHECK(std::fabs(c.force_i.y) == doctest::Approx(k.tangential.friction * std::fabs(c.Fn)));
    CHECK(c.force_i.y < 0);
    CHECK(-c.kt * h[1] == doctest::Approx(c.force_i.y));
  }
  SUBCASE("spring_only lets spring plus dashpot exceed the limit while sticking; total_force does not") {
    const double xi = 0.9 * k.tangential.friction * std::fabs(prepare(0).Fn) / prepare(0).kt;
    double h[3] = {0, xi, 0};
    auto c = prepare(-1.0);  // a fast slip adds a large dashpot force
    gd::tangential_history<gd::coulomb::spring_only>{}.apply(c, k.tangential, h);
    CHECK(std::fabs(c.force_i.y) > 1.5 * k.tangential.friction * std::fabs(c.Fn));
    double g[3] = {0, xi, 0};
    auto d = prepare(-1.0);
    gd::tangential_history<gd::coulomb::total_force>{}.apply(d, k.tangential, g);
    CHECK(std::fabs(d.force_i.y) == doctest::Approx(k.tangential.friction * std::fabs(d.Fn)));
    // xi (after this step's increment) is rescaled by the ratio that capped the force
    const double advanced = xi + d.vtr.y * d.dt;
    const double ratio = k.tangential.friction * std::fabs(d.Fn) / std::fabs(-d.kt * advanced - d.gammat * d.vtr.y);
    CHECK(ratio < 1);
    CHECK(g[1] == doctest::Approx(advanced * ratio));
    CHECK(std::fabs(g[1]) < std::fabs(advanced));  // a reset never loads the spring
  }
  SUBCASE("the torque is -c n x F_t on each particle") {
    double h[3] = {0, 1e-9, 0};
    auto c = prepare(1e-4);
    gd::tangential_history<>{}.apply(c, k.tangential, h);
    const gd::vec3d t = gd::cross(c.en, c.force_i);
    CHECK(c.torque_i.z == doctest::Approx(-c.cri * t.z));
    CHECK(c.torque_j.z == doctest::Approx(-c.crj * t.z));
  }
  SUBCASE("no history update during a setup evaluation") {
    double h[3] = {0, 1e-9, 0};
    auto c = prepare(1e-4);
    c.update_history = false;
    gd::tangential_history<>{}.apply(c, k.tangential, h);
    CHECK(h[1] == 1e-9);
  }
}

TEST_CASE("sjkr: cohesion k_c times the overlap-circle area") {
  const auto k = coefficients(0.5, 0.5, 0.3, 0.4, 1200);
  auto c = pair_contact(3e-5, 1e-3, 1.5e-3);
  c.Fn = 0.1;
  gd::sjkr{}.apply(c, k.cohesion, no_history);
  // radius a of the intersection circle of two spheres at distance r
  const double r = c.r, ri = c.radi, rj = c.radj;
  const double a2 = ri * ri - std::pow((r * r - rj * rj + ri * ri) / (2 * r), 2);
  CHECK(c.force_i.x == doctest::Approx(-1200 * pi * a2));
  CHECK(c.Fn == 0.1);  // tangential_reduce off: friction limits unchanged

  auto t = pair_contact(3e-5, 1e-3, 1.5e-3);
  t.Fn = 0.1;
  gd::sjkr{{.tangential_reduce = true}}.apply(t, k.cohesion, no_history);
  CHECK(t.Fn == doctest::Approx(0.1 - 1200 * pi * a2));

  gd::contact<double, gd::particle_wall> w{};
  w.radi = 1e-3;
  w.r = 0.99e-3;
  w.en = {0, 0, 1};
  gd::sjkr{}.apply(w, k.cohesion, no_history);
  CHECK(w.force_i.z == doctest::Approx(-1200 * pi * (1e-6 - 0.99e-3 * 0.99e-3)));
}

TEST_CASE("epsd rolling: k_r = 2.25 k_n mu_r^2 R*^2, dashpot only before full mobilisation") {
  const auto k = coefficients(0.5, 0.5, 0.3, 0.4);
  auto prepare = [&] {
    auto c = pair_contact(2e-5);
    gd::hertz{}.apply(c, k.normal, no_history);
    c.omega_i = {0, 0, 5};
    c.omega_j = {0, 0, -5};
    return c;
  };
  const double kr = [&] { auto c = prepare(); return 2.25 * c.kn * 0.09 * c.reff * c.reff; }();

  SUBCASE("elastic range: spring increment plus dashpot") {
    double h[3] = {0, 0, 0};
    auto c = prepare();
    gd::epsd{}.apply(c, k.rolling, h);
    const double ir = 1.4 * (c.mi * c.radi * c.radi) * (c.mj * c.radj * c.radj) /
                      (c.mi * c.radi * c.radi + c.mj * c.radj * c.radj);
    CHECK(h[2] == doctest::Approx(kr * c.dt * 10));
    CHECK(c.torque_i.z == doctest::Approx(-(h[2] + 0.4 * 2 * std::sqrt(ir * kr) * 10)));
    CHECK(c.torque_j.z == doctest::Approx(-c.torque_i.z));
  }
  SUBCASE("full mobilisation: torque capped at mu_r R* |F_n|, no dashpot") {
    double h[3] = {0, 0, 1.0};
    auto c = prepare();
    gd::epsd{}.apply(c, k.rolling, h);
    const double limit = 0.3 * c.reff * std::fabs(c.Fn);
    CHECK(h[2] == doctest::Approx(limit));
    CHECK(c.torque_i.z == doctest::Approx(-limit));
  }
  SUBCASE("twisting is ignored unless torsion is on") {
    double h[3] = {0, 0, 0};
    auto c = prepare();
    c.omega_i = {5, 0, 0};  // spin about the normal
    c.omega_j = {0, 0, 0};
    gd::epsd{}.apply(c, k.rolling, h);
    CHECK(c.torque_i.x == 0.0);
    double g[3] = {0, 0, 0};
    auto d = prepare();
    d.omega_i = {5, 0, 0};
    d.omega_j = {0, 0, 0};
    gd::epsd{{.torsion = true}}.apply(d, k.rolling, g);
    CHECK(d.torque_i.x < 0.0);
  }
  SUBCASE("epsd2: k_r = k_t R*^2 and no dashpot; epsd3: k_r = k_rs k_n mu_r^2 R*^2") {
    double h[3] = {0, 0, 0};
    auto c = prepare();
    gd::epsd2{}.apply(c, k.rolling, h);
    CHECK(h[2] == doctest::Approx(c.kt * c.reff * c.reff * c.dt * 10));
    CHECK(c.torque_i.z == doctest::Approx(-h[2]));
    double g[3] = {0, 0, 0};
    auto d = prepare();
    gd::epsd3{{.stiffness_factor = 1.7}}.apply(d, k.rolling, g);
    CHECK(g[2] == doctest::Approx(1.7 * d.kn * 0.09 * d.reff * d.reff * d.dt * 10));
  }
  SUBCASE("at a wall the relative rotation is (c/r) w and I_r = 1.4 m R^2") {
    gd::contact<double, gd::particle_wall> w{};
    w.radi = w.reff = 1e-3;
    w.mi = w.meff = 1e-5;
    w.deltan = 1e-5;
    w.r = w.radi - w.deltan;
    w.rinv = 1 / w.r;
    w.en = {0, 0, 1};
    w.delta = {0, 0, w.r};
    w.dt = 1e-6;
    w.omega_i = {0, 7, 0};
    gd::contact_kinematics(w, gd::vec3d{}, gd::vec3d{});
    gd::hertz{}.apply(w, k.normal, no_history);
    double h[3] = {0, 0, 0};
    gd::epsd{}.apply(w, k.rolling, h);
    const double c = 1e-3 - 0.5e-5;
    const double krw = 2.25 * w.kn * 0.09 * 1e-6;
    CHECK(h[1] == doctest::Approx(krw * w.dt * 7 * c / w.r));
    const double damping = 0.4 * 2 * std::sqrt(1.4 * 1e-5 * 1e-6 * krw) * 7 * c / w.r;
    CHECK(w.torque_i.y == doctest::Approx(-(h[1] + damping)));
  }
}

TEST_CASE("none contributes nothing in any slot; contact_law lays out history by slot") {
  auto c = pair_contact(2e-5);
  gd::none{}.apply(c, gd::none::coefficients<double>{}, no_history);
  CHECK(c.force_i.x == 0.0);
  CHECK(c.Fn == 0.0);
  using full = gd::contact_law<gd::hertz, gd::tangential_history<>, gd::sjkr, gd::epsd>;
  static_assert(full::history_size == 6);
  static_assert(full::tangential_offset == 0 && full::rolling_offset == 3);
  using normal = gd::contact_law<gd::hertz>;
  static_assert(normal::history_size == 0);
  using rolling_only = gd::contact_law<gd::hertz, gd::none, gd::none, gd::epsd2>;
  static_assert(rolling_only::rolling_offset == 0 && rolling_only::history_size == 3);
  static_assert(gd::contact_slot<gd::hertz> && gd::contact_slot<gd::none> && gd::contact_slot<gd::epsd3>);
  static_assert(!gd::contact_slot<int>);
  static_assert(gd::slot_of_kind<gd::none, gd::slot_kind::rolling>);
  static_assert(!gd::slot_of_kind<gd::sjkr, gd::slot_kind::rolling>);
  static_assert(gd::contact_law_type<full>);
  static_assert(!gd::contact_law_type<gd::hertz>);
}

TEST_CASE("hooke: its dashpot at e = 0 (critical), e = 1 (none) and between, scalar and on SIMD lanes") {
  using batch = xsimd::batch<double>;
  const double vc = 0.5;
  const gd::hooke slot{{.characteristic_velocity = vc}};
  for (const double e : {0.0, 0.5, 1.0}) {
    CAPTURE(e);
    const gd::material_table m({{5e6, 0.2}}, {.restitution = e, .friction = 0.5});
    const auto k = slot.derive(m, 1, 1);
    auto c = pair_contact(2e-5);
    c.vn = -0.3;
    slot.apply(c, k, no_history);
    const double ystar = 5e6 / (2 * (1 - 0.2 * 0.2));
    const double kn = 16. / 15. * std::sqrt(c.reff) * ystar *
                      std::pow(15. * c.meff * vc * vc / (16. * std::sqrt(c.reff) * ystar), 0.2);
    CHECK(c.kn == doctest::Approx(kn).epsilon(1e-14));
    const double critical = std::sqrt(4 * c.meff * c.kn);
    // the older form, whose limits are plain: pi / ln 0 = -0, pi / ln 1 = inf
    const double expected = critical * std::sqrt(1 / (1 + std::pow(pi / std::log(e), 2)));
    CHECK(std::isfinite(c.gamman));
    CHECK(c.gamman == doctest::Approx(expected).epsilon(1e-14));
    CHECK(c.gammat == c.gamman);
    CHECK(c.Fn == doctest::Approx(c.kn * 2e-5 + c.gamman * 0.3).epsilon(1e-14));
    // the same on lanes, lane by lane to the bit
    gd::contact<batch> b{};
    b.reff = c.reff;
    b.meff = c.meff;
    b.vn = c.vn;
    b.deltan = c.deltan;
    for (int a = 0; a < 3; ++a) gd::component(b.en, a) = batch(a == 0 ? 1.0 : 0.0);
    gd::hooke::coefficients<batch> kb;
    gd::hooke::each_coefficient([](const char*, batch& lanes, const double& v) { lanes = batch(v); }, kb, k);
    slot.apply(b, kb, static_cast<batch*>(nullptr));
    for (std::size_t lane = 0; lane < batch::size; ++lane) {
      CHECK(b.gamman.get(lane) == c.gamman);
      CHECK(b.Fn.get(lane) == c.Fn);
    }
  }
}

namespace {
// A normal slot sets every field it declares in `provides`: each starts as
// NaN and must come out finite (for an approaching and a separating contact).
template <class Slot>
void check_provides(const Slot& s, const gd::material_table& m) {
  const auto k = s.derive(m, 1, 1);
  for (const double vn : {-0.05, 0.03}) {
    auto c = pair_contact(2e-5);
    c.vn = vn;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    c.Fn = c.kn = c.kt = c.gamman = c.gammat = nan;
    s.apply(c, k, no_history);
    const gd::contact_fields p = Slot::provides;
    CAPTURE(Slot::name);
    CAPTURE(vn);
    if (p & gd::contact_field::Fn) CHECK(std::isfinite(c.Fn));
    if (p & gd::contact_field::kn) CHECK(std::isfinite(c.kn));
    if (p & gd::contact_field::kt) CHECK(std::isfinite(c.kt));
    if (p & gd::contact_field::gamman) CHECK(std::isfinite(c.gamman));
    if (p & gd::contact_field::gammat) CHECK(std::isfinite(c.gammat));
  }
}
}  // namespace

TEST_CASE("normal slots set every field they provide the other slots") {
  const gd::material_table m({{5e6, 0.2}}, {.restitution = 0.5, .friction = 0.5});
  check_provides(gd::hertz{}, m);
  check_provides(gd::hertz{{.tangential_damping = false}}, m);
  check_provides(gd::hooke{{.characteristic_velocity = 0.5}}, m);
  check_provides(gd::hooke{{.characteristic_velocity = 0.5, .kt_two_sevenths = true}}, m);
  static_assert(gd::hertz::provides == gd::contact_field::all && gd::hooke::provides == gd::contact_field::all);
  // what the paper's other slots read, as declared
  static_assert(gd::tangential_history<>::needs ==
                (gd::contact_field::Fn | gd::contact_field::kt | gd::contact_field::gammat));
  static_assert(gd::epsd::needs == (gd::contact_field::Fn | gd::contact_field::kn));
  static_assert(gd::epsd2::needs == (gd::contact_field::Fn | gd::contact_field::kt));
  // the hooke stiffness needs its speed, and says so naming the value
  CHECK_THROWS_WITH_AS(gd::hooke{}.derive(m, 1, 1),
                       doctest::Contains("hooke: characteristic velocity 0 m/s must be positive and finite"),
                       gd::configuration_error);
}
