#pragma once
// MPI domain decomposition into slabs along one axis (by default y, the
// channel's length), one slab per process, as LIGGGHTS' `processors 1 P 1`;
// or into a grid of boxes, Px x Py x Pz processes (`grid`), as `processors
// Px Py Pz`. Any axis may be cut, periodic ones included (the channel's x):
// a box at one end of a periodic axis takes ghosts from the box at the other.
//
// A process owns the particles in its box and keeps, after them, ghosts:
// copies of the other processes' particles within one neighbour cutoff
// (largest diameter plus skin) of its box. It lists and evaluates every pair
// with at least one owned particle, so an owned particle's force is complete
// without sending forces back (pairs across a boundary are evaluated on both
// sides, as LAMMPS' `newton off`); pairs of two ghosts are not listed. At
// the end of each step the ghosts take their owners' velocities, forces and
// torques (12 values each) and are integrated like them. At a rebuild
// ghosts are dropped, particles that left the slab move to their new owner
// with all of their contact history (keyed by particle ids), and ghosts are
// made again. Every `rebalance_every` rebuilds the
// boundaries move so that each slab (along each cut axis) holds about the
// same number of particles.
//
// Results against the serial run: each particle's contacts are summed in the
// order of its storage index, which differs between a slab and the whole
// bed, so forces agree to round-off, and trajectories stay within 1e-12
// relative of the serial ones over thousands of steps (tests/mpi).
//
// The particles given to the simulation: every process passes the same bed
// (`replicated`, the default; each keeps its slab's particles at setup) or
// each passes its own part (`partitioned`; they move to their owners at
// setup).
//
// The collectives a simulation and its measurements use (any, max, sum,
// gather, together, ...) are those of its communicator
// (decompose/mpi_communicator.hpp); this header holds the layout of the
// boxes and the migration between them.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <graindem/core/domain.hpp>
#include <graindem/boundary/plane_wall.hpp>  // graindem::axis
#include <graindem/core/error.hpp>
#include <graindem/decompose/gathered_checkpoint.hpp>
#include <graindem/decompose/mpi_communicator.hpp>
#include <graindem/decompose/serial.hpp>
#include <graindem/neighbor/pair_history.hpp>
#include <graindem/neighbor/pair_records.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem {

struct slab_options {
  axis along = axis::y;                        // the axis cut into slabs when no grid is given
  // Processes along x, y and z (their product is the communicator's size);
  // all 0: every process along `along`.
  std::array<int, 3> grid{0, 0, 0};
  std::size_t rebalance_every = 10;            // rebuilds between moves of the boundaries (0: never)
  start_layout initial = start_layout::replicated;
};

class mpi_slabs : public mpi_communicator {
 public:
  static constexpr bool distributed = true;
  // A checkpoint is the whole bed's, gathered on process 0.
  using checkpoint = gathered_checkpoint;
  using options = slab_options;
  using start = start_layout;

  // Bytes this process sent, split by purpose, for the communication model.
  struct traffic {
    std::uint64_t ghost_updates = 0;   // the per-step exchange of ghost states
    std::uint64_t rebuilds = 0;        // migrating particles, their history, new ghosts
    std::uint64_t exchanges = 0;       // ghost exchanges done
    std::uint64_t migrated = 0;        // particles sent to a new owner
  };

