#pragma once
// A plane wall perpendicular to a coordinate axis (LIGGGHTS `fix wall/gran
// primitive type T xplane|yplane|zplane`). The plane is two-sided: a particle
// on either side touches it when its centre is within one radius. The wall
// has its own contact law (cohesion or rolling act at the wall only if the
// wall's law has them), its own material type, and a history record for each
// particle near it, cleared on any step the particle does not touch it.
//
// The forces are evaluated a SIMD batch of touching particles at a time with
// the same slot code as the pair loops; each particle has at most one contact
// with a wall, so the results equal those of a scalar loop exactly.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <xsimd/xsimd.hpp>

#include <graindem/boundary/external_hooks.hpp>
#include <graindem/boundary/force_context.hpp>
#include <graindem/contact/contact_builder.hpp>
#include <graindem/contact/contact_law.hpp>
#include <graindem/contact/kinematics.hpp>
#include <graindem/contact/law_coefficients.hpp>
#include <graindem/core/archive.hpp>
#include <graindem/core/error.hpp>
#include <graindem/core/gather.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/material/material_table.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

enum class axis : int { x = 0, y = 1, z = 2 };

template <class Law>
class plane_wall {
  static_assert(contact_law_type<Law>,
                "[graindem] plane_wall<Law>: Law must be a graindem::contact_law<...>, the wall's own model list");

 public:
  using law_type = Law;
  static constexpr std::size_t history_size = Law::history_size;
  static constexpr external_hooks hooks{
      .ranges = true, .range_setup = true, .near_list = true, .carried_history = true, .checkpointed = true};

  struct params {
    graindem::axis normal = graindem::axis::z;  // the wall is the plane {x_normal = position}
    double position = 0.0;
    int type = 1;                               // material type of the wall
    Law law{};
  };

  plane_wall() = default;
  explicit plane_wall(params p) : p_(std::move(p)) {
    if (!std::isfinite(p_.position))
      throw configuration_error(message("plane wall position ", p_.position, " must be finite"));
  }

  const params& parameters() const { return p_; }
  int axis_index() const { return static_cast<int>(p_.normal); }

  // Lists the particles within reach of the wall, distance <= R + skin (one
  // outside it has moved less than skin/2 since, so it cannot touch the wall
  // before the next rebuild), and hands each its history record back by id.
  void rebuild(particles& p, const material_table& m, double skin) {
    m.check_range(p_.type);
    set_reach(p, m);
    if (parked_) return rebuild_from_parked(p, skin);
    std::vector<std::pair<std::int64_t, std::size_t>> old(near_id_.size());
    for (std::size_t e = 0; e < near_id_.size(); ++e) old[e] = {near_id_[e], e};
    std::sort(old.begin(), old.end());
    const std::array<aligned_vector<double>, history_size> old_hist = hist_;
    list_near(p, skin);
    if constexpr (history_size > 0)
      for (std::size_t e = 0; e < near_.size(); ++e) {
        const auto it = std::lower_bound(old.begin(), old.end(), std::pair{near_id_[e], std::size_t(0)});
        if (it == old.end() || it->first != near_id_[e]) continue;
        for (std::size_t c = 0; c < history_size; ++c) hist_[c][e] = old_hist[c][it->second];
      }
  }

  // The simulation's index of this wall among its external interactions
  // (names the attached field park_history writes).
  void attach(particles&, std::size_t k) { index_ = k; }
  void set_index(std::size_t k) { index_ = k; }

  // Writes each near particle's history with this wall onto the particle
  // itself (an attached field, zero for the others), so it travels with the
  // particle when the particles are reordered, removed or sent to another
  // process; the next rebuild reads it back from there. Until then the wall
  // must not add forces. Only distributed runs use it: the field costs
  // history_size values per particle.
  void park_history(particles& p) {
    if constexpr (history_size > 0) {
      if (parked_) return;
      const std::string name = "plane_wall." + std::to_string(index_) + ".history";
      std::ptrdiff_t h = p.find_attached(name);
      if (h < 0) h = std::ptrdiff_t(p.attach(name, history_size));
      double* v = p.attached(std::size_t(h));
      std::fill(v, v + p.size() * history_size, 0.0);
      // by id: the near list's indices are stale after particles were removed
      // or reordered since the wall's rebuild (a checkpoint with a rebuild pending)
      for (std::size_t e = 0; e < near_id_.size(); ++e) {
        const std::ptrdiff_t i = p.index_of(near_id_[e]);
        if (i < 0) continue;
        for (std::size_t c = 0; c < history_size; ++c) v[std::size_t(i) * history_size + c] = hist_[c][e];
      }
      parked_ = true;
    }
  }

