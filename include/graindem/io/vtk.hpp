#pragma once
// Particles as a legacy VTK polydata file for ParaView: one vertex per
// particle with id, type, radius (use a Glyph filter scaled by it), velocity,
// angular velocity and force vectors, and any extra per-particle columns
// (force magnitude, virial stress, displacement) as scalars.
#include <cstdio>
#include <string>
#include <vector>

#include <graindem/core/error.hpp>
#include <graindem/io/dump.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::io {

inline void write_vtk(const std::string& path, const particles& p, double time,
                      const std::vector<extra_column>& extra = {}) {
  for (const extra_column& e : extra)
    if (!e.values || e.values->size() != p.size())
      throw configuration_error(graindem::message("VTK field '", e.name, "' has ",
                                                          e.values ? e.values->size() : 0, " values for ", p.size(),
                                                          " particles"));
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw io_error(graindem::message("cannot open '", path, "' for writing"));
  const std::size_t n = p.size();
  std::fprintf(f, "# vtk DataFile Version 3.0\ngraindem particles, t = %.17g s\nASCII\nDATASET POLYDATA\n", time);
  std::fprintf(f, "FIELD FieldData 1\nTIME 1 1 double\n%.17g\n", time);
  std::fprintf(f, "POINTS %zu double\n", n);
  for (std::size_t i = 0; i < n; ++i) {
    const vec3d x = p.position(i);
    std::fprintf(f, "%.17g %.17g %.17g\n", x.x, x.y, x.z);
  }
  std::fprintf(f, "VERTICES %zu %zu\n", n, 2 * n);
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "1 %zu\n", i);
  std::fprintf(f, "POINT_DATA %zu\n", n);
  std::fprintf(f, "SCALARS id long 1\nLOOKUP_TABLE default\n");
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%lld\n", static_cast<long long>(p.id()[i]));
  std::fprintf(f, "SCALARS type int 1\nLOOKUP_TABLE default\n");
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%d\n", p.type()[i]);
  std::fprintf(f, "SCALARS radius double 1\nLOOKUP_TABLE default\n");
  for (std::size_t i = 0; i < n; ++i) std::fprintf(f, "%.9g\n", p.radius(i));
  auto vectors = [&](const char* name, auto get) {
    std::fprintf(f, "VECTORS %s double\n", name);
    for (std::size_t i = 0; i < n; ++i) {
      const vec3d v = get(i);
      std::fprintf(f, "%.9g %.9g %.9g\n", v.x, v.y, v.z);
    }
  };
  vectors("velocity", [&](std::size_t i) { return p.velocity(i); });
  vectors("angular_velocity", [&](std::size_t i) { return p.angular_velocity(i); });
  vectors("force", [&](std::size_t i) { return p.force(i); });
  for (const extra_column& e : extra) {
    std::string name = e.name;
    for (char& c : name)
      if (c == ' ' || c == '[' || c == ']') c = '_';
    std::fprintf(f, "SCALARS %s double 1\nLOOKUP_TABLE default\n", name.c_str());
    for (double v : *e.values) std::fprintf(f, "%.9g\n", v);
  }
  const bool failed = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed) throw io_error(graindem::message("writing '", path, "' failed"));
}

}  // namespace graindem::io
