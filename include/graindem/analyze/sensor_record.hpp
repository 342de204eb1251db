#pragma once
// The time series of a shock run's in-situ sensors, in memory and on disk.
//
// A record holds, per sample, the time, every grid quantity of every bin,
// the column heights and the tracers. Grid values and heights are stored as
// float32: the paper's 1.5 s run (2 m x 20 cm, 16,000 bins, 376 samples,
// 24 quantities with the authors' measures) is 578 MB, where text would be
// several gigabytes.
//
// File (.gdsn), written as the run goes so a stopped run keeps its samples:
//   "GDSENSOR"  u32 version  u32 byte-order mark 0x01020304
//   u64 n  header payload (n bytes)  u64 FNV-1a checksum
//   per sample: u64 n  record payload (n bytes)  u64 FNV-1a checksum
// The header names the grid, columns, tracers, the quantities in order and a
// free text of "key value" lines (the run's parameters). A reader refuses a
// wrong magic, version or byte order, a checksum mismatch and a truncated
// record, naming the sample and byte offset; it can keep the complete
// samples before a truncated tail (a run that stopped while writing).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <graindem/analyze/sensors.hpp>
#include <graindem/analyze/tracked_columns.hpp>
#include <graindem/core/error.hpp>
#include <graindem/io/binary_archive.hpp>
#include <graindem/io/checkpoint.hpp>