  // The parked copy is not needed (the particles were only written out):
  // the wall goes on with its own near list.
  void unpark_history() { parked_ = false; }
  bool parked() const { return parked_; }

  // Adds the wall's forces; returns the number of particles touching it.
  std::size_t add_forces(force_context& ctx) {
    const int nthreads = thread_count_for(ctx.threads, near_.size());
    begin_ranges(ctx, nthreads);
    split_among_threads(nthreads, near_.size(),
                        [&](std::size_t e0, std::size_t e1, int t) { add_entries(ctx, e0, e1, t); });
    end_ranges();
    return touching_;
  }

  // The same a range of particles at a time (range_external): the near list
  // is in particle order, so a range of particles is a range of entries.
  void begin_ranges(force_context& ctx, int threads) {
    // the wall's law with each particle type (a few derivations a step, so
    // a changed material table or law needs no notice)
    const int n = ctx.materials.type_count();
    by_type_.resize(std::size_t(n));
    for (int t = 1; t <= n; ++t) by_type_[std::size_t(t - 1)] = p_.law.derive(ctx.materials, t, p_.type);
    // (near lists restored from a checkpoint: the reach they were listed with, measured once)
    if constexpr (Law::beyond_contact)
      if (!reach_known_) set_reach(ctx.p, ctx.materials);
    contacts_.resize(std::size_t(threads));
    touching_by_thread_.assign(std::size_t(threads), 0);
  }
  void add_forces_range(force_context& ctx, std::size_t begin, std::size_t end, int t) {
    const auto e0 = std::lower_bound(near_.begin(), near_.end(), begin);
    const auto e1 = std::lower_bound(e0, near_.end(), end);
    add_entries(ctx, std::size_t(e0 - near_.begin()), std::size_t(e1 - near_.begin()), t);
  }
  void end_ranges() {
    touching_ = 0;
    for (std::size_t n : touching_by_thread_) touching_ += n;
    // the spare record took the unused lanes of each thread's last batch:
    // cleared, so the state (and a checkpoint of it) is the same for any split
    for (auto& h : hist_)
      if (!h.empty()) h.back() = 0.0;
  }

  const std::vector<std::uint32_t>& near_particles() const { return near_; }
  std::size_t touching() const { return touching_; }

  // The near list and its history, for checkpoints (particle indices are
  // those of the restored storage, which keeps the order it was saved in).
  template <archive_writer W>
  void save_state(W& w) const {
    w.tag("plane_wall");
    w.put(p_.position);
    w.put(std::int32_t(p_.normal));
    w.put_array(near_);
    w.put_array(near_id_);
    for (const auto& h : hist_) w.put_array(h);
  }
  // `list_current`: false when particles were added or removed since the
  // last rebuild (the near list is then rebuilt, by id, before it is used).
  template <archive_reader R>
  void load_state(R& r, const particles& p, bool list_current) {
    r.expect_tag("plane_wall");
    const double pos = r.template get<double>("wall position");
    const auto nrm = r.template get<std::int32_t>("wall normal");
    if (pos != p_.position || nrm != std::int32_t(p_.normal))
      r.fail(detail::concat("the file's wall is at ", "xyz"[std::clamp(nrm, 0, 2)], " = ", pos,
                            ", this simulation's at ", "xyz"[axis_index()], " = ", p_.position));
    r.get_array(near_, "wall near list");
    r.get_array(near_id_, "wall near ids");
    if (near_id_.size() != near_.size()) r.fail("wall near list and ids differ in length");
    for (std::size_t e = 0; list_current && e < near_.size(); ++e)
      if (near_[e] >= p.size() || p.id()[near_[e]] != near_id_[e]) r.fail("wall near list does not match the particles");
    for (auto& h : hist_) {
      r.get_array(h, "wall history");
      if (h.size() != near_.size() + 1 && !(h.empty() && near_.empty())) r.fail("wall history does not match its near list");
    }
  }
  // The history record of particle `id` with this wall, if it is near it.
  // (Not while parked: see park_history.)
  std::optional<std::array<double, history_size>> record(std::int64_t id) const {
    for (std::size_t e = 0; e < near_id_.size(); ++e)
      if (near_id_[e] == id) {
        std::array<double, history_size> r{};
        for (std::size_t c = 0; c < history_size; ++c) r[c] = hist_[c][e];
        return r;
      }
    return std::nullopt;
  }

