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
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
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

class checkpoint_writer {
 public:
  // The writer of the named section (created on first use).
  binary_writer& section(const std::string& name) { return sections_[name]; }

  // The payload goes to the file piece by piece (its size and checksum
  // computed over the pieces first), never copied whole.
  void write(const std::string& path) const {
    // the payload: section count, then per section its name and its bytes (each with its size)
    binary_writer directory;
    directory.put(std::uint64_t(sections_.size()));
    std::uint64_t size = directory.size(), checksum = fnv1a64_begin;
    checksum = fnv1a64_more(checksum, directory);
    std::map<std::string, binary_writer> names;
    for (const auto& [name, w] : sections_) {
      binary_writer& n = names[name];
      n.put_string(name);
      n.put(std::uint64_t(w.size()));
      size += n.size() + w.size();
      checksum = fnv1a64_more(fnv1a64_more(checksum, n), w);
    }
    binary_writer head;
    for (char c : checkpoint_magic) head.put(c);
    head.put(checkpoint_version);
    head.put(checkpoint_byte_order);
    head.put(size);
    head.put(checksum);
    const std::string partial = path + ".partial";
    {
      std::ofstream out(partial, std::ios::binary | std::ios::trunc);
      if (!out) throw io_error(graindem::detail::message("cannot create checkpoint file ", partial));
      const auto put = [&](const binary_writer& w) {
        w.for_each_block([&](const unsigned char* d, std::size_t n) { out.write(reinterpret_cast<const char*>(d), std::streamsize(n)); });
      };
      put(head);
      put(directory);
      for (const auto& [name, w] : sections_) {
        put(names.at(name));
        put(w);
      }
      out.flush();
      if (!out) throw io_error(graindem::detail::message("writing checkpoint file ", partial, " failed (disk full?)"));
    }
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
    if (ec) throw io_error(graindem::detail::message("cannot move ", partial, " to ", path, ": ", ec.message()));
  }

 private:
  std::map<std::string, binary_writer> sections_;
};

class checkpoint_reader {
 public:
  explicit checkpoint_reader(std::string path) : path_(std::move(path)) {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw io_error(graindem::detail::message("cannot open checkpoint file ", path_));
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0);
    constexpr std::size_t head_size = 32;
    if (size < std::streamoff(head_size))
      throw io_error(graindem::detail::message(path_, ": ", size, " bytes is too short for a checkpoint header (truncated?)"));
    unsigned char head[head_size];
    in.read(reinterpret_cast<char*>(head), head_size);
    if (std::memcmp(head, checkpoint_magic, 8) != 0)
      throw io_error(graindem::detail::message(path_, " is not a graindem checkpoint (wrong magic bytes)"));
    std::uint32_t version, order;
    std::uint64_t payload_size, checksum;
    std::memcpy(&version, head + 8, 4);
    std::memcpy(&order, head + 12, 4);
    std::memcpy(&payload_size, head + 16, 8);
    std::memcpy(&checksum, head + 24, 8);
    if (order != checkpoint_byte_order)
      throw io_error(graindem::detail::message(path_, " was written on a machine of the other byte order; "
                                     "convert it there (e.g. to a LAMMPS dump) to move it"));
    if (version != checkpoint_version)
      throw io_error(graindem::detail::message(path_, " has checkpoint format version ", version, "; this graindem reads version ",
                                     checkpoint_version));
    if (payload_size != std::uint64_t(size) - head_size)
      throw io_error(graindem::detail::message(path_, ": the header announces ", payload_size, " bytes of content, the file holds ",
                                     std::uint64_t(size) - head_size, " (truncated or appended to)"));
    payload_.resize(std::size_t(payload_size));
    in.read(reinterpret_cast<char*>(payload_.data()), std::streamsize(payload_size));
    if (!in) throw io_error(graindem::detail::message(path_, ": reading the content failed"));
    if (fnv1a64(payload_.data(), payload_.size()) != checksum)
      throw io_error(graindem::detail::message(path_, ": checksum mismatch, the file is corrupted"));
    binary_reader r(payload_.data(), payload_.size(), path_);
    const auto n = r.get<std::uint64_t>("section count");
    if (n > 4096) r.fail(graindem::detail::concat(n, " sections is not plausible"));
    for (std::uint64_t k = 0; k < n; ++k) {
      std::string name = r.get_string("section name");
      const auto len = r.get<std::uint64_t>("section size");
      if (len > payload_.size() - r.position()) r.fail("a section runs past the end of the file");
      if (sections_.count(name)) r.fail(graindem::detail::concat("section '", name.substr(0, 40), "' appears twice"));
      sections_[name] = {r.position(), std::size_t(len)};
      r.skip(std::size_t(len), "section bytes");
    }
    if (!r.at_end()) r.fail("unread bytes after the last section");
  }

  bool has(const std::string& name) const { return sections_.count(name) != 0; }

  // A reader over the named section.
  binary_reader section(const std::string& name) const {
    const auto it = sections_.find(name);
    if (it == sections_.end())
      throw io_error(graindem::detail::message(path_, " has no section '", name, "'"));
    return binary_reader(payload_.data() + it->second.first, it->second.second, path_ + " [" + name + "]");
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<unsigned char> payload_;
  std::map<std::string, std::pair<std::size_t, std::size_t>> sections_;
};

// Writes a simulation (and nothing else) to a checkpoint file.
// (A distributed simulation's save is collective: every process calls it.)
template <class Sim>
void save_checkpoint(const std::string& path, Sim&& sim) {
  checkpoint_writer w;
  sim.save_state(w.section("simulation"));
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
