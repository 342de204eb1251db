#pragma once
// Particle storage as a structure of arrays. Each per-particle quantity lives
// in its own aligned array whose length is padded to a multiple of
// particles::pad, so SIMD loops over whole registers never need a scalar tail.
// Padding entries are inert (radius 1, mass 1, zero everywhere else) and are
// never part of a neighbour list.
//
// Particles are identified by a stable id, which survives reordering, removal
// of others, and file round trips; the storage index does not. Components that
// keep their own per-particle data (wall contact history, sensors) register it
// as an attached field, which is permuted and compacted together with the
// built-in fields, so nothing can fall out of step with the particle it
// belongs to.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <graindem/core/aligned_vector.hpp>
#include <graindem/core/archive.hpp>
#include <graindem/core/error.hpp>
#include <graindem/core/parallel.hpp>
#include <graindem/core/vec3.hpp>

namespace graindem {

enum class field : std::size_t {
  x, y, z,        // position [m]
  vx, vy, vz,     // velocity [m/s]
  wx, wy, wz,     // angular velocity [rad/s]
  fx, fy, fz,     // force [N], the net force of the last force evaluation
  tx, ty, tz,     // torque [N m]
  radius,         // [m]
  mass,           // [kg]
  count_
};
inline constexpr std::size_t field_count = static_cast<std::size_t>(field::count_);

// How the integrator treats a particle.
enum class motion : std::uint8_t {
  integrated = 0,  // Newton's equations, advanced by the integrator
  driven = 1,      // position and velocity prescribed (frozen, piston, tapping floor);
                   // behaves as infinitely massive in its contacts
  held = 2,        // left out of the integration, as LIGGGHTS leaves a particle outside
                   // every `fix nve/sphere` group: keeps its position, velocity and spin
                   // (stale ones included), feels forces, keeps its own mass in contacts
};

// One particle, as passed in and out of the storage.
struct particle {
  std::int64_t id = -1;  // -1: assign the next free id
  int type = 1;          // material type, 1-based as in LAMMPS/LIGGGHTS
  double radius = 0;
  double mass = 0;
  vec3d position{};
  vec3d velocity{};
  vec3d angular_velocity{};
  std::uint32_t groups = 0;
};

// Mass of a homogeneous sphere, evaluated in the same order as LIGGGHTS so
// that beds created from a density reproduce LIGGGHTS masses bit for bit.
inline double sphere_mass(double radius, double density) {
  return 4.0 * 3.14159265358979323846 / 3.0 * radius * radius * radius * density;
}

// Moment of inertia of a solid sphere. Computed, not stored, so it can never
// disagree with the mass and radius it derives from.
inline double sphere_inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

class particles {
 public:
  static constexpr std::size_t pad = 8;

  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  std::size_t padded_size() const { return round_up(n_); }

  void reserve(std::size_t n) {
    const std::size_t p = round_up(n);
    for (auto& f : fields_) f.reserve(p);
    type_.reserve(p);
    id_.reserve(p);
    groups_.reserve(p);
    motion_.reserve(p);
  }

  // Throws configuration_error naming what makes `p` unusable (add's check).
  static void validate(const particle& p) { check(p); }
  // The id the next particle added without one gets.
  std::int64_t next_id() const { return next_id_; }
  // Makes ids below `next` taken, as when other processes of a distributed
  // run have added particles with them.
  void reserve_ids_below(std::int64_t next) { next_id_ = std::max(next_id_, next); }

  // Adds a particle after checking it; returns its storage index.
  std::size_t add(particle p) {
    if (p.id < -1)
      throw configuration_error(message("particle id ", p.id, " is negative"));
    if (p.id == -1) p.id = next_id_;
    check(p);
    ensure_index();
    if (index_.count(p.id))
      throw configuration_error(message("particle id ", p.id, " is used twice"));
    const std::size_t i = n_;
    resize(n_ + 1);
    set(i, p);
    index_.emplace(p.id, i);
    next_id_ = std::max(next_id_, p.id + 1);
    return i;
  }

  particle get(std::size_t i) const {
    particle p;
    p.id = id_[i];
    p.type = type_[i];
    p.radius = (*this)[field::radius][i];
    p.mass = (*this)[field::mass][i];
    p.position = position(i);
    p.velocity = velocity(i);
    p.angular_velocity = angular_velocity(i);
    p.groups = groups_[i];
    return p;
  }