 private:
  params p_{};
  std::vector<typename Law::template coefficients<double>> by_type_;  // with particles of type t: [t - 1]
  std::vector<std::uint32_t> near_;
  std::vector<std::int64_t> near_id_;
  std::array<aligned_vector<double>, history_size> hist_;
  std::vector<std::vector<std::uint32_t>> contacts_;  // per thread: near entries touching the wall
  std::vector<std::size_t> touching_by_thread_;
  std::size_t touching_ = 0;
  std::size_t index_ = 0;
  bool parked_ = false;
  double reach_ = 0.0;  // how far beyond touching the wall's law may act (its largest reach)
  bool reach_known_ = false;

  void set_reach(const particles& p, const material_table& m) {
    reach_ = 0.0;
    if constexpr (Law::beyond_contact) {
      const auto radii = p.radius_range();
      for (int t = 1; t <= m.type_count(); ++t)
        reach_ = std::max(reach_, p_.law.reach(p_.law.derive(m, t, p_.type), radii));
    }
    reach_known_ = true;
  }

  // The particles within R + skin of the wall, with zero history (+ 1 slot:
  // the one unused lanes write to).
  // The forces of near entries [e0, e1) (thread t's buffers): which touch
  // the wall (the others' history is cleared), then those a SIMD batch at a
  // time. Each lane is a different particle, so the split does not matter.
  void add_entries(force_context& ctx, std::size_t e0, std::size_t e1, int t) {
    using B = xsimd::batch<double>;
    using I = xsimd::batch<std::int64_t, typename B::arch_type>;
    constexpr std::size_t W = B::size;
    constexpr std::size_t H = history_size;
    particles& p = ctx.p;
    const int a = axis_index();
    const double* xa = p[static_cast<field>(a)];
    const double* rad = p[field::radius];
    const double wall = p_.position;
    std::vector<std::uint32_t>& contacts = contacts_[std::size_t(t)];
    contacts.clear();
    for (std::size_t q = e0; q < e1; ++q) {
      const std::size_t i = near_[q];
      const double pos = xa[i];
      // the gap exactly as LIGGGHTS' primitive wall resolves it
      const double gap = pos > wall ? pos - wall - rad[i] : wall - pos - rad[i];
      // (a law acting beyond touching is evaluated within its reach and decides there)
      if (gap <= reach_) contacts.push_back(std::uint32_t(q));
      else for (std::size_t c = 0; c < H; ++c) hist_[c][q] = 0.0;
    }
    touching_by_thread_[std::size_t(t)] = contacts.size();

    const std::int64_t spare = std::int64_t(near_.size());
    const bool one_type = by_type_.size() == 1;
    const auto one = one_type ? detail::broadcast_coefficients<Law, B>(by_type_[0]) : typename Law::template coefficients<B>{};
    for (std::size_t c0 = 0; c0 < contacts.size(); c0 += W) {
      const std::size_t used = std::min(W, contacts.size() - c0);
      alignas(storage_alignment) std::array<std::int64_t, W> ke{}, ks{}, ki{};
      for (std::size_t l = 0; l < W; ++l) {
        const std::uint32_t e = contacts[c0 + std::min(l, used - 1)];
        ke[l] = e;
        ks[l] = l < used ? std::int64_t(e) : spare;
        ki[l] = near_[e];
      }
      const I ii = I::load_aligned(ki.data()), e = I::load_aligned(ke.data()), store = I::load_aligned(ks.data());
      auto g = [&](field f) { return detail::gather<B>(p[f], ii); };
      const B pos = g(static_cast<field>(a)), ri = g(field::radius), mi = g(field::mass);
      const B wall_b(wall);
      const B gap = lanes::select(pos > wall_b, pos - wall_b - ri, wall_b - pos - ri);
      const B deltan = -gap;
      const B zero(0.0);
      const B along = -(wall_b - pos);
      const body_motion<B> at_rest{zero, zero, zero, zero, zero, zero};
      contact<B, particle_wall> c;
      build_contact(c, vec3<B>{a == 0 ? along : zero, a == 1 ? along : zero, a == 2 ? along : zero}, ri - deltan,
                    deltan, ri, zero, mi, zero, mi,
                    body_motion<B>{g(field::vx), g(field::vy), g(field::vz), g(field::wx), g(field::wy), g(field::wz)},
                    at_rest, ctx.dt, ctx.update_history);
      std::array<B, H == 0 ? 1 : H> h{};
      for (std::size_t q = 0; q < H; ++q) h[q] = detail::gather<B>(hist_[q].data(), e);
      const auto k = one_type ? one : detail::gather_coefficients<Law, B>([&](std::size_t l) -> const auto& {
        return by_type_[std::size_t(p.type()[ki[l]] - 1)];
      });
      p_.law.apply(c, k, h.data());
      for (std::size_t q = 0; q < H; ++q) detail::scatter(h[q], hist_[q].data(), store);
      // each lane is a different particle: add the results lane by lane
      const B* out[6] = {&c.force_i.x, &c.force_i.y, &c.force_i.z, &c.torque_i.x, &c.torque_i.y, &c.torque_i.z};
      const field targets[6] = {field::fx, field::fy, field::fz, field::tx, field::ty, field::tz};
      for (int q = 0; q < 6; ++q) {
        alignas(storage_alignment) std::array<double, W> vals;
        out[q]->store_aligned(vals.data());
        double* f = p[targets[q]];
        for (std::size_t l = 0; l < used; ++l) f[ki[l]] += vals[l];
      }
    }
  }