  // Collective over `comm` (the decomposition works on a duplicate of it).
  explicit mpi_slabs(MPI_Comm comm = MPI_COMM_WORLD, options o = {}) : mpi_communicator(comm), o_(o) {
    grid_ = o_.grid;
    if (grid_ == std::array<int, 3>{0, 0, 0}) {
      grid_ = {1, 1, 1};
      grid_[std::size_t(o_.along)] = size();
    }
    if (grid_[0] < 1 || grid_[1] < 1 || grid_[2] < 1 || grid_[0] * grid_[1] * grid_[2] != size())
      throw configuration_error(message("mpi_slabs: a grid of ", grid_[0], " x ", grid_[1], " x ", grid_[2],
                                                " processes for a communicator of ", size(),
                                                "; the three counts must be at least 1 and multiply to ", size()));
    place_ = {rank() % grid_[0], (rank() / grid_[0]) % grid_[1], rank() / (grid_[0] * grid_[1])};
    for (std::size_t a = 0; a < 3; ++a) {
      bounds_[a].assign(std::size_t(grid_[a]) + 1, 0.0);
      bounds_[a].front() = -std::numeric_limits<double>::infinity();
      bounds_[a].back() = std::numeric_limits<double>::infinity();
    }
  }

  std::size_t owned() const { return owned_; }
  // True before the first rebuild of a run whose processes were each given the whole bed.
  bool holds_whole_bed() const { return !started_ && o_.initial == start::replicated; }
  std::size_t ghosts() const { return ghosts_; }
  // Processes along x, y and z, and this process's place among them
  // (rank = place[0] + grid[0] * (place[1] + grid[1] * place[2])).
  const std::array<int, 3>& grid() const { return grid_; }
  const std::array<int, 3>& place() const { return place_; }
  // Slab r along axis a is [bounds(a)[r], bounds(a)[r + 1]) (the outer two
  // are infinite; on a periodic axis they stand for its ends).
  const std::vector<double>& bounds(axis a) const { return bounds_[std::size_t(a)]; }
  // The slab axis's (the layout without a grid).
  const std::vector<double>& bounds() const { return bounds(o_.along); }
  const traffic& sent() const { return sent_; }

  // Moves the inner boundaries along axis a (one fewer than the processes
  // along it, increasing) at the next rebuild instead of the balanced ones;
  // every process must pass the same.
  void set_bounds(axis a, const std::vector<double>& inner) {
    const int along = grid_[std::size_t(a)];
    if (inner.size() + 1 != std::size_t(along))
      throw configuration_error(message("mpi_slabs::set_bounds: ", inner.size(), " boundaries along ",
                                                "xyz"[int(a)], " for ", along, " processes; give ", along - 1));
    for (std::size_t k = 0; k < inner.size(); ++k)
      if (!std::isfinite(inner[k]) || (k > 0 && !(inner[k] >= inner[k - 1])))
        throw configuration_error(message("mpi_slabs::set_bounds: boundary ", k, " along ", "xyz"[int(a)],
                                                  " = ", inner[k], " is not finite or not above the one before"));
    requested_[std::size_t(a)] = inner;
  }
  void set_bounds(const std::vector<double>& inner) { set_bounds(o_.along, inner); }

  // Forgets the slabs: the next rebuild starts again from particles given
  // as at construction (after a checkpoint is loaded, every process holds
  // the whole bed).
  void restart(start_layout initial) {
    o_.initial = initial;
    started_ = false;
    owned_ = ghosts_ = 0;
    send_.clear();
    recv_ghosts_.clear();
    requested_ = {};
  }

  // Particles ids are handed out by the run, the same on every process.
  static constexpr bool hands_out_ids = true;
  // Particles [0, owned_of(p)) are this process's, the rest ghosts.
  std::size_t owned_of(const particles& p) const { return ghosts_ > 0 ? owned_ : p.size(); }
  // The particles this process adds to a sum over the whole bed, [0,
  // share_of(p)): its owned ones; while every process holds the whole bed
  // (before the first step of a replicated start), all of them on process
  // 0 and none on the others.
  std::size_t share_of(const particles& p) const {
    return holds_whole_bed() ? (rank() == 0 ? p.size() : 0) : owned_of(p);
  }
  // Whether the bed is yet to be cut into the processes' shares (before
  // the first rebuild, or after a restart).
  bool share_pending() const { return !started_; }