  // ---- flat records, for moving particles between processes ----------------
  // A particle's every value as doubles: the fields, type, id, groups,
  // motion and the attached fields, so a particle can leave one storage and
  // join another with the same attached fields unchanged, bit for bit.
  std::size_t record_size() const {
    std::size_t n = field_count + 4;
    for (const auto& a : attached_) n += a.components;
    return n;
  }
  void pack(std::size_t i, double* out) const {
    for (std::size_t f = 0; f < field_count; ++f) *out++ = fields_[f][i];
    *out++ = double(type_[i]);
    *out++ = std::bit_cast<double>(id_[i]);
    *out++ = double(groups_[i]);
    *out++ = double(static_cast<std::uint8_t>(motion_[i]));
    for (const auto& a : attached_)
      for (std::size_t c = 0; c < a.components; ++c) *out++ = a.values[i * a.components + c];
  }
  // Appends a particle packed by a storage with the same attached fields;
  // returns its index. Its id must be new to this storage.
  std::size_t append_packed(const double* in) {
    const std::size_t i = n_;
    const std::int64_t id = std::bit_cast<std::int64_t>(in[field_count + 1]);
    ensure_index();
    if (index_.count(id))
      throw configuration_error(message("particle id ", id, " arrives twice"));
    resize(n_ + 1);
    for (std::size_t f = 0; f < field_count; ++f) fields_[f][i] = *in++;
    type_[i] = int(*in++);
    id_[i] = std::bit_cast<std::int64_t>(*in++);
    groups_[i] = std::uint32_t(*in++);
    motion_[i] = static_cast<motion>(std::uint8_t(*in++));
    for (auto& a : attached_)
      for (std::size_t c = 0; c < a.components; ++c) a.values[i * a.components + c] = *in++;
    index_.emplace(id, i);
    next_id_ = std::max(next_id_, id + 1);
    return i;
  }
  // Keeps the first n particles.
  void truncate(std::size_t n) {
    if (n >= n_) return;
    resize(n);
    drop_index();
  }

  // Raw arrays: size() valid entries followed by padding up to padded_size().
  double* operator[](field f) { return fields_[static_cast<std::size_t>(f)].data(); }
  const double* operator[](field f) const { return fields_[static_cast<std::size_t>(f)].data(); }
  std::span<double> values(field f) { return {(*this)[f], n_}; }
  std::span<const double> values(field f) const { return {(*this)[f], n_}; }

  const int* type() const { return type_.data(); }
  int* type() { return type_.data(); }
  const std::int64_t* id() const { return id_.data(); }
  std::uint32_t* groups() { return groups_.data(); }
  const std::uint32_t* groups() const { return groups_.data(); }
  const motion* motion_of() const { return motion_.data(); }
  void set_motion(std::size_t i, motion m) { motion_[i] = m; }
  bool driven(std::size_t i) const { return motion_[i] == motion::driven; }
  bool integrated(std::size_t i) const { return motion_[i] == motion::integrated; }

  vec3d position(std::size_t i) const { return get3(field::x, i); }
  vec3d velocity(std::size_t i) const { return get3(field::vx, i); }
  vec3d angular_velocity(std::size_t i) const { return get3(field::wx, i); }
  vec3d force(std::size_t i) const { return get3(field::fx, i); }
  vec3d torque(std::size_t i) const { return get3(field::tx, i); }
  void set_position(std::size_t i, const vec3d& v) { set3(field::x, i, v); }
  void set_velocity(std::size_t i, const vec3d& v) { set3(field::vx, i, v); }
  void set_angular_velocity(std::size_t i, const vec3d& v) { set3(field::wx, i, v); }
  // Forces are the integrator's to set; this is for data read from elsewhere (a dump).
  void set_force(std::size_t i, const vec3d& v) { set3(field::fx, i, v); }
  double radius(std::size_t i) const { return (*this)[field::radius][i]; }
  double mass(std::size_t i) const { return (*this)[field::mass][i]; }

