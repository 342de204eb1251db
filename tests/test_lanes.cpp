// One kernel source for scalar and SIMD: the paper's contact stack evaluated
// on xsimd batches gives, lane by lane, exactly the scalar results, including
// lanes that take different branches (sticking, sliding, fully mobilised).
#include <doctest/doctest.h>

#include <array>
#include <cstring>

#include <graindem/graindem.hpp>

namespace gd = graindem;

namespace {

using batch = xsimd::batch<double>;
constexpr std::size_t W = batch::size;

template <class T, class K>
void fill(gd::contact<T, K>& c, std::size_t lane, double s) {
  // a family of contacts with different overlaps, slips and spins
  const double ri = 1e-3 * (1 + 0.1 * lane), rj = 1.2e-3, d = 1e-6 * (1 + 7 * lane);
  c.r = ri + rj - d;
  c.rinv = 1 / c.r;
  const double ny = 0.3 * s, nz = 0.1, nx = std::sqrt(1 - ny * ny - nz * nz);
  c.en = {nx, ny, nz};
  c.delta = {nx * c.r, ny * c.r, nz * c.r};
  c.deltan = d;
  c.radi = ri;
  c.radj = rj;
  c.reff = ri * rj / (ri + rj);
  c.mi = 1e-5 * (1 + lane);
  c.mj = 2e-5;
  c.meff = c.mi * c.mj / (c.mi + c.mj);
  c.omega_i = {10.0 * s, -50.0 * lane, 3};
  c.omega_j = {0, 20, -4.0 * lane};
  c.dt = 1e-6;
  gd::contact_kinematics(c, gd::vec3d{0.1 * s, -0.02 * lane, -0.05}, gd::vec3d{0, 0.3 * s, 0.01});
}

double lane_of(const batch& b, std::size_t k) {
  alignas(64) std::array<double, W> a{};
  b.store_aligned(a.data());
  return a[k];
}
batch make(const std::array<double, W>& v) { return batch::load_unaligned(v.data()); }

}  // namespace

TEST_CASE("slots on xsimd batches reproduce the scalar results lane by lane") {
  using law = gd::paper_law<gd::coulomb::total_force>;
  using spring = gd::paper_law<gd::coulomb::spring_only>;
  const gd::material_table m({{5e6, 0.2}}, {.restitution = 0.5, .friction = 0.3, .rolling_friction = 0.2,
                                            .rolling_damping = 0.5, .cohesion_energy_density = 800});
  auto run = [&](auto l) {
    using L = decltype(l);
    const auto k = L{}.derive(m, 1, 1);
    std::array<gd::contact<double>, W> scalar{};
    std::array<std::array<double, 6>, W> hs;
    for (std::size_t lane = 0; lane < W; ++lane) {
      fill(scalar[lane], lane, 1.0 + double(lane));
      // alternating: fresh, near the Coulomb limit, far beyond it
      hs[lane] = {0, 1e-7 * double(lane % 3), 0, 1e-8 * double(lane), 0, 0};
    }
    // gather the scalar inputs into one batch contact
    gd::contact<batch> c{};
    auto gather = [&](auto get) {
      std::array<double, W> v{};
      for (std::size_t lane = 0; lane < W; ++lane) v[lane] = get(scalar[lane]);
      return make(v);
    };
    c.r = gather([](auto& s) { return s.r; });
    c.rinv = gather([](auto& s) { return s.rinv; });
    c.deltan = gather([](auto& s) { return s.deltan; });
    c.radi = gather([](auto& s) { return s.radi; });
    c.radj = gather([](auto& s) { return s.radj; });
    c.reff = gather([](auto& s) { return s.reff; });
    c.mi = gather([](auto& s) { return s.mi; });
    c.mj = gather([](auto& s) { return s.mj; });
    c.meff = gather([](auto& s) { return s.meff; });
    c.vn = gather([](auto& s) { return s.vn; });
    c.cri = gather([](auto& s) { return s.cri; });
    c.crj = gather([](auto& s) { return s.crj; });
    c.dt = 1e-6;
    for (int a = 0; a < 3; ++a) {
      gd::component(c.en, a) = gather([&](auto& s) { return gd::component(s.en, a); });
      gd::component(c.delta, a) = gather([&](auto& s) { return gd::component(s.delta, a); });
      gd::component(c.vtr, a) = gather([&](auto& s) { return gd::component(s.vtr, a); });
      gd::component(c.wr, a) = gather([&](auto& s) { return gd::component(s.wr, a); });
      gd::component(c.omega_i, a) = gather([&](auto& s) { return gd::component(s.omega_i, a); });
      gd::component(c.omega_j, a) = gather([&](auto& s) { return gd::component(s.omega_j, a); });
    }
    const auto kb = gd::detail::broadcast_coefficients<L, batch>(k);
    std::array<batch, 6> hb;
    for (std::size_t q = 0; q < 6; ++q) {
      std::array<double, W> v{};
      for (std::size_t lane = 0; lane < W; ++lane) v[lane] = hs[lane][q];
      hb[q] = make(v);
    }
    const L law_instance{};
    law_instance.apply(c, kb, hb.data());
    for (std::size_t lane = 0; lane < W; ++lane) {
      law_instance.apply(scalar[lane], k, hs[lane].data());
      for (int a = 0; a < 3; ++a) {
        CHECK(lane_of(gd::component(c.force_i, a), lane) == gd::component(scalar[lane].force_i, a));
        CHECK(lane_of(gd::component(c.torque_i, a), lane) == gd::component(scalar[lane].torque_i, a));
        CHECK(lane_of(gd::component(c.torque_j, a), lane) == gd::component(scalar[lane].torque_j, a));
      }
      for (std::size_t q = 0; q < 6; ++q) CHECK(lane_of(hb[q], lane) == hs[lane][q]);
    }
  };
  run(law{});
  run(spring{});
}
