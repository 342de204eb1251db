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
//   LIGGGHTS:  compute s all stress/atom
//              dump d all custom 1000 shock.*.dump id type radius mass x y z vx vy vz fx fy fz c_s[1] c_s[2] ...
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <graindem/analyze/sensor_record.hpp>
#include <graindem/core/error.hpp>
#include <graindem/io/dump.hpp>
#include <graindem/neighbor/verlet_list.hpp>

namespace graindem::analyze {

// Overlaps of the touching pairs of a frame, and the frame's stress columns.
inline particle_measures frame_measures(const particles& p, const domain& d, const io::dump_frame& f) {
  particle_measures pm;
  pm.resize(p.size());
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
  for (const char* c : {"vx", "vy", "vz", "fx", "fy", "fz"})
    if (f.column(c) < 0)
      throw io_error(graindem::detail::message("dump frame at step ", f.timestep, " has no '", c,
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
};

// One record of the frames, in the order given (each a timestep later than
// the last). The layout's N_h is fixed from the first frame.
inline sensor_record record_from_dumps(const std::vector<std::string>& files, record_layout layout,
                                       const dump_series_options& o = {}) {
  if (files.empty()) throw configuration_error(graindem::detail::message("record_from_dumps: no dump files given"));
  sensor_record rec;
  std::unique_ptr<sensor_grid> grid;
  std::unique_ptr<sensor_columns> columns;
  tracked_columns tracked;
  const tracers followed(layout.tracer_ids);
  std::int64_t start = o.start_step, last = std::numeric_limits<std::int64_t>::min();
  for (const std::string& path : files) {
    io::dump_reader reader(path);
    while (auto f = reader.next()) {
      if (f->timestep <= last)
        throw io_error(graindem::detail::message(path, ": frame at step ", f->timestep, " does not follow step ", last));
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
      grid_sample g = grid->sample(p, frame_measures(p, d, *f), double(f->timestep - start) * o.dt);
      rec.append(g, columns->sample(p), followed.sample(p), tracked.sample(p));
    }
  }
  if (!grid) throw io_error(graindem::detail::message("record_from_dumps: the files hold no frame"));
  return rec;
}

}  // namespace graindem::analyze
