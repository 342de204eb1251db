#pragma once
// LAMMPS data files for atom_style granular (LIGGGHTS) or sphere (LAMMPS):
//   Atoms:      id type diameter density x y z [ix iy iz]
//   Velocities: id vx vy vz wx wy wz
// Masses are computed from diameter and density as LIGGGHTS does, so a bed
// read here has the masses LIGGGHTS gives it after `read_data`.
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <graindem/core/domain.hpp>
#include <graindem/io/detail/text.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::io {

struct data_file {
  std::array<double, 3> lo{}, hi{};
  int atom_types = 0;
  particles atoms;
};

inline data_file read_data_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io_error(graindem::message("cannot open data file '", path, "'"));
  auto fail = [&](std::size_t line, const std::string& what) {
    throw io_error(graindem::message(path, ":", line, ": ", what));
  };
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);

  data_file out;
  std::int64_t natoms = -1;
  std::size_t k = 1;  // the first line is a title
  auto strip = [](const std::string& l) {
    const auto h = l.find('#');
    return std::string(detail::trim(h == std::string::npos ? std::string_view(l) : std::string_view(l).substr(0, h)));
  };
  // Header: counts and box bounds, up to the first section keyword.
  for (; k < lines.size(); ++k) {
    const std::string l = strip(lines[k]);
    if (l.empty()) continue;
    auto t = detail::split(l);
    if (t.size() == 2 && t[1] == "atoms") natoms = detail::to_int(t[0], path, k + 1);
    else if (t.size() == 3 && t[1] == "atom" && t[2] == "types") {
      const std::int64_t types = detail::to_int(t[0], path, k + 1);
      if (types < 1 || types > 1000000) fail(k + 1, "the number of atom types must be from 1 to a million");
      out.atom_types = int(types);
    }
    else if (t.size() == 4 && t[2].size() == 3 && t[2][1] == 'l' && t[2][2] == 'o') {
      const int a = t[2][0] - 'x';
      if (a < 0 || a > 2) fail(k + 1, "unknown box bound '" + std::string(t[2]) + "'");
      out.lo[std::size_t(a)] = detail::to_double(t[0], path, k + 1);
      out.hi[std::size_t(a)] = detail::to_double(t[1], path, k + 1);
    } else if (t.size() >= 2 && (t[1] == "bonds" || t[1] == "angles" || t[1] == "dihedrals" || t[1] == "impropers" ||
                                 (t.size() == 3 && t[2] == "types")))
      continue;
    else if (t.size() == 6 && t[3] == "xy") fail(k + 1, "triclinic boxes are not supported");
    else break;
  }
  if (natoms < 0) fail(k + 1, "the header does not give the number of atoms");

  std::vector<particle> atoms;
  std::unordered_map<std::int64_t, std::size_t> row;
  while (k < lines.size()) {
    const std::string head = strip(lines[k]);
    if (head.empty()) {
      ++k;
      continue;
    }
    const std::size_t head_line = k + 1;
    const std::string full = std::string(detail::trim(lines[k]));
    ++k;
    while (k < lines.size() && strip(lines[k]).empty()) ++k;
    std::size_t count = head == "Atoms" || head == "Velocities" ? std::size_t(natoms) : 0;
    if (head == "Masses") count = std::size_t(out.atom_types);
    if (head != "Atoms" && head != "Velocities" && head != "Masses")
      fail(head_line, "section '" + head + "' cannot be read for granular particles");
    if (head == "Atoms" && full.find('#') != std::string::npos) {
      const std::string style(detail::trim(std::string_view(full).substr(full.find('#') + 1)));
      if (style != "granular" && style != "sphere")
        fail(head_line, "atom style '" + style + "' is not granular or sphere");
    }
    for (std::size_t r = 0; r < count; ++r, ++k) {
      if (k >= lines.size()) fail(k, "file ends inside section '" + head + "'");
      const std::string content = strip(lines[k]);
      auto t = detail::split(content);
      if (head == "Masses") continue;
      if (head == "Atoms") {
        if (t.size() != 7 && t.size() != 10)
          fail(k + 1, "an Atoms line needs id type diameter density x y z [ix iy iz]");
        particle q;
        q.id = detail::to_int(t[0], path, k + 1);
        const std::int64_t type = detail::to_int(t[1], path, k + 1);
        if (type < 1 || type > 1000000) fail(k + 1, "atom type " + std::to_string(type) + " is not from 1 to a million");
        q.type = int(type);
        q.radius = 0.5 * detail::to_double(t[2], path, k + 1);
        q.mass = sphere_mass(q.radius, detail::to_double(t[3], path, k + 1));
        q.position = {detail::to_double(t[4], path, k + 1), detail::to_double(t[5], path, k + 1),
                      detail::to_double(t[6], path, k + 1)};
        if (!row.emplace(q.id, atoms.size()).second) fail(k + 1, "atom id " + std::to_string(q.id) + " appears twice");
        atoms.push_back(q);
      } else {
        if (t.size() != 7) fail(k + 1, "a Velocities line needs id vx vy vz wx wy wz");
        const std::int64_t id = detail::to_int(t[0], path, k + 1);
        auto it = row.find(id);
        if (it == row.end()) fail(k + 1, "velocity for unknown atom id " + std::to_string(id));
        particle& q = atoms[it->second];
        q.velocity = {detail::to_double(t[1], path, k + 1), detail::to_double(t[2], path, k + 1),
                      detail::to_double(t[3], path, k + 1)};
        q.angular_velocity = {detail::to_double(t[4], path, k + 1), detail::to_double(t[5], path, k + 1),
                              detail::to_double(t[6], path, k + 1)};
      }
    }
  }
  if (std::int64_t(atoms.size()) != natoms)
    fail(lines.size(), "the header announces " + std::to_string(natoms) + " atoms but " +
                           std::to_string(atoms.size()) + " were read");
  for (const particle& q : atoms) {
    try {
      out.atoms.add(q);
    } catch (const configuration_error& e) {
      throw io_error(graindem::message(path, ": ", std::string(e.what()).substr(11)));
    }
  }
  return out;
}