  // ---- the simulation's hooks around structural changes and rebuilds ----------
  // State kept beside the particles (the walls' contact history) must travel
  // with them: park() puts it onto attached fields. Made once before the
  // first step, so every process has the same fields in the same order
  // (particle records copy them by position).
  template <class Park, class Unpark>
  void prepare_carried_fields(Park&& park, Unpark&& unpark) {
    std::forward<Park>(park)();
    std::forward<Unpark>(unpark)();
  }
  // Before particles are added or removed: the change sees this process's
  // own particles only.
  template <class Park>
  void before_structural_change(particles& p, Park&& park) {
    std::forward<Park>(park)();
    drop_ghosts(p);
  }
  // The rebuild: ghosts dropped, the domain's upkeep on every process
  // together, then each particle to its owner with its history.
  template <class Park, class Upkeep>
  void redistribute(particles& p, pair_history::saved& s, const domain& d, Park&& park, Upkeep&& upkeep,
                    std::int64_t step) {
    std::forward<Park>(park)();
    drop_ghosts(p);
    together(std::forward<Upkeep>(upkeep), step);
    migrate(p, s, d);
  }
  // Ghosts within the widest listed pair anywhere (every process lists the
  // same pairs of its particles), then build(owned count).
  template <class Build>
  void add_ghosts_and_list(particles& p, const domain& d, double skin, Build&& build, std::int64_t step) {
    const double width = 2 * max(p.max_radius()) + skin;
    together(
        [&] {
          add_ghosts(p, d, width);
          std::forward<Build>(build)(owned_);
        },
        step);
  }

  // The process whose box holds the point (x, y, z).
  int owner(double x, double y, double z) const {
    return rank_of({slab_of(0, x), slab_of(1, y), slab_of(2, z)});
  }

