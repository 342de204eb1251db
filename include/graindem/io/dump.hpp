#pragma once
// LAMMPS/LIGGGHTS `dump custom` text files: reading any column order (so a
// bed can come from LIGGGHTS) and writing frames that LIGGGHTS' and LAMMPS'
// own tools, OVITO and Pizza.py read; a name ending in ".gz" is read and
// written gzip-compressed, as LAMMPS does. The headers LAMMPS 2022 writes
// with `dump_modify units yes` and `time yes` (ITEM: UNITS, ITEM: TIME
// before ITEM: TIMESTEP) are read; a triclinic box is refused by name.
//
// Recognised columns: id type radius|diameter mass|density x y z | xs ys zs
// (scaled) | xu yu zu (unwrapped), vx vy vz, omegax omegay omegaz, fx fy fz,
// tqx tqy tqz. Other columns are kept in the frame but not interpreted.
// `dump local` files (ITEM: NUMBER OF ENTRIES, ITEM: ENTRIES: one row per
// contact, e.g. LIGGGHTS' compute pair/gran/local) read the same way, the
// frame marked local, its rows entries instead of atoms.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <graindem/core/domain.hpp>
#include <graindem/core/error.hpp>
#include <graindem/io/detail/text.hpp>
#include <graindem/io/detail/text_stream.hpp>
#include <graindem/storage/particles.hpp>

namespace graindem::io {

struct dump_frame {
  std::int64_t timestep = 0;
  std::string units;           // ITEM: UNITS (dump_modify units yes), empty when absent
  std::optional<double> time;  // ITEM: TIME (dump_modify time yes)
  std::array<double, 3> lo{}, hi{};
  std::array<std::string, 3> boundary{"pp", "pp", "pp"};  // LAMMPS flags per axis
  std::vector<std::string> columns;
  std::vector<double> values;  // atoms() rows of columns.size() values
  bool local = false;          // a `dump local` frame: its rows are entries (contacts), not atoms

  std::size_t atoms() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  std::ptrdiff_t column(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == name) return std::ptrdiff_t(c);
    return -1;
  }
  double at(std::size_t row, std::size_t col) const { return values[row * columns.size() + col]; }

  // The domain these box bounds and boundary flags describe: 'p' periodic,
  // 'f' bounded, 's'/'m' (shrink-wrapped) open.
  domain box() const {
    domain d;
    for (std::size_t a = 0; a < 3; ++a) {
      const char f = boundary[a].empty() ? 'p' : boundary[a][0];
      const axis_kind k = f == 'p' ? axis_kind::periodic : f == 'f' ? axis_kind::bounded : axis_kind::open;
      d.axes[a] = {k, lo[a], hi[a]};
    }
    return d;
  }
};

// Reads the frames of a dump file one after another.
class dump_reader {
 public:
  explicit dump_reader(std::string path) : path_(std::move(path)), in_(path_, detail::text_stream::mode::read, "dump file") {}