// Writes particles as a data file for atom_style granular (read_data), with
// full double precision. The density column is m / (4/3 pi R^3).
inline void write_data_file(const std::string& path, const particles& p, const domain& d, int atom_types = 0) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) throw io_error(graindem::message("cannot open '", path, "' for writing"));
  int types = atom_types;
  for (std::size_t i = 0; i < p.size(); ++i) types = std::max(types, p.type()[i]);
  std::fprintf(out, "graindem data file\n\n%zu atoms\n%d atom types\n\n", p.size(), std::max(types, 1));
  static const char* names[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    double lo = d.axes[std::size_t(a)].lo, hi = d.axes[std::size_t(a)].hi;
    if (d.axes[std::size_t(a)].kind == axis_kind::open && p.size() > 0) {
      const double* x = p[static_cast<field>(a)];
      lo = *std::min_element(x, x + p.size()) - p.max_radius();
      hi = *std::max_element(x, x + p.size()) + p.max_radius();
    }
    std::fprintf(out, "%.17g %.17g %slo %shi\n", lo, hi, names[a], names[a]);
  }
  std::fprintf(out, "\nAtoms # granular\n\n");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius(i);
    const vec3d x = p.position(i);
    std::fprintf(out, "%lld %d %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(p.id()[i]), p.type()[i],
                 2 * r, p.mass(i) / (4.0 * 3.14159265358979323846 / 3.0 * r * r * r), x.x, x.y, x.z);
  }
  std::fprintf(out, "\nVelocities\n\n");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const vec3d v = p.velocity(i), w = p.angular_velocity(i);
    std::fprintf(out, "%lld %.17g %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(p.id()[i]), v.x, v.y, v.z,
                 w.x, w.y, w.z);
  }
  const bool failed = std::ferror(out) != 0;
  std::fclose(out);
  if (failed) throw io_error(graindem::message("writing '", path, "' failed"));
}

}  // namespace graindem::io
