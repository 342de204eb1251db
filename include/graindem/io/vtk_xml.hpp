#pragma once
// Particles and geometry as VTK XML PolyData (.vtp), binary and appended,
// and a ParaView series file (.pvd) that gives each frame its time.
//
//   write_vtp_particles  one vertex per particle: id, type, radius (a Glyph
//                        filter scaled by it draws the spheres), velocity,
//                        angular velocity, force, and any extra per-particle
//                        columns; the frame's time as the TimeValue field
//   write_vtp_polygons   planar polygons (walls, source sheets) with an
//                        integer label per polygon as cell data
//   pvd_series           the .pvd index: (time, part, file) entries, written
//                        out again after every entry so that a run stopped
//                        part-way leaves a series ParaView opens
//
// Binary appended data (raw, UInt64 block headers) is about a third of the
// legacy ASCII format's size and loads without parsing text; the values are
// the doubles themselves, so nothing is rounded on the way to ParaView.
#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <graindem/core/error.hpp>
#include <graindem/core/vec3.hpp>
#include <graindem/io/dump.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::io {

namespace vtk_detail {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big,
              "VTK files need a byte order of little or big endian");
inline const char* byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

// An XML attribute value: the characters XML reserves, escaped.
inline std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

inline std::string xml_unescaped(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const std::size_t end = s.find(';', i);
    const std::string name = end == std::string::npos ? "" : s.substr(i + 1, end - i - 1);
    const char c = name == "amp" ? '&' : name == "lt" ? '<' : name == "gt" ? '>' : name == "quot" ? '"'
                   : name == "apos" ? '\'' : '\0';
    if (!c) throw io_error(graindem::message("an XML entity '&", name, ";' that VTK files do not use"));
    out += c;
    i = end;
  }
  return out;
}

// The arrays of one file: their XML declarations (with the offset of each
// block in the appended section) and the blocks themselves.
class appended_arrays {
 public:
  template <class T>
  std::string array(const char* vtk_type, const std::string& name, int components, const std::vector<T>& values) {
    std::string decl = "<DataArray type=\"" + std::string(vtk_type) + "\" Name=\"" + xml_escaped(name) +
                       "\" NumberOfComponents=\"" + std::to_string(components) +
                       "\" format=\"appended\" offset=\"" + std::to_string(data_.size()) + "\"/>\n";
    const std::uint64_t bytes = values.size() * sizeof(T);
    append(&bytes, sizeof bytes);
    if (bytes) append(values.data(), bytes);
    return decl;
  }
  const std::string& data() const { return data_; }

 private:
  void append(const void* p, std::size_t n) { data_.append(static_cast<const char*>(p), n); }
  std::string data_;
};

inline void write_file(const std::string& path, const std::string& xml_head, const std::string& appended) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw io_error(graindem::message("cannot open '", path, "' for writing"));
  const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
  bool ok = std::fwrite(xml_head.data(), 1, xml_head.size(), f) == xml_head.size();
  ok = ok && std::fputs("<AppendedData encoding=\"raw\">\n_", f) >= 0;
  ok = ok && std::fwrite(appended.data(), 1, appended.size(), f) == appended.size();
  ok = ok && std::fwrite(tail.data(), 1, tail.size(), f) == tail.size();
  ok = std::ferror(f) == 0 && ok;
  if (std::fclose(f) != 0 || !ok) throw io_error(graindem::message("writing '", path, "' failed"));
}

inline std::string file_head() {
  return std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"") +
         byte_order() + "\" header_type=\"UInt64\">\n<PolyData>\n";
}

inline std::vector<double> flattened(std::size_t n, auto get) {
  std::vector<double> v;
  v.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const vec3d x = get(i);
    v.insert(v.end(), {x.x, x.y, x.z});
  }
  return v;
}

}  // namespace vtk_detail