namespace graindem::analyze {

// "key value" lines as a map (the meta text of records and prepared beds).
inline std::map<std::string, std::string> parse_meta(const std::string& text) {
  std::map<std::string, std::string> m;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto sp = line.find(' ');
    if (sp != std::string::npos) m[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return m;
}

inline constexpr char sensor_magic[8] = {'G', 'D', 'S', 'E', 'N', 'S', 'O', 'R'};
// 2: the header lists the tracked column ids and every sample their heights
// (tracked_columns); 3: the header says whether the grid holds the authors'
// measures (grid_spec::inside_bins); 4: every sample also holds the tracked
// heights under the authors' cut (tracked_columns::authors_heights).
// Versions 1 to 3 are still read.
inline constexpr std::uint32_t sensor_version = 4;

// The grid quantities a record holds, in order (units in docs/sensors.md).
inline std::vector<std::string> grid_quantity_names(bool packing, bool inside_bins = false) {
  std::vector<std::string> q{"count", "force", "force_y", "overlap", "vx",  "vy",  "vz",
                             "speed", "sxx",   "syy",     "szz",     "sxy", "sxz", "syz"};
  if (packing) q.push_back("phi");
  if (inside_bins)
    for (const char* n : {"overlap_pp", "count_in", "force_in", "force_y_in", "overlap_in", "overlap_pp_in", "vx_in",
                          "vy_in", "vz_in", "speed_in"})
      q.push_back(n);
  return q;
}

struct record_layout {
  grid_spec grid{};
  column_spec columns{};
  std::size_t top = 0;                 // N_h used by the columns
  std::vector<std::int64_t> tracer_ids{};
  std::string meta{};                  // "key value" lines
  // the ids whose heights each column follows (columns x N_h, -1 for none;
  // empty: no tracked heights), chosen at t = 0 (tracked_columns)
  std::vector<std::int64_t> tracked_ids{};
  std::size_t ny() const { return sensor_grid(grid).ny(); }
  std::size_t nz() const { return sensor_grid(grid).nz(); }
  std::size_t column_count() const { return sensor_columns(columns).columns(); }
  std::vector<std::string> quantities() const { return grid_quantity_names(grid.packing, grid.inside_bins); }
};

class sensor_record {
 public:
  sensor_record() = default;
  explicit sensor_record(record_layout l)
      : layout_(std::move(l)), ny_(layout_.ny()), nz_(layout_.nz()), nc_(layout_.column_count()),
        names_(layout_.quantities()) {}

  const record_layout& layout() const { return layout_; }
  std::size_t ny() const { return ny_; }
  std::size_t nz() const { return nz_; }
  std::size_t bins() const { return ny_ * nz_; }
  std::size_t columns() const { return nc_; }
  std::size_t samples() const { return times_.size(); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<std::string>& quantity_names() const { return names_; }
  bool has_quantity(const std::string& name) const {
    return std::find(names_.begin(), names_.end(), name) != names_.end();
  }

  // Index of a grid quantity; an unknown name is an error that lists the known.
  std::size_t quantity(const std::string& name) const {
    for (std::size_t q = 0; q < names_.size(); ++q)
      if (names_[q] == name) return q;
    std::string known;
    for (const auto& n : names_) known += " " + n;
    throw configuration_error(graindem::message("sensor record: no quantity '", name, "'; it has", known));
  }
  double y_center(std::size_t j) const { return layout_.grid.y_lo + (double(j) + 0.5) * layout_.grid.bin; }
  double z_center(std::size_t k) const { return layout_.grid.z_lo + (double(k) + 0.5) * layout_.grid.bin; }
  double column_center(std::size_t c) const {
    return layout_.columns.y_lo + (double(c) + 0.5) * layout_.columns.bin;
  }

  double value(std::size_t sample, std::size_t q, std::size_t bin) const {
    return double(grid_[(sample * names_.size() + q) * bins() + bin]);
  }
  // One bin's quantity over time.
  std::vector<double> series(std::size_t q, std::size_t bin) const {
    std::vector<double> s(samples());
    for (std::size_t k = 0; k < s.size(); ++k) s[k] = value(k, q, bin);
    return s;
  }
  double height(std::size_t sample, std::size_t c) const { return double(heights_[sample * nc_ + c]); }
  std::vector<double> height_series(std::size_t c) const {
    std::vector<double> s(samples());
    for (std::size_t k = 0; k < s.size(); ++k) s[k] = height(k, c);
    return s;
  }
  // Heights of the same particles, chosen at t = 0 (tracked_columns); NaN
  // without them (a version 1 record, or a layout without tracked ids).
  bool has_tracked() const { return !layout_.tracked_ids.empty(); }
  double tracked_height(std::size_t sample, std::size_t c) const {
    return has_tracked() ? double(tracked_[sample * nc_ + c]) : std::nan("");
  }
  std::vector<double> tracked_height_series(std::size_t c) const {
    std::vector<double> s(samples());
    for (std::size_t k = 0; k < s.size(); ++k) s[k] = tracked_height(k, c);
    return s;
  }
  // The same particles' heights under the authors' cut (no cut at t = 0,
  // MATLAB's N - 1 sigma later): records from version 4 on.
  bool has_tracked_authors() const { return has_tracked() && version_ >= 4; }
  std::vector<double> tracked_authors_height_series(std::size_t c) const {
    std::vector<double> s(samples(), std::nan(""));
    if (has_tracked_authors())
      for (std::size_t k = 0; k < s.size(); ++k) s[k] = double(tracked_authors_[k * nc_ + c]);
    return s;
  }
  const tracer_sample& tracer(std::size_t sample, std::size_t t) const {
    return tracers_[sample * layout_.tracer_ids.size() + t];
  }

  // tracked_authors: the tracked heights under the authors' cut (empty: NaN).
  void append(const grid_sample& g, const std::vector<double>& heights, const std::vector<tracer_sample>& tr,
              const std::vector<double>& tracked = {}, const std::vector<double>& tracked_authors = {}) {
    if (!tracked_authors.empty() && tracked_authors.size() != tracked.size())
      throw configuration_error(graindem::message("sensor record: ", tracked_authors.size(),
                                                          " tracked heights under the authors' cut for ",
                                                          tracked.size(), " tracked heights"));
    if (g.count.size() != bins() || heights.size() != nc_ || tr.size() != layout_.tracer_ids.size() ||
        (layout_.grid.packing && g.phi.size() != bins()) || tracked.size() != (has_tracked() ? nc_ : 0) ||
        (layout_.grid.inside_bins && (g.overlap_pp.size() != bins() || g.inside.count.size() != bins())))
      throw configuration_error(graindem::message("sensor record: a sample of ", g.count.size(), " bins, ",
                                                          heights.size(), " columns, ", tr.size(), " tracers and ",
                                                          tracked.size(), " tracked heights does not fit the record's ",
                                                          bins(), ", ", nc_, ", ", layout_.tracer_ids.size(), " and ",
                                                          has_tracked() ? nc_ : 0,
                                                          layout_.grid.inside_bins ? " (with the wholly-inside measures)" : ""));
    times_.push_back(g.time);
    const std::size_t nb = bins();
    auto put = [&](const std::vector<double>& v) {
      for (std::size_t b = 0; b < nb; ++b) grid_.push_back(float(v[b]));
    };
    for (std::size_t b = 0; b < nb; ++b) grid_.push_back(float(g.count[b]));
    for (const auto* v : {&g.force, &g.force_y, &g.overlap, &g.vx, &g.vy, &g.vz, &g.speed}) put(*v);
    for (const auto& v : g.stress) put(v);
    if (layout_.grid.packing) put(g.phi);
    if (layout_.grid.inside_bins) {
      put(g.overlap_pp);
      for (const std::vector<double>* v : g.inside.all()) put(*v);
    }
    for (double h : heights) heights_.push_back(float(h));
    for (double h : tracked) tracked_.push_back(float(h));
    if (has_tracked())
      for (std::size_t c = 0; c < nc_; ++c)
        tracked_authors_.push_back(tracked_authors.empty() ? std::nanf("") : float(tracked_authors[c]));
    tracers_.insert(tracers_.end(), tr.begin(), tr.end());
  }

  // ---- file ------------------------------------------------------------------
  io::binary_writer header_bytes() const {
    io::binary_writer w;
    const grid_spec& g = layout_.grid;
    for (double v : {g.y_lo, g.y_hi, g.z_lo, g.z_hi, g.bin, g.width}) w.put(v);
    w.put(std::uint8_t(g.packing));
    const column_spec& c = layout_.columns;
    for (double v : {c.y_lo, c.y_hi, c.bin, c.width}) w.put(v);
    w.put(std::uint64_t(c.top));
    w.put(std::uint64_t(layout_.top));
    w.put_array(layout_.tracer_ids);
    w.put(std::uint64_t(names_.size()));
    for (const auto& n : names_) w.put_string(n);
    w.put_string(layout_.meta);
    w.put_array(layout_.tracked_ids);
    w.put(std::uint8_t(g.inside_bins));
    return w;
  }
  io::binary_writer sample_bytes(std::size_t k) const {
    io::binary_writer w;
    w.put(times_[k]);
    const std::size_t per = names_.size() * bins();
    const auto* g = grid_.data() + k * per;
    w.put_array(std::vector<float>(g, g + per));
    const auto* h = heights_.data() + k * nc_;
    w.put_array(std::vector<float>(h, h + nc_));
    for (std::size_t t = 0; t < layout_.tracer_ids.size(); ++t) {
      const tracer_sample& s = tracer(k, t);
      w.put(s.id);
      for (const vec3d& v : {s.position, s.velocity, s.force}) w.put(v);
      w.put(std::uint8_t(s.present));
    }
    if (has_tracked()) {
      const auto* t = tracked_.data() + k * nc_;
      w.put_array(std::vector<float>(t, t + nc_));
      // (NaN for a record read from an older version: this file is version 4)
      const auto* a = tracked_authors_.data() + k * nc_;
      w.put_array(std::vector<float>(a, a + nc_));
    }
    return w;
  }

  void write(const std::string& path) const {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw io_error(graindem::message("cannot open '", path, "' for writing"));
    write_header(out);
    for (std::size_t k = 0; k < samples(); ++k) write_block(out, sample_bytes(k));
    if (!out.flush()) throw io_error(graindem::message("writing '", path, "' failed"));
  }
  void write_header(std::ostream& out) const {
    out.write(sensor_magic, 8);
    const std::uint32_t version = sensor_version, bom = io::checkpoint_byte_order;
    out.write(reinterpret_cast<const char*>(&version), 4);
    out.write(reinterpret_cast<const char*>(&bom), 4);
    write_block(out, header_bytes());
  }
  static void write_block(std::ostream& out, const io::binary_writer& w) {
    const std::uint64_t n = w.size(), sum = io::fnv1a64_more(io::fnv1a64_begin, w);
    out.write(reinterpret_cast<const char*>(&n), 8);
    w.for_each_block([&](const unsigned char* d, std::size_t k) { out.write(reinterpret_cast<const char*>(d), std::streamsize(k)); });
    out.write(reinterpret_cast<const char*>(&sum), 8);
  }

  // Reads a record file. keep_complete: a truncated last sample (a run that
  // stopped while writing) is dropped instead of refused; corruption is
  // always refused.
  static sensor_record read(const std::string& path, bool keep_complete = false, std::size_t* dropped = nullptr) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw io_error(graindem::message("cannot open sensor record '", path, "'"));
    const std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    auto fail = [&](const std::string& why) -> void { throw io_error(graindem::message(path, ": ", why)); };
    if (bytes.size() < 16 || std::memcmp(bytes.data(), sensor_magic, 8) != 0)
      fail("not a graindem sensor record (no GDSENSOR header)");
    std::uint32_t version, bom;
    std::memcpy(&version, bytes.data() + 8, 4);
    std::memcpy(&bom, bytes.data() + 12, 4);
    if (bom != io::checkpoint_byte_order) fail("written on a machine of the other byte order");
    if (version < 1 || version > sensor_version)
      fail(graindem::detail::concat("format version ", version, ", this build reads versions 1 to ", sensor_version));
    std::size_t pos = 16;
    // One block: size, payload, checksum; false at a truncated block.
    auto block = [&](const char* what, std::size_t index, const unsigned char*& data, std::uint64_t& n) {
      if (bytes.size() - pos < 8) return false;
      std::memcpy(&n, bytes.data() + pos, 8);
      if (n > bytes.size() - pos - 8 || bytes.size() - pos - 8 - n < 8) return false;
      data = bytes.data() + pos + 8;
      std::uint64_t sum;
      std::memcpy(&sum, data + n, 8);
      if (io::fnv1a64(data, std::size_t(n)) != sum)
        fail(graindem::detail::concat(what, " ", index, " at byte ", pos, ": checksum mismatch, the file is corrupted"));
      pos += std::size_t(n) + 16;
      return true;
    };
    const unsigned char* data = nullptr;
    std::uint64_t n = 0;
    if (!block("header", 0, data, n)) fail("the header is truncated");
    io::binary_reader h(data, std::size_t(n), path);
    record_layout l;
    for (double* v : {&l.grid.y_lo, &l.grid.y_hi, &l.grid.z_lo, &l.grid.z_hi, &l.grid.bin, &l.grid.width})
      *v = h.get<double>("grid");
    l.grid.packing = h.get<std::uint8_t>("grid packing") != 0;
    for (double* v : {&l.columns.y_lo, &l.columns.y_hi, &l.columns.bin, &l.columns.width})
      *v = h.get<double>("columns");
    l.columns.top = std::size_t(h.get<std::uint64_t>("column top"));
    l.top = std::size_t(h.get<std::uint64_t>("N_h"));
    h.get_array(l.tracer_ids, "tracer ids");
    const std::uint64_t nq = h.get<std::uint64_t>("quantity count");
    std::vector<std::string> names;
    for (std::uint64_t q = 0; q < nq && q < 64; ++q) names.push_back(h.get_string("quantity name"));
    l.meta = h.get_string("meta");
    if (version >= 2) h.get_array(l.tracked_ids, "tracked column ids");
    if (version >= 3) l.grid.inside_bins = h.get<std::uint8_t>("grid inside bins") != 0;
    sensor_record r(l);
    r.version_ = version;
    if (!l.tracked_ids.empty() && l.tracked_ids.size() != r.nc_ * l.top)
      fail(graindem::detail::concat("the header tracks ", l.tracked_ids.size(), " ids for ", r.nc_, " columns of ", l.top));
    if (names != r.names_) fail("the quantities in the header are not this version's");
    const std::size_t nb = r.bins(), nt = l.tracer_ids.size();
    std::size_t k = 0;
    while (pos < bytes.size()) {
      const std::size_t at = pos;
      if (!block("sample", k, data, n)) {
        if (!keep_complete)
          fail(graindem::detail::concat("sample ", k, " at byte ", at, " is truncated (the file ends at byte ",
                                        bytes.size(), "); the ", k,
                                        " samples before it are complete: read with keep_complete to use them"));
        if (dropped) *dropped = bytes.size() - at;
        break;
      }
      io::binary_reader s(data, std::size_t(n), path);
      r.times_.push_back(s.get<double>("sample time"));
      std::vector<float> g, hh;
      s.get_array(g, "grid values");
      s.get_array(hh, "column heights");
      if (g.size() != nq * nb || hh.size() != r.nc_)
        fail(graindem::detail::concat("sample ", k, " holds ", g.size(), " grid values and ", hh.size(),
                                      " heights, the header announces ", nq * nb, " and ", r.nc_));
      r.grid_.insert(r.grid_.end(), g.begin(), g.end());
      r.heights_.insert(r.heights_.end(), hh.begin(), hh.end());
      for (std::size_t t = 0; t < nt; ++t) {
        tracer_sample ts{};
        ts.id = s.get<std::int64_t>("tracer id");
        ts.position = s.get<vec3d>("tracer position");
        ts.velocity = s.get<vec3d>("tracer velocity");
        ts.force = s.get<vec3d>("tracer force");
        ts.present = s.get<std::uint8_t>("tracer present") != 0;
        r.tracers_.push_back(ts);
      }
      if (r.has_tracked()) {
        std::vector<float> th;
        s.get_array(th, "tracked heights");
        if (th.size() != r.nc_)
          fail(graindem::detail::concat("sample ", k, " holds ", th.size(), " tracked heights for ", r.nc_, " columns"));
        r.tracked_.insert(r.tracked_.end(), th.begin(), th.end());
        if (version >= 4) {
          s.get_array(th, "tracked heights under the authors' cut");
          if (th.size() != r.nc_)
            fail(graindem::detail::concat("sample ", k, " holds ", th.size(), " tracked heights under the authors' cut for ",
                                          r.nc_, " columns"));
        } else {
          th.assign(r.nc_, std::nanf(""));
        }
        r.tracked_authors_.insert(r.tracked_authors_.end(), th.begin(), th.end());
      }
      ++k;
    }
    return r;
  }

  // The meta text as a map ("key value" per line).
  std::map<std::string, std::string> meta() const { return parse_meta(layout_.meta); }
  // The format version it was read in (this build's for a record made here).
  std::uint32_t version() const { return version_; }

  // Keeps the first n samples (a run resumed from a checkpoint taken then).
  void keep_first(std::size_t n) {
    if (n > samples())
      throw configuration_error(graindem::message("sensor record: ", n, " samples asked for, it holds ", samples()));
    times_.resize(n);
    grid_.resize(n * names_.size() * bins());
    heights_.resize(n * nc_);
    tracked_.resize(has_tracked() ? n * nc_ : 0);
    tracked_authors_.resize(has_tracked() ? n * nc_ : 0);
    tracers_.resize(n * layout_.tracer_ids.size());
  }
  // Bytes of the file up to and including sample n - 1 (every sample block
  // has the same size: the layout fixes it).
  std::uint64_t file_size_through(std::size_t n) const {
    std::uint64_t size = 16 + 16 + header_bytes().size();
    if (n > 0) size += std::uint64_t(n) * (16 + sample_bytes(0).size());
    return size;
  }

 private:
  record_layout layout_;
  std::size_t ny_ = 0, nz_ = 0, nc_ = 0;
  std::vector<std::string> names_;
  std::vector<double> times_;
  std::vector<float> grid_, heights_, tracked_, tracked_authors_;
  std::vector<tracer_sample> tracers_;
  std::uint32_t version_ = sensor_version;
};

// The sensors of a run: grid, columns and tracers sampled on a schedule into
// a record, streamed to a file as they are taken when a path is given.
class sensor_set {
 public:
  // N_h is fixed here from the particles' mean radius (unless the layout's
  // columns name it), so it stays the same for the whole run.
  sensor_set(record_layout l, const particles& p, sampling when, std::string path = {})
      : grid_(l.grid), columns_(fixed_top(l, p)), tracers_(l.tracer_ids), tracked_(tracked_of(l)), when_(when),
        record_(l), path_(std::move(path)) {
    if (!path_.empty()) {
      out_ = std::make_unique<std::ofstream>(path_, std::ios::binary | std::ios::trunc);
      if (!*out_) throw io_error(graindem::message("cannot open '", path_, "' for writing"));
      record_.write_header(*out_);
      out_->flush();
    }
  }

  // Samples when due. Times in the record are measured from t0, the shock's
  // start (simulation time t0 is sample time 0).
  // Goes on with the record at `path` of a run resumed from a checkpoint
  // taken when it held `samples` samples: those are read back (checksums
  // verified), anything the file holds after them is cut away, and new
  // samples are appended, so the file is the one an unbroken run writes.
  static sensor_set resume(const std::string& path, sampling when, std::size_t samples) {
    sensor_record r = sensor_record::read(path, true);
    if (r.version() != sensor_version)
      throw io_error(graindem::message("sensor record '", path, "' is in format version ", r.version(),
                                               "; this build appends only to version ", sensor_version,
                                               " records: go on with the graindem that began the run, or start again"));
    if (r.samples() < samples)
      throw io_error(graindem::message("sensor record '", path, "' holds ", r.samples(),
                                               " complete samples; the checkpoint it is resumed with was taken after ",
                                               samples));
    r.keep_first(samples);
    std::filesystem::resize_file(path, r.file_size_through(samples));
    return sensor_set(std::move(r), when, path);
  }
  // The same record, in memory only (the processes of a distributed run that do not write it).
  static sensor_set read_only(const std::string& path, sampling when, std::size_t samples) {
    sensor_record r = sensor_record::read(path, true);
    if (r.samples() < samples)
      throw io_error(graindem::message("sensor record '", path, "' holds ", r.samples(),
                                               " complete samples, fewer than the checkpoint's ", samples));
    r.keep_first(samples);
    return sensor_set(std::move(r), when, std::string{});
  }

  template <class Sim>
  bool observe(const Sim& sim, double t0) {
    if (!when_.due(sim.time() - t0, sim.dt())) return false;
    take(sim, t0);
    return true;
  }
  template <class Sim>
  void take(const Sim& sim, double t0) {
    grid_sample g = grid_.sample(sim);
    g.time = sim.time() - t0;
    std::vector<double> tracked, tracked_authors;
    if (record_.has_tracked()) {
      const std::vector<double> z = tracked_.gathered_slot_heights(sim);
      tracked = tracked_.heights(z);
      tracked_authors = tracked_.authors_heights(z, record_.samples() == 0);
    }
    record_.append(g, columns_.sample_of(sim, columns_.top_count(1.0)), tracers_.sample_of(sim), tracked,
                   tracked_authors);
    if (out_) {
      sensor_record::write_block(*out_, record_.sample_bytes(record_.samples() - 1));
      if (!out_->flush()) throw io_error(graindem::message("writing sensor record '", path_, "' failed"));
    }
  }
  const sensor_record& record() const { return record_; }
  const sensor_grid& grid() const { return grid_; }
  const sensor_columns& columns() const { return columns_; }

 private:
  sensor_set(sensor_record r, sampling when, std::string path)
      : grid_(r.layout().grid), columns_(r.layout().columns), tracers_(r.layout().tracer_ids),
        tracked_(tracked_of(r.layout())), when_(when), record_(std::move(r)), path_(std::move(path)) {
    if (path_.empty()) return;
    out_ = std::make_unique<std::ofstream>(path_, std::ios::binary | std::ios::app);
    if (!*out_) throw io_error(graindem::message("cannot open '", path_, "' to append to it"));
  }
  static tracked_columns tracked_of(const record_layout& l) {
    if (l.tracked_ids.empty()) return {};
    return tracked_columns(l.columns, l.tracked_ids.size() / sensor_columns(l.columns).columns(), l.tracked_ids);
  }
  static column_spec fixed_top(record_layout& l, const particles& p) {
    l.top = sensor_columns(l.columns).top_count(p);
    l.columns.top = l.top;
    return l.columns;
  }

  sensor_grid grid_;
  sensor_columns columns_;
  tracers tracers_;
  tracked_columns tracked_;
  sampling when_;
  sensor_record record_;
  std::string path_;
  std::unique_ptr<std::ofstream> out_;
};

}  // namespace graindem::analyze