  // ---- the decomposition's hooks ----------------------------------------------
  // At the end of a step (and of the setup): ghosts take their owners'
  // velocities, forces and torques. Their positions need no sending: each
  // process integrates its ghosts with the same code and, with these, the
  // same numbers as their owners, so ghost and owner stay equal bit for bit;
  // and between steps every ghost holds its owner's whole state.
  void exchange_ghosts(particles& p) {
    static constexpr std::size_t F = 12;
    static constexpr field moved[F] = {field::vx, field::vy, field::vz, field::wx, field::wy, field::wz,
                                       field::fx, field::fy, field::fz, field::tx, field::ty, field::tz};
    if (recv_ghosts_.size() != std::size_t(size())) return;  // no ghosts made yet
    out_.resize(std::size_t(size()));
    for (int q = 0; q < size(); ++q) {
      std::vector<double>& b = out_[std::size_t(q)];
      const std::vector<std::uint32_t>& idx = send_[std::size_t(q)];
      b.resize(F * idx.size());
      for (std::size_t k = 0; k < idx.size(); ++k)
        for (std::size_t f = 0; f < F; ++f) b[F * k + f] = p[moved[f]][idx[k]];
    }
    // point to point with the processes that share ghosts with this one (the
    // counts are those of the last rebuild), so a step costs no collective
    ghost_in_.resize(F * ghosts_);
    requests_.clear();
    for (int q = 0, at = 0; q < size(); ++q) {
      const int count = int(F) * recv_ghosts_[std::size_t(q)];
      if (count > 0) {
        requests_.emplace_back();
        MPI_Irecv(ghost_in_.data() + at, count, MPI_DOUBLE, q, ghost_tag, communicator(), &requests_.back());
      }
      at += count;
    }
    for (int q = 0; q < size(); ++q) {
      const std::vector<double>& b = out_[std::size_t(q)];
      if (b.empty()) continue;
      requests_.emplace_back();
      MPI_Isend(b.data(), int(b.size()), MPI_DOUBLE, q, ghost_tag, communicator(), &requests_.back());
      sent_.ghost_updates += 8 * b.size();
    }
    MPI_Waitall(int(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
    ++sent_.exchanges;
    for (std::size_t g = 0; g < ghosts_; ++g)
      for (std::size_t f = 0; f < F; ++f) p[moved[f]][owned_ + g] = ghost_in_[F * g + f];
  }

  // The ghosts end the storage: a structural change drops them first.
  void drop_ghosts(particles& p) {
    if (ghosts_ == 0) return;
    p.truncate(owned_);
    ghosts_ = 0;
  }

  // Moves every owned particle outside this slab to its owner, with the
  // contact history of its pairs; `s` (the history saved before the
  // rebuild, rows by particle id) is completed with what arrives.
  void migrate(particles& p, pair_history::saved& s, const domain&) {
    ++rebuilds_;
    if (!started_) {
      started_ = true;
      if (o_.initial == start::replicated) return keep_initial_share(p);
      rebalance(p);
    } else if (std::any_of(requested_.begin(), requested_.end(), [](const auto& r) { return !r.empty(); })) {
      for (std::size_t a = 0; a < 3; ++a) std::copy(requested_[a].begin(), requested_[a].end(), bounds_[a].begin() + 1);
      requested_ = {};
    } else if (o_.rebalance_every > 0 && rebuilds_ % o_.rebalance_every == 0) {
      rebalance(p);
    }
    const double *x = p[field::x], *y = p[field::y], *z = p[field::z];
    const std::size_t n = p.size(), rec = p.record_size();
    std::vector<int> dest(n, rank());
    std::vector<std::vector<double>> out(static_cast<std::size_t>(size()));
    std::vector<std::int64_t> leaving;
    std::vector<int> leaving_to;
    for (std::size_t i = 0; i < n; ++i) {
      dest[i] = owner(x[i], y[i], z[i]);
      if (dest[i] == rank()) continue;
      std::vector<double>& b = out[std::size_t(dest[i])];
      b.resize(b.size() + rec);
      p.pack(i, b.data() + b.size() - rec);
      leaving.push_back(p.id()[i]);
      ++sent_.migrated;
      leaving_to.push_back(dest[i]);
    }
    std::vector<double> arrived = alltoallv(out, sent_.rebuilds);
    if (arrived.size() % rec != 0)
      throw error(message("mpi_slabs: process ", rank(), " received ", arrived.size(),
                                            " values, not whole particles of ", rec));
    p.remove_if([&](std::size_t i) { return dest[i] != rank(); });
    // an error here must not leave the other processes in move_history's collectives
    std::string why;
    try {
      for (std::size_t k = 0; k < arrived.size(); k += rec) p.append_packed(&arrived[k]);
    } catch (const error& e) {
      why = e.what();
    }
    owned_ = p.size();
    move_history(s, leaving, leaving_to, arrived.size() / rec, components_of(s));
    if (any(!why.empty()))
      throw error(why.empty() ? message("mpi_slabs: another process failed to take its particles") : why);
  }

  // Appends, after the owned particles, a copy of every other process's
  // particle within `width` of this box (along each axis; on a periodic
  // axis across its ends too), and remembers which particles each process
  // wants each step. A ghost keeps its owner's coordinates: the neighbour
  // list pairs it with the nearest periodic image, as it does any particle.
  void add_ghosts(particles& p, const domain& d, double width) {
    const double* c[3] = {p[field::x], p[field::y], p[field::z]};
    const std::size_t rec = p.record_size();
    send_.assign(std::size_t(size()), {});
    std::vector<std::vector<double>> out(static_cast<std::size_t>(size()));
    std::array<std::vector<int>, 3> near;
    for (std::size_t i = 0; i < owned_; ++i) {
      for (std::size_t a = 0; a < 3; ++a) slabs_near(int(a), c[a][i], width, d, near[a]);
      for (const int kz : near[2])
        for (const int ky : near[1])
          for (const int kx : near[0])
            if (const int q = rank_of({kx, ky, kz}); q != rank()) send_to(p, i, q, rec, out);
    }
    const std::vector<double> in = alltoallv(out, sent_.rebuilds);
    ghosts_ = in.size() / rec;
    recv_ghosts_.assign(std::size_t(size()), 0);
    for (std::size_t q = 0; q < std::size_t(size()); ++q) recv_ghosts_[q] = recv_count(int(q)) / int(rec);
    p.reserve(owned_ + ghosts_);
    for (std::size_t k = 0; k < in.size(); k += rec) p.append_packed(&in[k]);
  }

 private:
  void send_to(const particles& p, std::size_t i, int q, std::size_t rec, std::vector<std::vector<double>>& out) {
    send_[std::size_t(q)].push_back(std::uint32_t(i));
    std::vector<double>& b = out[std::size_t(q)];
    b.resize(b.size() + rec);
    p.pack(i, b.data() + b.size() - rec);
  }

  int rank_of(const std::array<int, 3>& k) const { return k[0] + grid_[0] * (k[1] + grid_[1] * k[2]); }

  // The slab along axis a holding coordinate c.
  int slab_of(int a, double c) const {
    const std::vector<double>& b = bounds_[std::size_t(a)];
    const auto first = b.begin() + 1, last = b.end() - 1;
    return int(std::upper_bound(first, last, c) - first);
  }

  // The slabs along axis a within `width` of coordinate c (this process's
  // own among them), walking outwards from this process's; on a periodic
  // axis the walk goes on across the ends, each slab taken once.
  void slabs_near(int a, double c, double width, const domain& d, std::vector<int>& near) const {
    const int along = grid_[std::size_t(a)], own = place_[std::size_t(a)];
    near.assign(1, own);
    if (along == 1) return;
    const bool periodic = d.periodic(a);
    const axis_bounds& ends = d.axes[std::size_t(a)];
    const std::vector<double>& b = bounds_[std::size_t(a)];
    auto gap = [&](int k) {
      const double lo = periodic && k == 0 ? ends.lo : b[std::size_t(k)];
      const double hi = periodic && k == along - 1 ? ends.hi : b[std::size_t(k) + 1];
      auto outside = [&](double v) { return v < lo ? lo - v : v >= hi ? v - hi : 0.0; };
      if (!periodic) return outside(c);
      const double period = ends.length();
      return std::min({outside(c), outside(c - period), outside(c + period)});
    };
    for (const int step : {-1, 1})
      for (int k = own + step;; k += step) {
        if (periodic)
          k = (k + along) % along;
        else if (k < 0 || k >= along)
          break;
        if (std::find(near.begin(), near.end(), k) != near.end() || gap(k) > width) break;
        near.push_back(k);
      }
  }

  // Every process holds the same bed: cut each axis at equal counts and keep
  // this box's share.
  void keep_initial_share(particles& p) {
    const double lo = min(double(p.size())), hi = max(double(p.size()));
    if (lo != hi)
      throw configuration_error(message(
          "mpi_slabs: the processes were given ", lo, " to ", hi,
          " particles; with start::replicated each must be given the same bed (or use start::partitioned)"));
    for (std::size_t a = 0; a < 3; ++a) {
      if (grid_[a] == 1) continue;
      const double* c = p[static_cast<field>(a)];
      std::vector<double> sorted(c, c + p.size());
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t r = 1; r < std::size_t(grid_[a]); ++r)
        bounds_[a][r] = sorted.empty() ? 0.0 : sorted[sorted.size() * r / std::size_t(grid_[a])];
    }
    const double *x = p[field::x], *y = p[field::y], *z = p[field::z];
    p.remove_if([&](std::size_t i) { return owner(x[i], y[i], z[i]) != rank(); });
    owned_ = p.size();
  }

  // New boundaries along each cut axis at equal particle counts, from a
  // histogram of every process's particles along it.
  void rebalance(const particles& p) {
    for (std::size_t a = 0; a < 3; ++a)
      if (grid_[a] > 1) rebalance_along(p, a);
  }
  void rebalance_along(const particles& p, std::size_t a) {
    const double* c = p[static_cast<field>(a)];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < p.size(); ++i) {
      lo = std::min(lo, c[i]);
      hi = std::max(hi, c[i]);
    }
    lo = min(lo);
    hi = max(hi);
    if (!(hi > lo)) return;
    constexpr std::size_t bins = 4096;
    std::vector<std::uint64_t> local(bins, 0), total;
    const double scale = double(bins) / (hi - lo);
    for (std::size_t i = 0; i < p.size(); ++i)
      ++local[std::min(bins - 1, std::size_t((c[i] - lo) * scale))];
    sum_counts(local, total);
    const std::uint64_t n = std::accumulate(total.begin(), total.end(), std::uint64_t(0));
    const std::uint64_t slabs = std::uint64_t(grid_[a]);
    std::uint64_t below = 0;
    std::size_t b = 0;
    for (std::uint64_t r = 1; r < slabs; ++r) {
      const std::uint64_t target = n * r / slabs;
      while (b < bins && below + total[b] <= target) below += total[b++];
      bounds_[a][r] = lo + double(b) / scale;
    }
  }