  std::optional<dump_frame> next() {
    std::string line;
    while (getline(line)) {
      if (detail::trim(line).empty()) continue;
      dump_frame f;
      // LAMMPS writes these before the timestep, in this order, when asked to
      if (detail::trim(line) == "ITEM: UNITS") {
        f.units = std::string(detail::trim(require_line()));
        line = require_line();
      }
      if (detail::trim(line) == "ITEM: TIME") {
        f.time = detail::to_double(detail::trim(require_line()), path_, line_);
        line = require_line();
      }
      if (detail::trim(line) != "ITEM: TIMESTEP") fail("expected 'ITEM: TIMESTEP'", line);
      f.timestep = detail::to_int(detail::trim(require_line()), path_, line_);
      const std::string count = require_line();
      if (detail::trim(count) == "ITEM: NUMBER OF ENTRIES")
        f.local = true;
      else if (detail::trim(count) != "ITEM: NUMBER OF ATOMS")
        fail("expected 'ITEM: NUMBER OF ATOMS' (or ENTRIES, a dump local)", count);
      const std::int64_t n = detail::to_int(detail::trim(require_line()), path_, line_);
      if (n < 0) fail(f.local ? "negative number of entries" : "negative number of atoms", std::to_string(n));
      const std::string box = require_line();
      if (!detail::starts_with(box, "ITEM: BOX BOUNDS")) fail("expected 'ITEM: BOX BOUNDS'", box);
      auto flags = detail::split(std::string_view(box).substr(16));
      for (auto fl : flags)
        if (fl == "xy" || fl == "xz" || fl == "yz")
          fail("a triclinic box (tilt factors xy xz yz) is not supported: graindem's domains are orthogonal", box);
      for (std::size_t a = 0; a < 3 && a < flags.size(); ++a) f.boundary[a] = std::string(flags[a]);
      for (std::size_t a = 0; a < 3; ++a) {
        const std::string b = require_line();
        auto t = detail::split(b);
        if (t.size() < 2) fail("expected two box bounds", b);
        f.lo[a] = detail::to_double(t[0], path_, line_);
        f.hi[a] = detail::to_double(t[1], path_, line_);
      }
      const std::string atoms = require_line();
      const std::string_view item = f.local ? "ITEM: ENTRIES" : "ITEM: ATOMS";
      if (!detail::starts_with(atoms, item)) fail("expected '" + std::string(item) + "'", atoms);
      for (auto c : detail::split(std::string_view(atoms).substr(item.size()))) f.columns.emplace_back(c);
      if (f.columns.empty()) fail("no columns in the " + std::string(item.substr(6)) + " line", atoms);
      // the count is only a claim until the rows are there: reserve a bounded amount
      f.values.reserve(std::size_t(std::min<std::int64_t>(n, 1 << 16)) * f.columns.size());
      for (std::int64_t r = 0; r < n; ++r) {
        const std::string row = require_line();
        auto t = detail::split(row);
        if (t.size() != f.columns.size())
          fail("row has " + std::to_string(t.size()) + " values for " +
                   std::to_string(f.columns.size()) + " columns",
               row);
        for (auto tok : t) f.values.push_back(detail::to_double(tok, path_, line_));
      }
      return f;
    }
    in_.close();  // a gzip file that ended badly is an error, not the end
    return std::nullopt;
  }

 private:
  bool getline(std::string& line) {
    if (!in_.getline(line)) return false;
    ++line_;
    return true;
  }
  std::string require_line() {
    std::string line;
    if (!getline(line))
      throw io_error(graindem::message(path_, ":", line_, ": file ends in the middle of a frame"));
    return line;
  }
  void expect_item(const char* item) {
    const std::string l = require_line();
    if (detail::trim(l) != item) fail(std::string("expected '") + item + "'", l);
  }
  [[noreturn]] void fail(const std::string& what, const std::string& line) const {
    throw io_error(graindem::message(path_, ":", line_, ": ", what, " (found '",
                                             line.substr(0, 80), "')"));
  }

  std::string path_;
  detail::text_stream in_;
  std::size_t line_ = 0;
};

inline std::vector<dump_frame> read_dump(const std::string& path) {
  dump_reader r(path);
  std::vector<dump_frame> frames;
  while (auto f = r.next()) frames.push_back(std::move(*f));
  return frames;
}

// The first frame of a dump file, the rest of it unread.
inline dump_frame read_first_frame(const std::string& path) {
  dump_reader r(path);
  std::optional<dump_frame> first = r.next();
  if (!first) throw io_error(graindem::message("dump file '", path, "' holds no frame"));
  return *first;
}

// The last frame of a dump file (e.g. the settled bed at the end of a preparation run).
inline dump_frame read_last_frame(const std::string& path) {
  dump_reader r(path);
  std::optional<dump_frame> last;
  while (auto f = r.next()) last = std::move(f);
  if (!last) throw io_error(graindem::message("dump file '", path, "' holds no frame"));
  return *last;
}

struct particle_import {
  // Used when the frame has neither a mass nor a density column [kg/m^3].
  std::optional<double> density;
  // Used when the frame has neither a radius nor a diameter column [m].
  std::optional<double> radius;
};

