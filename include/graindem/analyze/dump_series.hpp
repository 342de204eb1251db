#pragma once
// The sensors of a run that was not graindem's: a series of LIGGGHTS/LAMMPS
// dump frames turned into a sensor record, so the shock analysis computes the
// same numbers for a LIGGGHTS run.
//
// A frame needs id, radius (or diameter), mass (or density), x y z; it should
// carry vx vy vz and fx fy fz (LIGGGHTS' f: the net force). Overlaps are
// recomputed from the positions (r_i + r_j - |r_ij| of every touching pair,
// the minimum image across periodic x). Stress comes from the frame's
// c_stress[1..6] columns when it has them (LIGGGHTS `compute stress/atom`,
// pressure x volume: xx yy zz xy xz yz); without them the stress quantities
// are NaN, since a dump holds no contact forces. A frame without velocity or
// force columns is refused, naming the step and the column.
//
// Overlaps can come instead from a `dump local` of the contacts written at
// the same steps, as the authors' shock script writes them and their MATLAB
// reads them (SID_sensitivity piston_impacts/base/in.shock, SID_runout
// overlap_Finder_PID.m): rows of id1 id2 ... delta, the first two columns
// the ids and the last the overlap (`compute d all pair/gran/local id
// delta` dumped as c_d[1] c_d[2] c_d[4]). LAMMPS' default %g keeps 6
// digits: in a 2 m channel that puts positions 1 um apart, a fifth of the
// paper's overlaps, so a 6-digit frame's overlaps must come from LIGGGHTS'
// own delta (tests/liggghts/in.pairs: recomputed from 6-digit positions a
// contact's overlap is off by up to 20 % in a 1.5 cm box; the local dump's
// delta by 4e-6).
//
//   LIGGGHTS:  compute s all stress/atom
//              dump d all custom 1000 shock.*.dump id type radius mass x y z vx vy vz fx fy fz c_s[1] c_s[2] ...
//              compute o all pair/gran/local id delta
//              dump l all local 1000 pairs.*.dump c_o[1] c_o[2] c_o[4]
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <graindem/analyze/sensor_record.hpp>
#include <graindem/core/error.hpp>
#include <graindem/io/dump.hpp>
#include <graindem/neighbor/verlet_list.hpp>

namespace graindem::analyze {

// The overlaps of a `dump local` frame of contacts (id1 id2 ... delta), each
// counted for both particles of the frame `p`; an id the frame does not
// hold, a frame of another step or an overlap that is not positive is an
// error naming it.
inline void add_listed_overlaps(particle_measures& pm, const particles& p, std::int64_t step,
                                const io::dump_frame& pairs) {
  if (!pairs.local)
    throw io_error(graindem::message("the contacts at step ", pairs.timestep,
                                             " are not a dump local (ITEM: ENTRIES)"));
  if (pairs.timestep != step)
    throw io_error(graindem::message("the contacts are of step ", pairs.timestep, ", the frame of step ",
                                             step, ": a dump local is needed at every frame's step"));
  const std::size_t nc = pairs.columns.size();
  if (nc < 3)
    throw io_error(graindem::message("the contacts at step ", step, " have ", nc,
                                             " columns; they need id1 id2 ... delta"));
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) index.emplace(p.id()[i], i);
  const auto particle = [&](double v, std::size_t row) {
    const auto id = std::int64_t(v);
    const auto it = double(id) == v ? index.find(id) : index.end();
    if (it == index.end())
      throw io_error(graindem::message("contact ", row + 1, " at step ", step, " names particle ", v,
                                               ", which the frame does not hold"));
    return it->second;
  };
  for (std::size_t e = 0; e < pairs.atoms(); ++e) {
    const std::size_t i = particle(pairs.at(e, 0), e), j = particle(pairs.at(e, 1), e);
    const double delta = pairs.at(e, nc - 1);
    if (!(delta > 0) || !std::isfinite(delta))
      throw io_error(graindem::message("contact ", e + 1, " at step ", step, " (particles ", p.id()[i], " and ",
                                               p.id()[j], ") has overlap ", delta, "; a contact's is positive"));
    pm.add_overlap(i, j, delta);
  }
}

// Overlaps of the touching pairs of a frame (recomputed from its positions,
// or those of `pairs`, its contacts' dump local), and the frame's stress columns.
inline particle_measures frame_measures(const particles& p, const domain& d, const io::dump_frame& f,
                                        const io::dump_frame* pairs = nullptr) {
  particle_measures pm;
  pm.resize(p.size());
  if (pairs) {
    add_listed_overlaps(pm, p, f.timestep, *pairs);
  } else {
    verlet_list list;
    list.build(p, d, 0.0);
    const image_shifts shifts(d);
    for (std::size_t i = 0; i < list.rows(); ++i)
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::size_t j = list.partner(k);
        const vec3d dij = p.position(i) - (p.position(j) + shifts.shift[list.image(k)]);
        const double r = norm(dij), overlap = p.radius(i) + p.radius(j) - r;
        if (overlap > 0) pm.add_overlap(i, j, overlap);
      }
  }
  std::array<std::ptrdiff_t, 6> cs{};
  bool stress = true;
  for (int c = 0; c < 6; ++c) {
    cs[std::size_t(c)] = -1;
    for (const char* prefix : {"c_stress[", "c_s[", "c_stressatom["}) {
      const std::ptrdiff_t col = f.column(std::string(prefix) + std::to_string(c + 1) + "]");
      if (col >= 0) cs[std::size_t(c)] = col;
    }
    stress = stress && cs[std::size_t(c)] >= 0;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    // virial such that particle_stress() returns the frame's stress/atom
    const vec3d v = p.velocity(i);
    const double m = p.mass(i);
    const std::array<double, 6> kin{m * v.x * v.x, m * v.y * v.y, m * v.z * v.z, m * v.x * v.y, m * v.x * v.z, m * v.y * v.z};
    for (std::size_t c = 0; c < 6; ++c)
      pm.virial[i][c] = stress ? -f.at(i, std::size_t(cs[c])) - kin[c] : std::nan("");
  }
  return pm;
}