  static std::size_t components_of(const pair_history::saved& s) {
    return s.partner.empty() ? 0 : s.values.size() / s.partner.size();
  }

  // The records of the pairs of the particles that left go with them; the
  // records that arrive replace this process's copies of the same pairs
  // (the previous owner evaluated every pair of its particle).
  void move_history(pair_history::saved& s, const std::vector<std::int64_t>& leaving,
                    const std::vector<int>& leaving_to, std::size_t arrived, std::size_t comps) {
    if (!any(!leaving.empty() || arrived > 0)) return;
    const std::size_t H = std::size_t(max(double(comps))), width = 2 + H;
    std::vector<double> mine;
    append_canonical_records(s, H, mine);
    std::vector<std::pair<std::int64_t, int>> gone(leaving.size());
    for (std::size_t k = 0; k < leaving.size(); ++k) gone[k] = {leaving[k], leaving_to[k]};
    std::sort(gone.begin(), gone.end());
    auto destination = [&](std::int64_t id) {
      const auto it = std::lower_bound(gone.begin(), gone.end(), std::pair{id, -1});
      return it != gone.end() && it->first == id ? it->second : -1;
    };
    std::vector<std::vector<double>> out(static_cast<std::size_t>(size()));
    for (std::size_t k = 0; k < mine.size(); k += width) {
      const int da = destination(std::bit_cast<std::int64_t>(mine[k]));
      const int db = destination(std::bit_cast<std::int64_t>(mine[k + 1]));
      const auto record = mine.begin() + std::ptrdiff_t(k);
      if (da >= 0) out[std::size_t(da)].insert(out[std::size_t(da)].end(), record, record + std::ptrdiff_t(width));
      if (db >= 0 && db != da)
        out[std::size_t(db)].insert(out[std::size_t(db)].end(), record, record + std::ptrdiff_t(width));
    }
    const std::vector<double> in = alltoallv(out, sent_.rebuilds);
    // arrived records first, so they win over this process's copies
    s = saved_from_records(in, mine, H);
  }

  options o_;
  std::array<int, 3> grid_{1, 1, 1}, place_{0, 0, 0};
  std::array<std::vector<double>, 3> bounds_, requested_;  // requested_: set_bounds' inner boundaries, per axis
  std::size_t owned_ = 0, ghosts_ = 0, rebuilds_ = 0;
  bool started_ = false;
  std::vector<std::vector<std::uint32_t>> send_;  // per process: the owned particles it keeps as ghosts
  std::vector<std::vector<double>> out_;
  std::vector<double> ghost_in_;
  std::vector<int> recv_ghosts_;  // ghosts from each process, in process order
  std::vector<MPI_Request> requests_;
  static constexpr int ghost_tag = 4711;
  traffic sent_{};
};

}  // namespace graindem