// Particles at time `time` [s] as a .vtp file.
inline void write_vtp_particles(const std::string& path, const particles& p, double time,
                                const std::vector<extra_column>& extra = {}) {
  const std::size_t n = p.size();
  for (const extra_column& e : extra)
    if (!e.values || e.values->size() != n)
      throw configuration_error(graindem::message("VTK field '", e.name, "' has ",
                                                          e.values ? e.values->size() : 0, " values for ", n,
                                                          " particles"));
  vtk_detail::appended_arrays a;
  std::string xml = vtk_detail::file_head();
  xml += "<FieldData>\n" + a.array("Float64", "TimeValue", 1, std::vector<double>{time}) + "</FieldData>\n";
  xml += "<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" + std::to_string(n) +
         "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  xml += "<Points>\n" +
         a.array("Float64", "Points", 3, vtk_detail::flattened(n, [&](std::size_t i) { return p.position(i); })) +
         "</Points>\n";
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = std::int64_t(i);
    offsets[i] = std::int64_t(i + 1);
  }
  xml += "<Verts>\n" + a.array("Int64", "connectivity", 1, connectivity) + a.array("Int64", "offsets", 1, offsets) +
         "</Verts>\n";
  std::vector<std::int64_t> ids(n);
  std::vector<std::int32_t> types(n);
  std::vector<double> radii(n);
  for (std::size_t i = 0; i < n; ++i) {
    ids[i] = std::int64_t(p.id()[i]);
    types[i] = std::int32_t(p.type()[i]);
    radii[i] = p.radius(i);
  }
  xml += "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  xml += a.array("Int64", "id", 1, ids) + a.array("Int32", "type", 1, types) + a.array("Float64", "radius", 1, radii);
  xml += a.array("Float64", "velocity", 3, vtk_detail::flattened(n, [&](std::size_t i) { return p.velocity(i); }));
  xml += a.array("Float64", "angular_velocity", 3,
                 vtk_detail::flattened(n, [&](std::size_t i) { return p.angular_velocity(i); }));
  xml += a.array("Float64", "force", 3, vtk_detail::flattened(n, [&](std::size_t i) { return p.force(i); }));
  for (const extra_column& e : extra) xml += a.array("Float64", e.name, 1, *e.values);
  xml += "</PointData>\n</Piece>\n</PolyData>\n";
  vtk_detail::write_file(path, xml, a.data());
}

// A planar polygon (corners in order around it) with a label, e.g. which
// wall or sheet it is.
struct vtk_polygon {
  std::vector<vec3d> corners;
  int label = 0;
};

// The rectangle of the plane `axis` = at (0: x, 1: y, 2: z) over
// [lo, hi] in the other two coordinates, corners in order.
inline vtk_polygon axis_rectangle(int axis, double at, vec3d lo, vec3d hi, int label) {
  if (axis < 0 || axis > 2)
    throw configuration_error(graindem::message("axis_rectangle: axis ", axis, " is not 0, 1 or 2"));
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  auto corner = [&](double a, double b) {
    double c[3] = {0, 0, 0};
    c[axis] = at;
    c[u] = a;
    c[v] = b;
    return vec3d{c[0], c[1], c[2]};
  };
  const double l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
  return {{corner(l[u], l[v]), corner(h[u], l[v]), corner(h[u], h[v]), corner(l[u], h[v])}, label};
}

// Polygons as a .vtp file; `label_name` names their label array (the labels'
// meaning is the caller's, e.g. 0 the floor, 1 the end walls, 2 the source).
inline void write_vtp_polygons(const std::string& path, const std::vector<vtk_polygon>& polygons, double time,
                               const std::string& label_name = "label") {
  std::vector<double> points;
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::int32_t> labels;
  for (const vtk_polygon& q : polygons) {
    if (q.corners.size() < 3)
      throw configuration_error(graindem::message("VTK polygon with label ", q.label, " has ",
                                                          q.corners.size(), " corners (at least 3)"));
    for (const vec3d& c : q.corners) {
      connectivity.push_back(std::int64_t(points.size() / 3));
      points.insert(points.end(), {c.x, c.y, c.z});
    }
    offsets.push_back(std::int64_t(connectivity.size()));
    labels.push_back(q.label);
  }
  vtk_detail::appended_arrays a;
  std::string xml = vtk_detail::file_head();
  xml += "<FieldData>\n" + a.array("Float64", "TimeValue", 1, std::vector<double>{time}) + "</FieldData>\n";
  xml += "<Piece NumberOfPoints=\"" + std::to_string(points.size() / 3) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
         std::to_string(polygons.size()) + "\">\n";
  xml += "<Points>\n" + a.array("Float64", "Points", 3, points) + "</Points>\n";
  xml += "<Polys>\n" + a.array("Int64", "connectivity", 1, connectivity) + a.array("Int64", "offsets", 1, offsets) +
         "</Polys>\n";
  xml += "<CellData Scalars=\"" + vtk_detail::xml_escaped(label_name) + "\">\n" +
         a.array("Int32", label_name, 1, labels) + "</CellData>\n</Piece>\n</PolyData>\n";
  vtk_detail::write_file(path, xml, a.data());
}