  void list_near(const particles& p, double skin) {
    near_.clear();
    near_id_.clear();
    const double* xa = p[static_cast<field>(axis_index())];
    const double* rad = p[field::radius];
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::fabs(xa[i] - p_.position) <= rad[i] + reach_ + skin) {
        near_.push_back(static_cast<std::uint32_t>(i));
        near_id_.push_back(p.id()[i]);
      }
    for (auto& h : hist_) h.assign(near_.size() + 1, 0.0);
  }

  void rebuild_from_parked(particles& p, double skin) {
    const std::string name = "plane_wall." + std::to_string(index_) + ".history";
    const std::ptrdiff_t h = p.find_attached(name);
    list_near(p, skin);
    if (h >= 0) {
      const double* v = p.attached(std::size_t(h));
      for (std::size_t e = 0; e < near_.size(); ++e)
        for (std::size_t c = 0; c < history_size; ++c) hist_[c][e] = v[near_[e] * history_size + c];
    }
    parked_ = false;
  }
};

// Any number of plane walls sharing one contact law, chosen at run time (as a
// program reading a LIGGGHTS script does). Forces are added wall by wall in
// the order given.
template <class Law>
class plane_walls {
 public:
  static constexpr external_hooks hooks = plane_wall<Law>::hooks;

  plane_walls() = default;
  explicit plane_walls(std::vector<plane_wall<Law>> walls) : walls_(std::move(walls)) {}

  void rebuild(particles& p, const material_table& m, double skin) {
    for (auto& w : walls_) w.rebuild(p, m, skin);
  }
  void attach(particles&, std::size_t k) {
    for (std::size_t w = 0; w < walls_.size(); ++w) walls_[w].set_index(1000 * (k + 1) + w);
  }
  void park_history(particles& p) {
    for (auto& w : walls_) w.park_history(p);
  }
  void unpark_history() {
    for (auto& w : walls_) w.unpark_history();
  }
  bool parked() const {
    for (const auto& w : walls_)
      if (w.parked()) return true;
    return false;
  }
  std::size_t add_forces(force_context& ctx) {
    std::size_t n = 0;
    for (auto& w : walls_) n += w.add_forces(ctx);
    return n;
  }
  void begin_ranges(force_context& ctx, int threads) {
    for (auto& w : walls_) w.begin_ranges(ctx, threads);
  }
  void add_forces_range(force_context& ctx, std::size_t begin, std::size_t end, int t) {
    for (auto& w : walls_) w.add_forces_range(ctx, begin, end, t);
  }
  void end_ranges() {
    for (auto& w : walls_) w.end_ranges();
  }
  std::size_t size() const { return walls_.size(); }
  const plane_wall<Law>& operator[](std::size_t k) const { return walls_[k]; }

  template <archive_writer W>
  void save_state(W& w) const {
    w.put(std::uint64_t(walls_.size()));
    for (const auto& x : walls_) x.save_state(w);
  }
  template <archive_reader R>
  void load_state(R& r, const particles& p, bool list_current) {
    const auto n = r.template get<std::uint64_t>("wall count");
    if (n != walls_.size()) r.fail(detail::concat("the file has ", n, " walls, this simulation ", walls_.size()));
    for (auto& x : walls_) x.load_state(r, p, list_current);
  }

 private:
  std::vector<plane_wall<Law>> walls_;
};

}  // namespace graindem
