#pragma once
// Byte-exact serialisation for checkpoints. Values are written in the byte
// order of the machine that writes them (the checkpoint header records it, so
// a reader on the other order refuses the file instead of misreading it).
// Every read is bounds-checked: a truncated or corrupted payload gives an
// io_error naming what was being read, never an out-of-range access or a
// huge allocation.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <graindem/core/error.hpp>

namespace graindem::io {

class binary_writer {
 public:
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& v) {
    const auto* b = reinterpret_cast<const unsigned char*>(&v);
    bytes_.insert(bytes_.end(), b, b + sizeof(T));
  }
  template <class Vec>
    requires std::is_trivially_copyable_v<typename Vec::value_type>
  void put_array(const Vec& v) {
    put(std::uint64_t(v.size()));
    const auto* b = reinterpret_cast<const unsigned char*>(v.data());
    bytes_.insert(bytes_.end(), b, b + v.size() * sizeof(typename Vec::value_type));
  }
  void put_string(std::string_view s) {
    put(std::uint64_t(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  // A tag marks the start of a block, so a reader out of step stops at once.
  void tag(std::string_view name) { put_string(name); }

  const std::vector<unsigned char>& bytes() const { return bytes_; }
  std::vector<unsigned char>& bytes() { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

class binary_reader {
 public:
  binary_reader(const unsigned char* data, std::size_t size, std::string source)
      : data_(data), size_(size), source_(std::move(source)) {}

  template <class T>
    requires std::is_trivially_copyable_v<T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class Vec>
    requires std::is_trivially_copyable_v<typename Vec::value_type>
  void get_array(Vec& v, const char* what) {
    using T = typename Vec::value_type;
    const std::uint64_t n = get<std::uint64_t>(what);
    if (n > (size_ - pos_) / sizeof(T))
      fail(graindem::detail::concat(what, ": ", n, " entries announced, but only ", size_ - pos_, " bytes remain"));
    v.resize(std::size_t(n));
    if (n > 0) std::memcpy(v.data(), data_ + pos_, std::size_t(n) * sizeof(T));  // (an empty v may have no storage)
    pos_ += std::size_t(n) * sizeof(T);
  }
  std::string get_string(const char* what) {
    const std::uint64_t n = get<std::uint64_t>(what);
    if (n > size_ - pos_) fail(graindem::detail::concat(what, ": a text of ", n, " bytes announced, ", size_ - pos_, " remain"));
    std::string s(reinterpret_cast<const char*>(data_ + pos_), std::size_t(n));
    pos_ += std::size_t(n);
    return s;
  }
  void expect_tag(std::string_view name) {
    const std::string t = get_string("block tag");
    if (t != name) fail(graindem::detail::concat("expected block '", name, "', found '", t.substr(0, 40), "'"));
  }
  void skip(std::size_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }
  bool at_end() const { return pos_ == size_; }
  std::size_t position() const { return pos_; }

  [[noreturn]] void fail(const std::string& why) const {
    throw io_error(graindem::detail::message(source_, ": ", why, " (at byte ", pos_, " of ", size_, ")"));
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (n > size_ - pos_) fail(graindem::detail::concat("truncated while reading ", what));
  }

  const unsigned char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string source_;
};

}  // namespace graindem::io