// A ParaView series: each entry a file (relative to the .pvd's folder, or
// absolute) at a time, in a part (0 the particles, 1 the geometry, ...).
class pvd_series {
 public:
  // A new series, or (continue_existing) the one already at `path` carried
  // on: a resumed run adds its frames to those written before it stopped.
  explicit pvd_series(std::string path, bool continue_existing = false) : path_(std::move(path)) {
    if (continue_existing && std::filesystem::exists(path_)) read_existing();
  }

  void add(double time, const std::string& file, int part = 0) {
    entries_.push_back({time, file, part});
    write();
  }
  std::size_t size() const { return entries_.size(); }
  bool has(const std::string& file) const {
    for (const entry& e : entries_)
      if (e.file == file) return true;
    return false;
  }
  const std::string& path() const { return path_; }

 private:
  struct entry {
    double time;
    std::string file;
    int part;
  };
  void read_existing() {
    std::FILE* f = std::fopen(path_.c_str(), "rb");
    if (!f) throw io_error(graindem::message("cannot open '", path_, "' for reading"));
    std::string xml;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) xml.append(buf, n);
    std::fclose(f);
    auto attribute = [&](std::size_t at, std::size_t end, const std::string& name) {
      const std::size_t a = xml.find(" " + name + "=\"", at);
      if (a == std::string::npos || a > end)
        throw io_error(graindem::message("'", path_, "': a DataSet without ", name));
      const std::size_t b = a + name.size() + 3, e = xml.find('"', b);
      return vtk_detail::xml_unescaped(xml.substr(b, e - b));
    };
    for (std::size_t at = 0; (at = xml.find("<DataSet ", at)) != std::string::npos;) {
      const std::size_t end = xml.find("/>", at);
      if (end == std::string::npos) throw io_error(graindem::message("'", path_, "': an unfinished DataSet"));
      entries_.push_back({std::stod(attribute(at, end, "timestep")), attribute(at, end, "file"),
                          std::stoi(attribute(at, end, "part"))});
      at = end;
    }
  }
  void write() const {
    std::string xml = std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"") +
                      vtk_detail::byte_order() + "\">\n<Collection>\n";
    char t[40];
    for (const entry& e : entries_) {
      std::snprintf(t, sizeof t, "%.17g", e.time);
      xml += "<DataSet timestep=\"" + std::string(t) + "\" group=\"\" part=\"" + std::to_string(e.part) +
             "\" file=\"" + vtk_detail::xml_escaped(e.file) + "\"/>\n";
    }
    xml += "</Collection>\n</VTKFile>\n";
    // written beside and renamed over, so a reader never sees half a file
    const std::string tmp = path_ + ".part";
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw io_error(graindem::message("cannot open '", tmp, "' for writing"));
    bool ok = std::fwrite(xml.data(), 1, xml.size(), f) == xml.size();
    ok = std::ferror(f) == 0 && ok;
    if (std::fclose(f) != 0 || !ok) throw io_error(graindem::message("writing '", tmp, "' failed"));
    std::error_code ec;
    std::filesystem::rename(tmp, path_, ec);
    if (ec) throw io_error(graindem::message("cannot rename '", tmp, "' to '", path_, "': ", ec.message()));
  }
  std::string path_;
  std::vector<entry> entries_;
};

}  // namespace graindem::io