// Particles of a frame, in row order. Ids, types and every state column are
// taken as written; missing velocities are zero.
inline particles to_particles(const dump_frame& f, const particle_import& opt = {}) {
  if (f.local)
    throw io_error(graindem::message("dump frame at step ", f.timestep,
                                             " is a dump local (one row per contact), not a frame of atoms"));
  auto col = [&](const char* n) { return f.column(n); };
  const std::ptrdiff_t cid = col("id"), ctype = col("type");
  const std::ptrdiff_t crad = col("radius"), cdia = col("diameter");
  const std::ptrdiff_t cmass = col("mass"), cdens = col("density");
  if (cid < 0) throw io_error(graindem::message("dump frame at step ", f.timestep, " has no 'id' column"));
  if (crad < 0 && cdia < 0 && !opt.radius)
    throw io_error(graindem::message("dump frame at step ", f.timestep,
                                             " has no 'radius' or 'diameter' column and no radius was given"));
  if (cmass < 0 && cdens < 0 && !opt.density)
    throw io_error(graindem::message("dump frame at step ", f.timestep,
                                             " has no 'mass' or 'density' column and no density was given"));
  std::array<std::ptrdiff_t, 3> cx{}, cs{}, cu{};
  const char* xs[] = {"x", "y", "z"};
  const char* ss[] = {"xs", "ys", "zs"};
  const char* us[] = {"xu", "yu", "zu"};
  for (std::size_t a = 0; a < 3; ++a) {
    cx[a] = col(xs[a]);
    cs[a] = col(ss[a]);
    cu[a] = col(us[a]);
    if (cx[a] < 0 && cs[a] < 0 && cu[a] < 0)
      throw io_error(graindem::message("dump frame at step ", f.timestep, " has no '", xs[a],
                                               "', '", ss[a], "' or '", us[a], "' column"));
  }
  const std::array<std::ptrdiff_t, 3> cv{col("vx"), col("vy"), col("vz")};
  const std::array<std::ptrdiff_t, 3> cw{col("omegax"), col("omegay"), col("omegaz")};
  particles p;
  p.reserve(f.atoms());
  for (std::size_t r = 0; r < f.atoms(); ++r) {
    auto get = [&](std::ptrdiff_t c) { return f.at(r, std::size_t(c)); };
    particle q;
    // ids and types are checked to be whole numbers in range before the
    // conversion (converting one out of range is undefined)
    const double idv = get(cid);
    if (!(idv >= 0 && idv < 9.2e18 && std::floor(idv) == idv))
      throw io_error(graindem::message("dump frame at step ", f.timestep, ", row ", r + 1,
                                               ": id ", idv, " is not a non-negative integer"));
    q.id = static_cast<std::int64_t>(idv);
    if (ctype >= 0) {
      const double t = get(ctype);
      if (!(t >= 1 && t <= 1e6 && std::floor(t) == t))
        throw io_error(graindem::message("dump frame at step ", f.timestep, ", row ", r + 1, ": type ", t,
                                                 " is not a whole number from 1 to a million"));
      q.type = static_cast<int>(t);
    }
    q.radius = crad >= 0 ? get(crad) : cdia >= 0 ? 0.5 * get(cdia) : *opt.radius;
    q.mass = cmass >= 0 ? get(cmass) : sphere_mass(q.radius, cdens >= 0 ? get(cdens) : *opt.density);
    for (std::size_t a = 0; a < 3; ++a) {
      double v;
      if (cx[a] >= 0) v = get(cx[a]);
      else if (cu[a] >= 0) v = get(cu[a]);
      else v = f.lo[a] + get(cs[a]) * (f.hi[a] - f.lo[a]);
      component(q.position, int(a)) = v;
      component(q.velocity, int(a)) = cv[a] >= 0 ? get(cv[a]) : 0.0;
      component(q.angular_velocity, int(a)) = cw[a] >= 0 ? get(cw[a]) : 0.0;
    }
    try {
      p.add(q);
    } catch (const configuration_error& e) {
      throw io_error(graindem::message("dump frame at step ", f.timestep, ", row ", r + 1, ": ",
                                               std::string(e.what()).substr(11)));
    }
  }
  return p;
}

// Writes frames in `dump custom` format with full double precision by default.
// A per-particle column a program computes (force magnitude, virial stress,
// displacement), written after the standard ones.
struct extra_column {
  std::string name;
  const std::vector<double>* values;  // one per particle, in storage order
};

class dump_writer {
 public:
  static std::vector<std::string> default_columns() {
    return {"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"};
  }