  // Index of the particle with this id, if present.
  std::ptrdiff_t index_of(std::int64_t id) const {
    ensure_index();
    auto it = index_.find(id);
    return it == index_.end() ? -1 : static_cast<std::ptrdiff_t>(it->second);
  }

  // ---- attached per-particle data ------------------------------------------
  // A named block of `components` doubles per particle (row i holds particle
  // i's values), moved together with the particle. Returns a handle.
  std::size_t attach(std::string name, std::size_t components) {
    for (std::size_t h = 0; h < attached_.size(); ++h)
      if (attached_[h].name == name)
        throw configuration_error(message("attached field '", name, "' exists already"));
    attached_.push_back({std::move(name), components, {}});
    attached_.back().values.assign(round_up(n_) * components, 0.0);
    return attached_.size() - 1;
  }
  double* attached(std::size_t handle) { return attached_.at(handle).values.data(); }
  const double* attached(std::size_t handle) const { return attached_.at(handle).values.data(); }
  std::size_t attached_components(std::size_t handle) const { return attached_.at(handle).components; }
  std::ptrdiff_t find_attached(const std::string& name) const {
    for (std::size_t h = 0; h < attached_.size(); ++h)
      if (attached_[h].name == name) return static_cast<std::ptrdiff_t>(h);
    return -1;
  }

