#pragma once
// Checkpoint files: named binary sections (the simulation, random streams,
// a program's own progress) behind a versioned, checksummed header.
//
//   offset  size  content
//   0       8     magic "GDCKPT\r\n" (\r\n exposes a text-mode transfer)
//   8       4     format version (1)
//   12      4     byte-order mark 0x01020304 as written by the writer
//   16      8     payload size in bytes
//   24      8     FNV-1a 64 checksum of the payload
//   32      ...   payload: section count, then per section a name and bytes
//
// A file is written to "<path>.partial" and renamed into place, so a crash
// mid-write never leaves a truncated checkpoint under the final name. The
// reader refuses any file whose magic, version, byte order, size or checksum
// is wrong, with a message saying which.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <graindem/core/error.hpp>
#include <graindem/io/binary_archive.hpp>

namespace graindem::io {

inline constexpr char checkpoint_magic[8] = {'G', 'D', 'C', 'K', 'P', 'T', '\r', '\n'};
inline constexpr std::uint32_t checkpoint_version = 1;
inline constexpr std::uint32_t checkpoint_byte_order = 0x01020304;

// FNV-1a 64, which can be computed piece by piece: fnv1a64_more(h, ...)
// over consecutive pieces, from fnv1a64_begin, gives the hash of the whole.
inline constexpr std::uint64_t fnv1a64_begin = 0xcbf29ce484222325ULL;
inline std::uint64_t fnv1a64_more(std::uint64_t h, const unsigned char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= data[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}
inline std::uint64_t fnv1a64_more(std::uint64_t h, const binary_writer& w) {
  w.for_each_block([&](const unsigned char* d, std::size_t n) { h = fnv1a64_more(h, d, n); });
  return h;
}
inline std::uint64_t fnv1a64(const unsigned char* data, std::size_t n) { return fnv1a64_more(fnv1a64_begin, data, n); }

// An archive writer that sends its bytes on as they come: to a file,
// hashing them (FNV-1a 64), or nowhere, only counting them. A checkpoint
// section made by one is never held in memory whole (see
// checkpoint_writer::section_from).
class stream_writer : public byte_encoder<stream_writer> {
 public:
  // Counts only.
  stream_writer() = default;
  stream_writer(std::ostream& out, std::uint64_t& hash) : out_(&out), hash_(&hash) {}
  stream_writer(const stream_writer&) = delete;
  stream_writer& operator=(const stream_writer&) = delete;
  ~stream_writer() { flush(); }

  // Raw bytes, as another writer made them.
  void put_bytes(const unsigned char* b, std::size_t n) { append(b, n); }

  std::uint64_t size() const { return size_; }
  void flush() {
    if (!out_ || used_ == 0) return;
    *hash_ = fnv1a64_more(*hash_, buffer_.data(), used_);
    out_->write(reinterpret_cast<const char*>(buffer_.data()), std::streamsize(used_));
    used_ = 0;
  }

 private:
  friend class byte_encoder<stream_writer>;
  void append(const unsigned char* b, std::size_t n) {
    size_ += n;
    if (!out_) return;
    if (buffer_.empty()) buffer_.resize(std::size_t(1) << 20);
    while (n > 0) {
      const std::size_t take = std::min(n, buffer_.size() - used_);
      std::memcpy(buffer_.data() + used_, b, take);
      used_ += take;
      b += take;
      n -= take;
      if (used_ == buffer_.size()) flush();
    }
  }

  std::ostream* out_ = nullptr;
  std::uint64_t* hash_ = nullptr;
  std::vector<unsigned char> buffer_;
  std::size_t used_ = 0;
  std::uint64_t size_ = 0;
};

class checkpoint_writer {
 public:
  // The writer of the named section (created on first use).
  binary_writer& section(const std::string& name) {
    if (streamed_.count(name)) throw configuration_error(graindem::message("checkpoint section '", name, "' is made twice"));
    return sections_[name];
  }
  // A section made when the file is written, by fill(stream_writer&),
  // straight into the file: called twice, once to count its bytes (the
  // header and the section's size come before them) and once to write
  // them, so fill must write the same bytes both times (a simulation's
  // save_state does) and what it reads must live until write(). For the
  // large sections (a paper-scale bed's simulation is 235 MB), which are
  // then never held in memory.
  template <class F>
  void section_from(const std::string& name, F fill) {
    if (sections_.count(name) || streamed_.count(name))
      throw configuration_error(graindem::message("checkpoint section '", name, "' is made twice"));
    streamed_.emplace(name, std::function<void(stream_writer&)>(std::move(fill)));
  }

  // The payload goes to the file piece by piece (its size computed first,
  // its checksum as it goes, written into the header at the end), never
  // copied whole.
  void write(const std::string& path) const {
    // the sections in name order, as one map of them would hold them
    std::map<std::string, std::uint64_t> sizes;
    for (const auto& [name, w] : sections_) sizes[name] = w.size();
    for (const auto& [name, fill] : streamed_) {
      stream_writer counter;
      fill(counter);
      sizes[name] = counter.size();
    }
    // the payload: section count, then per section its name and its bytes (each with its size)
    std::uint64_t size = 8;
    for (const auto& [name, n] : sizes) size += 8 + name.size() + 8 + n;
    const std::string partial = path + ".partial";
    // a write that fails (a full disk) leaves neither a partial file taking
    // the space nor any change to `path`: the checkpoint there stays whole
    struct remove_unless_done {
      const std::string& file;
      bool done = false;
      ~remove_unless_done() {
        std::error_code ignored;
        if (!done) std::filesystem::remove(file, ignored);
      }
    } cleanup{partial};
    {
      std::ofstream out(partial, std::ios::binary | std::ios::trunc);
      if (!out) throw io_error(graindem::message("cannot create checkpoint file ", partial));
      binary_writer head;
      for (char c : checkpoint_magic) head.put(c);
      head.put(checkpoint_version);
      head.put(checkpoint_byte_order);
      head.put(size);
      head.put(std::uint64_t(0));  // the checksum, once known
      head.for_each_block([&](const unsigned char* d, std::size_t n) { out.write(reinterpret_cast<const char*>(d), std::streamsize(n)); });
      std::uint64_t checksum = fnv1a64_begin;
      {
        stream_writer payload(out, checksum);
        payload.put(std::uint64_t(sizes.size()));
        for (const auto& [name, n] : sizes) {
          payload.put_string(name);
          payload.put(n);
          if (const auto it = sections_.find(name); it != sections_.end()) {
            it->second.for_each_block([&](const unsigned char* d, std::size_t k) { payload.put_bytes(d, k); });
          } else {
            const std::uint64_t before = payload.size();
            streamed_.at(name)(payload);
            if (payload.size() - before != n)
              throw io_error(graindem::message("checkpoint section '", name, "' wrote ", payload.size() - before,
                                                       " bytes the second time, ", n, " the first"));
          }
        }
      }
      out.seekp(24);
      out.write(reinterpret_cast<const char*>(&checksum), 8);
      out.flush();
      if (!out) throw io_error(graindem::message("writing checkpoint file ", partial, " failed (disk full?)"));
    }
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
    if (ec) throw io_error(graindem::message("cannot move ", partial, " to ", path, ": ", ec.message()));
    cleanup.done = true;
  }

 private:
  std::map<std::string, binary_writer> sections_;
  std::map<std::string, std::function<void(stream_writer&)>> streamed_;
};

class checkpoint_reader {
 public:
  explicit checkpoint_reader(std::string path) : path_(std::move(path)) {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw io_error(graindem::message("cannot open checkpoint file ", path_));
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0);
    constexpr std::size_t head_size = 32;
    if (size < std::streamoff(head_size))
      throw io_error(graindem::message(path_, ": ", size, " bytes is too short for a checkpoint header (truncated?)"));
    unsigned char head[head_size];
    in.read(reinterpret_cast<char*>(head), head_size);
    if (std::memcmp(head, checkpoint_magic, 8) != 0)
      throw io_error(graindem::message(path_, " is not a graindem checkpoint (wrong magic bytes)"));
    std::uint32_t version, order;
    std::uint64_t payload_size, checksum;
    std::memcpy(&version, head + 8, 4);
    std::memcpy(&order, head + 12, 4);
    std::memcpy(&payload_size, head + 16, 8);
    std::memcpy(&checksum, head + 24, 8);
    if (order != checkpoint_byte_order)
      throw io_error(graindem::message(path_, " was written on a machine of the other byte order; "
                                     "convert it there (e.g. to a LAMMPS dump) to move it"));
    if (version != checkpoint_version)
      throw io_error(graindem::message(path_, " has checkpoint format version ", version, "; this graindem reads version ",
                                     checkpoint_version));
    if (payload_size != std::uint64_t(size) - head_size)
      throw io_error(graindem::message(path_, ": the header announces ", payload_size, " bytes of content, the file holds ",
                                     std::uint64_t(size) - head_size, " (truncated or appended to)"));
    // the checksum over the file, a piece at a time (the sections are read
    // from the file when asked for, never held whole)
    {
      std::vector<unsigned char> piece(std::size_t(1) << 20);
      std::uint64_t h = fnv1a64_begin, left = payload_size;
      while (left > 0) {
        const std::size_t n = std::size_t(std::min<std::uint64_t>(left, piece.size()));
        in.read(reinterpret_cast<char*>(piece.data()), std::streamsize(n));
        if (!in) throw io_error(graindem::message(path_, ": reading the content failed"));
        h = fnv1a64_more(h, piece.data(), n);
        left -= n;
      }
      if (h != checksum) throw io_error(graindem::message(path_, ": checksum mismatch, the file is corrupted"));
    }
    in.close();
    file_ = std::make_shared<std::ifstream>(path_, std::ios::binary);
    if (!*file_) throw io_error(graindem::message("cannot open checkpoint file ", path_));
    binary_reader r(file_, head_size, std::size_t(payload_size), path_);
    const auto n = r.get<std::uint64_t>("section count");
    if (n > 4096) r.fail(graindem::detail::concat(n, " sections is not plausible"));
    for (std::uint64_t k = 0; k < n; ++k) {
      std::string name = r.get_string("section name");
      const auto len = r.get<std::uint64_t>("section size");
      if (len > payload_size - r.position()) r.fail("a section runs past the end of the file");
      if (sections_.count(name)) r.fail(graindem::detail::concat("section '", name.substr(0, 40), "' appears twice"));
      sections_[name] = {head_size + r.position(), std::size_t(len)};
      r.skip(std::size_t(len), "section bytes");
    }
    if (!r.at_end()) r.fail("unread bytes after the last section");
  }

  bool has(const std::string& name) const { return sections_.count(name) != 0; }

  // A reader over the named section.
  binary_reader section(const std::string& name) const {
    const auto it = sections_.find(name);
    if (it == sections_.end())
      throw io_error(graindem::message(path_, " has no section '", name, "'"));
    return binary_reader(file_, it->second.first, it->second.second, path_ + " [" + name + "]");
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::shared_ptr<std::ifstream> file_;
  // each section's offset in the file and size
  std::map<std::string, std::pair<std::uint64_t, std::size_t>> sections_;
};

// The simulation's section of a checkpoint: a serial run's written straight
// into the file when it is written (so sim must live until then), a
// distributed run's gathered now (its save is collective; process 0
// holds the whole bed).
template <class Sim>
void put_simulation(checkpoint_writer& w, const Sim& sim) {
  if (sim.decomposition().size() == 1)
    w.section_from("simulation", [&sim](stream_writer& out) { sim.save_state(out); });
  else
    sim.save_state(w.section("simulation"));
}

// Writes a simulation (and nothing else) to a checkpoint file.
// (A distributed simulation's save is collective: every process calls it.)
template <class Sim>
void save_checkpoint(const std::string& path, Sim&& sim) {
  checkpoint_writer w;
  put_simulation(w, sim);
  // a distributed simulation gathers the whole bed on process 0, which writes it
  if (sim.decomposition().rank() != 0) return;
  w.write(path);
}

// Restores a simulation of the same composition from a checkpoint file.
template <class Sim>
void load_checkpoint(const std::string& path, Sim& sim) {
  checkpoint_reader r(path);
  binary_reader s = r.section("simulation");
  sim.load_state(s);
  if (!s.at_end()) s.fail("unread data after the simulation state");
}

}  // namespace graindem::io