  explicit dump_writer(std::string path, std::vector<std::string> columns = default_columns(),
                       int precision = 17)
      : path_(std::move(path)), columns_(std::move(columns)), precision_(precision) {
    static const char* known[] = {"id", "type", "radius", "diameter", "mass", "density", "x", "y", "z",
                                  "vx", "vy", "vz", "omegax", "omegay", "omegaz", "fx", "fy", "fz",
                                  "tqx", "tqy", "tqz"};
    for (const std::string& c : columns_) {
      bool ok = false;
      for (const char* k : known) ok = ok || c == k;
      if (!ok) throw configuration_error(graindem::message("dump column '", c, "' is not known"));
    }
    stream_.emplace(path_, detail::text_stream::mode::write, "dump file");
    out_ = stream_->get();
  }
  dump_writer(const dump_writer&) = delete;
  dump_writer& operator=(const dump_writer&) = delete;
  // Closing in the destructor cannot report a failure: close() does.
  ~dump_writer() = default;

  // Ends the file (for a .gz file, waits for gzip), reporting a failure.
  void close() {
    if (stream_) stream_->close();
    stream_.reset();
    out_ = nullptr;
  }

  void write(const particles& p, const domain& d, std::int64_t step, const std::vector<extra_column>& extra = {}) {
    if (!out_) throw io_error(graindem::message("'", path_, "' is closed"));
    for (const extra_column& e : extra)
      if (!e.values || e.values->size() != p.size())
        throw configuration_error(graindem::message("dump column '", e.name, "' has ",
                                                            e.values ? e.values->size() : 0, " values for ", p.size(),
                                                            " particles"));
    std::fprintf(out_, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\nITEM: BOX BOUNDS",
                 static_cast<long long>(step), p.size());
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const axis_bounds& b = d.axes[std::size_t(a)];
      // an open axis with a declared extent (the channel's y between its end
      // walls) is written as that fixed extent, so a reader gets the channel
      const bool declared = b.kind == axis_kind::open && b.hi > b.lo;
      const char* flag = b.kind == axis_kind::periodic ? "pp" : (b.kind == axis_kind::bounded || declared) ? "ff" : "ss";
      std::fprintf(out_, " %s", flag);
      lo[a] = b.lo;
      hi[a] = b.hi;
      if (b.kind == axis_kind::open && !declared && p.size() > 0) {
        const double* x = p[static_cast<field>(a)];
        lo[a] = *std::min_element(x, x + p.size()) - p.max_radius();
        hi[a] = *std::max_element(x, x + p.size()) + p.max_radius();
      }
    }
    std::fprintf(out_, "\n");
    for (int a = 0; a < 3; ++a) std::fprintf(out_, "%.*g %.*g\n", precision_, lo[a], precision_, hi[a]);
    std::fprintf(out_, "ITEM: ATOMS");
    for (const std::string& c : columns_) std::fprintf(out_, " %s", c.c_str());
    for (const extra_column& e : extra) std::fprintf(out_, " %s", e.name.c_str());
    std::fprintf(out_, "\n");
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t k = 0; k < columns_.size(); ++k) {
        const std::string& c = columns_[k];
        const char* sep = k + 1 < columns_.size() || !extra.empty() ? " " : "\n";
        if (c == "id") std::fprintf(out_, "%lld%s", static_cast<long long>(p.id()[i]), sep);
        else if (c == "type") std::fprintf(out_, "%d%s", p.type()[i], sep);
        else std::fprintf(out_, "%.*g%s", precision_, value(p, i, c), sep);
      }
      for (std::size_t k = 0; k < extra.size(); ++k)
        std::fprintf(out_, "%.*g%s", precision_, (*extra[k].values)[i], k + 1 < extra.size() ? " " : "\n");
    }
    std::fflush(out_);
    if (std::ferror(out_)) throw io_error(graindem::message("writing '", path_, "' failed"));
  }

 private:
  static double value(const particles& p, std::size_t i, const std::string& c) {
    const double r = p.radius(i);
    if (c == "radius") return r;
    if (c == "diameter") return 2 * r;
    if (c == "mass") return p.mass(i);
    if (c == "density") return p.mass(i) / (4.0 * 3.14159265358979323846 / 3.0 * r * r * r);
    static const char* names[] = {"x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz",
                                  "fx", "fy", "fz", "tqx", "tqy", "tqz"};
    for (std::size_t k = 0; k < 15; ++k)
      if (c == names[k]) return p[static_cast<field>(k)][i];
    return 0.0;
  }

  std::string path_;
  std::vector<std::string> columns_;
  int precision_;
  std::optional<detail::text_stream> stream_;
  std::FILE* out_ = nullptr;
};

}  // namespace graindem::io