  // ---- named groups ---------------------------------------------------------
  // A group is one bit of the per-particle group mask; up to 32 exist.
  std::uint32_t define_group(const std::string& name) {
    if (auto m = group_mask(name)) return m;
    for (std::size_t b = 0; b < group_names_.size(); ++b)
      if (group_names_[b].empty()) {
        group_names_[b] = name;
        return std::uint32_t{1} << b;
      }
    throw configuration_error(message("cannot define group '", name,
                                              "': all 32 group bits are in use"));
  }
  // The bit of a defined group, 0 if no group has this name.
  std::uint32_t group_mask(const std::string& name) const {
    for (std::size_t b = 0; b < group_names_.size(); ++b)
      if (!name.empty() && group_names_[b] == name) return std::uint32_t{1} << b;
    return 0;
  }
  // Adds every particle for which pred(index) holds to the group; returns how many.
  template <class Pred>
  std::size_t add_to_group(std::uint32_t mask, Pred pred) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < n_; ++i)
      if (pred(i)) {
        groups_[i] |= mask;
        ++n;
      }
    return n;
  }
  std::vector<std::size_t> members(std::uint32_t mask) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < n_; ++i)
      if (groups_[i] & mask) out.push_back(i);
    return out;
  }

  // ---- structural changes ---------------------------------------------------
  // Reorders storage so that new index k holds old particle order[k].
  // The fields are independent of one another: `threads` permute them side by side.
  void permute(const std::vector<std::size_t>& order, int threads = 1) {
    if (order.size() != n_)
      throw configuration_error(message("permutation of ", order.size(),
                                                " entries for ", n_, " particles"));
    const long nf = long(fields_.size());
    GRAINDEM_OMP(parallel for num_threads(thread_count(threads)) schedule(dynamic, 1))
    for (long f = 0; f < nf; ++f) permute_array(fields_[std::size_t(f)], order, 1);
    permute_array(type_, order, 1);
    permute_array(id_, order, 1);
    permute_array(groups_, order, 1);
    permute_array(motion_, order, 1);
    for (auto& a : attached_) permute_array(a.values, order, a.components);
    drop_index();
  }

  // Removes every particle for which pred(index) is true, keeping the order of
  // the rest; returns the removed particles so the caller can report them.
  template <class Pred>
  std::vector<particle> remove_if(Pred pred) {
    std::vector<particle> removed;
    std::vector<std::size_t> keep;
    keep.reserve(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      if (pred(i)) removed.push_back(get(i));
      else keep.push_back(i);
    }
    if (removed.empty()) return removed;
    const std::size_t n_new = keep.size();
    for (auto& f : fields_) compact_array(f, keep, 1);
    compact_array(type_, keep, 1);
    compact_array(id_, keep, 1);
    compact_array(groups_, keep, 1);
    compact_array(motion_, keep, 1);
    for (auto& a : attached_) compact_array(a.values, keep, a.components);
    n_ = n_new;
    resize(n_new);
    drop_index();
    return removed;
  }

  void zero_forces() {
    const std::size_t np = padded_size();
    for (field f : {field::fx, field::fy, field::fz, field::tx, field::ty, field::tz})
      std::fill_n((*this)[f], np, 0.0);
  }

  // Every array (padding included), the attached fields, the group names and
  // the next free id: a restored storage is indistinguishable from this one.
  template <archive_writer W>
  void save_state(W& w) const {
    w.tag("particles");
    w.put(std::uint64_t(n_));
    w.put(next_id_);
    for (const auto& f : fields_) w.put_array(f);
    w.put_array(type_);
    w.put_array(id_);
    w.put_array(groups_);
    w.put_array(motion_);
    w.put(std::uint64_t(attached_.size()));
    for (const auto& a : attached_) {
      w.put_string(a.name);
      w.put(std::uint64_t(a.components));
      w.put_array(a.values);
    }
    for (const auto& g : group_names_) w.put_string(g);
  }
  template <archive_reader R>
  void load_state(R& r) {
    r.expect_tag("particles");
    const auto n = r.template get<std::uint64_t>("particle count");
    next_id_ = r.template get<std::int64_t>("next particle id");
    const std::size_t p = round_up(std::size_t(n));
    auto check = [&](std::size_t size, std::size_t per, const char* what) {
      if (size != p * per) r.fail(detail::concat(what, " has ", size, " entries, expected ", p * per));
    };
    for (auto& f : fields_) {
      r.get_array(f, "particle field");
      check(f.size(), 1, "a particle field");
    }
    r.get_array(type_, "particle types");
    check(type_.size(), 1, "the type array");
    r.get_array(id_, "particle ids");
    check(id_.size(), 1, "the id array");
    r.get_array(groups_, "particle groups");
    check(groups_.size(), 1, "the group array");
    r.get_array(motion_, "particle motion flags");
    check(motion_.size(), 1, "the motion array");
    const auto na = r.template get<std::uint64_t>("attached field count");
    if (na > 1024) r.fail(detail::concat(na, " attached fields is not plausible"));
    attached_.clear();
    for (std::uint64_t k = 0; k < na; ++k) {
      attached_field a;
      a.name = r.get_string("attached field name");
      a.components = std::size_t(r.template get<std::uint64_t>("attached field components"));
      r.get_array(a.values, "attached field values");
      check(a.values.size(), a.components, "an attached field");
      attached_.push_back(std::move(a));
    }
    for (auto& g : group_names_) g = r.get_string("group name");
    n_ = std::size_t(n);
    drop_index();
    for (std::size_t i = 0; i < n_; ++i) {
      if (id_[i] < 0 || id_[i] >= next_id_) r.fail(detail::concat("particle id ", id_[i], " is out of range"));
      if (!(radius(i) > 0) || !(mass(i) > 0) || type_[i] < 1)
        r.fail(detail::concat("particle ", id_[i], " has radius ", radius(i), ", mass ", mass(i), ", type ", type_[i]));
      if (static_cast<std::uint8_t>(motion_[i]) > 2) r.fail(detail::concat("particle ", id_[i], " has an unknown motion flag"));
    }
    ensure_index();
    if (index_.size() != n_) r.fail("particle ids are not unique");
  }

  double max_radius() const {
    double r = 0;
    for (std::size_t i = 0; i < n_; ++i) r = std::max(r, radius(i));
    return r;
  }
  // The smallest and the largest radius ({0, 0} without particles).
  std::pair<double, double> radius_range() const {
    double lo = n_ > 0 ? radius(0) : 0.0, hi = lo;
    for (std::size_t i = 0; i < n_; ++i) {
      lo = std::min(lo, radius(i));
      hi = std::max(hi, radius(i));
    }
    return {lo, hi};
  }

 private:
  struct attached_field {
    std::string name;
    std::size_t components;
    aligned_vector<double> values;
  };

  static std::size_t round_up(std::size_t n) { return (n + pad - 1) / pad * pad; }

  static void check(const particle& p) {
    auto finite3 = [](const vec3d& v) {
      return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    if (!(p.radius > 0) || !std::isfinite(p.radius))
      throw configuration_error(message("particle ", p.id, ": radius ", p.radius,
                                                " must be positive and finite"));
    if (!(p.mass > 0) || !std::isfinite(p.mass))
      throw configuration_error(message("particle ", p.id, ": mass ", p.mass,
                                                " must be positive and finite"));
    if (p.type < 1)
      throw configuration_error(message("particle ", p.id, ": type ", p.type,
                                                " must be 1 or more (types are 1-based)"));
    if (!finite3(p.position) || !finite3(p.velocity) || !finite3(p.angular_velocity))
      throw configuration_error(message(
          "particle ", p.id, ": position, velocity and angular velocity must be finite"));
  }

  // Grows or shrinks every array to the padded length of n, with inert padding.
  void resize(std::size_t n) {
    const std::size_t p = round_up(n);
    for (std::size_t f = 0; f < field_count; ++f) {
      const double fill = (f == static_cast<std::size_t>(field::radius) ||
                           f == static_cast<std::size_t>(field::mass)) ? 1.0 : 0.0;
      fields_[f].resize(p, fill);
      std::fill(fields_[f].begin() + static_cast<std::ptrdiff_t>(n), fields_[f].end(), fill);
    }
    type_.resize(p, 1);
    id_.resize(p, -1);
    groups_.resize(p, 0);
    motion_.resize(p, motion::driven);
    std::fill(motion_.begin() + static_cast<std::ptrdiff_t>(n), motion_.end(), motion::driven);
    for (auto& a : attached_) {
      a.values.resize(p * a.components, 0.0);
      std::fill(a.values.begin() + static_cast<std::ptrdiff_t>(n * a.components), a.values.end(), 0.0);
    }
    n_ = n;
  }

  void set(std::size_t i, const particle& p) {
    id_[i] = p.id;
    type_[i] = p.type;
    groups_[i] = p.groups;
    motion_[i] = motion::integrated;
    (*this)[field::radius][i] = p.radius;
    (*this)[field::mass][i] = p.mass;
    set3(field::x, i, p.position);
    set3(field::vx, i, p.velocity);
    set3(field::wx, i, p.angular_velocity);
    set3(field::fx, i, {});
    set3(field::tx, i, {});
  }

  vec3d get3(field f, std::size_t i) const {
    const std::size_t b = static_cast<std::size_t>(f);
    return {fields_[b][i], fields_[b + 1][i], fields_[b + 2][i]};
  }
  void set3(field f, std::size_t i, const vec3d& v) {
    const std::size_t b = static_cast<std::size_t>(f);
    fields_[b][i] = v.x;
    fields_[b + 1][i] = v.y;
    fields_[b + 2][i] = v.z;
  }

  template <class V>
  static void permute_array(V& a, const std::vector<std::size_t>& order, std::size_t comps) {
    V out(a.size(), typename V::value_type{});
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::size_t c = 0; c < comps; ++c) out[k * comps + c] = a[order[k] * comps + c];
    for (std::size_t k = order.size() * comps; k < a.size(); ++k) out[k] = a[k];
    a.swap(out);
  }
  template <class V>
  static void compact_array(V& a, const std::vector<std::size_t>& keep, std::size_t comps) {
    for (std::size_t k = 0; k < keep.size(); ++k)
      for (std::size_t c = 0; c < comps; ++c) a[k * comps + c] = a[keep[k] * comps + c];
  }

  // The id index is made again when next asked for; its memory (about 35
  // bytes a particle) is given back meanwhile, since a run that reorders
  // its particles may never ask.
  void drop_index() {
    decltype(index_)().swap(index_);
    index_valid_ = false;
  }
  void ensure_index() const {
    if (index_valid_) return;
    index_.clear();
    index_.reserve(n_);
    for (std::size_t i = 0; i < n_; ++i) index_.emplace(id_[i], i);
    index_valid_ = true;
  }

  std::size_t n_ = 0;
  std::int64_t next_id_ = 1;
  std::array<aligned_vector<double>, field_count> fields_;
  aligned_vector<int> type_;
  aligned_vector<std::int64_t> id_;
  aligned_vector<std::uint32_t> groups_;
  aligned_vector<motion> motion_;
  std::vector<attached_field> attached_;
  std::array<std::string, 32> group_names_{};
  mutable std::unordered_map<std::int64_t, std::size_t> index_;
  mutable bool index_valid_ = true;
};

}  // namespace graindem