// Particles of a frame with their net forces (fx fy fz) set.
inline particles frame_particles(const io::dump_frame& f, const io::particle_import& opt = {}) {
  if (f.local) return io::to_particles(f, opt);  // which refuses it by name
  for (const char* c : {"vx", "vy", "vz", "fx", "fy", "fz"})
    if (f.column(c) < 0)
      throw io_error(graindem::message("dump frame at step ", f.timestep, " has no '", c,
                                               "' column; the sensors need velocities and forces"));
  particles p = io::to_particles(f, opt);
  const std::ptrdiff_t cf[3] = {f.column("fx"), f.column("fy"), f.column("fz")};
  for (std::size_t i = 0; i < p.size(); ++i)
    p.set_force(i, {f.at(i, std::size_t(cf[0])), f.at(i, std::size_t(cf[1])), f.at(i, std::size_t(cf[2]))});
  return p;
}

struct dump_series_options {
  double dt = 1e-6;             // [s] per timestep of the run
  std::int64_t start_step = -1; // the shock's start (sample time 0); -1: the first frame's step
  io::particle_import import{};
  // `dump local` files of the contacts (id1 id2 ... delta), a frame at every
  // frame's step, in time order: the overlaps from them (empty: recomputed)
  std::vector<std::string> pair_files;
};

// One record of the frames, in the order given (each a timestep later than
// the last). The layout's N_h is fixed from the first frame.
inline sensor_record record_from_dumps(const std::vector<std::string>& files, record_layout layout,
                                       const dump_series_options& o = {}) {
  if (files.empty()) throw configuration_error(graindem::message("record_from_dumps: no dump files given"));
  sensor_record rec;
  std::unique_ptr<sensor_grid> grid;
  std::unique_ptr<sensor_columns> columns;
  tracked_columns tracked;
  const tracers followed(layout.tracer_ids);
  std::int64_t start = o.start_step, last = std::numeric_limits<std::int64_t>::min();
  // the contacts' frames, read alongside: the next one at or after a frame's step
  std::size_t pair_file = 0;
  std::unique_ptr<io::dump_reader> pair_reader;
  std::optional<io::dump_frame> contacts;
  const auto contacts_at = [&](std::int64_t step) -> const io::dump_frame& {
    while (!contacts || contacts->timestep < step) {
      if (!pair_reader) {
        if (pair_file == o.pair_files.size())
          throw io_error(graindem::message("the contacts' dump local files end before the frame of step ",
                                                   step));
        pair_reader = std::make_unique<io::dump_reader>(o.pair_files[pair_file++]);
      }
      contacts = pair_reader->next();
      if (!contacts) pair_reader.reset();
    }
    return *contacts;
  };
  for (const std::string& path : files) {
    io::dump_reader reader(path);
    while (auto f = reader.next()) {
      if (f->timestep <= last)
        throw io_error(graindem::message(path, ": frame at step ", f->timestep, " does not follow step ", last));
      last = f->timestep;
      const particles p = frame_particles(*f, o.import);
      const domain d = f->box();
      if (!grid) {
        if (start < 0) start = f->timestep;
        layout.top = sensor_columns(layout.columns).top_count(p);
        layout.columns.top = layout.top;
        grid = std::make_unique<sensor_grid>(layout.grid);
        columns = std::make_unique<sensor_columns>(layout.columns);
        const std::size_t nc = columns->columns();
        tracked = tracked_columns(layout.columns, layout.top,
                                  tracked_columns::choose(nc, layout.top,
                                                          tracked_columns::candidates(layout.columns, layout.top, p,
                                                                                      p.size())));
        layout.tracked_ids = tracked.ids();
        rec = sensor_record(layout);
      }
      const io::dump_frame* pairs = o.pair_files.empty() ? nullptr : &contacts_at(f->timestep);
      grid_sample g = grid->sample(p, frame_measures(p, d, *f, pairs), double(f->timestep - start) * o.dt);
      rec.append(g, columns->sample(p), followed.sample(p), tracked.sample(p));
    }
  }
  if (!grid) throw io_error(graindem::message("record_from_dumps: the files hold no frame"));
  return rec;
}

}  // namespace graindem::analyze
