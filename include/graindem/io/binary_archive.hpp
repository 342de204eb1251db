#pragma once
// Byte-exact serialisation for checkpoints. Values are written in the byte
// order of the machine that writes them (the checkpoint header records it, so
// a reader on the other order refuses the file instead of misreading it).
// Every read is bounds-checked: a truncated or corrupted payload gives an
// io_error naming what was being read, never an out-of-range access or a
// huge allocation.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <graindem/core/error.hpp>

namespace graindem::io {

// How values become bytes, for every writer: Sink::append(bytes, count)
// takes them in order, wherever they go.
template <class Sink>
class byte_encoder {
 public:
  template <class T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& v) {
    sink().append(reinterpret_cast<const unsigned char*>(&v), sizeof(T));
  }
  template <class Vec>
    requires std::is_trivially_copyable_v<typename Vec::value_type>
  void put_array(const Vec& v) {
    put(std::uint64_t(v.size()));
    sink().append(reinterpret_cast<const unsigned char*>(v.data()), v.size() * sizeof(typename Vec::value_type));
  }
  void put_string(std::string_view s) {
    put(std::uint64_t(s.size()));
    sink().append(reinterpret_cast<const unsigned char*>(s.data()), s.size());
  }
  // A tag marks the start of a block, so a reader out of step stops at once.
  void tag(std::string_view name) { put_string(name); }

 private:
  Sink& sink() { return static_cast<Sink&>(*this); }
};

// The bytes are kept in blocks of at most block_size, so a writer that
// grows to hundreds of megabytes (a paper-scale bed's checkpoint) never
// reallocates: a single growing array would, at each doubling, hold the
// old and the new copy at once, three times the content.
class binary_writer : public byte_encoder<binary_writer> {
 public:
  static constexpr std::size_t block_size = std::size_t(4) << 20;

  std::size_t size() const { return size_; }
  // Calls f(data, count) for the bytes in order, a block at a time.
  template <class F>
  void for_each_block(F&& f) const {
    for (const auto& b : blocks_)
      if (!b.empty()) f(b.data(), b.size());
  }
  // The bytes in one array (a copy).
  std::vector<unsigned char> contiguous() const {
    std::vector<unsigned char> all;
    all.reserve(size_);
    for_each_block([&](const unsigned char* d, std::size_t n) { all.insert(all.end(), d, d + n); });
    return all;
  }

 private:
  friend class byte_encoder<binary_writer>;
  void append(const unsigned char* b, std::size_t n) {
    size_ += n;
    while (n > 0) {
      if (blocks_.empty() || blocks_.back().size() == block_size) {
        blocks_.emplace_back();
        // a small writer stays small; a large one fills whole blocks
        blocks_.back().reserve(blocks_.size() == 1 ? std::min(block_size, std::max<std::size_t>(n, 256)) : block_size);
      }
      auto& last = blocks_.back();
      const std::size_t take = std::min(n, block_size - last.size());
      last.insert(last.end(), b, b + take);
      b += take;
      n -= take;
    }
  }

  std::vector<std::vector<unsigned char>> blocks_;
  std::size_t size_ = 0;
};

// Reads what a writer wrote, from memory or from a region of a file (a
// checkpoint's section: the file is read as the values are asked for, so
// a large section is never held whole beside what is made from it).
class binary_reader {
 public:
  binary_reader(const unsigned char* data, std::size_t size, std::string source)
      : data_(data), size_(size), source_(std::move(source)) {}
  // The `size` bytes of `file` from `offset` on (the file is shared by the
  // readers of its sections, each of which seeks before it reads).
  binary_reader(std::shared_ptr<std::ifstream> file, std::uint64_t offset, std::size_t size, std::string source)
      : size_(size), source_(std::move(source)), file_(std::move(file)), offset_(offset) {}

  template <class T>
    requires std::is_trivially_copyable_v<T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    read(&v, sizeof(T));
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
    if (n > 0) read(v.data(), std::size_t(n) * sizeof(T));  // (an empty v may have no storage)
  }
  std::string get_string(const char* what) {
    const std::uint64_t n = get<std::uint64_t>(what);
    if (n > size_ - pos_) fail(graindem::detail::concat(what, ": a text of ", n, " bytes announced, ", size_ - pos_, " remain"));
    std::string s(std::size_t(n), '\0');
    if (n > 0) read(s.data(), std::size_t(n));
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
    throw io_error(graindem::message(source_, ": ", why, " (at byte ", pos_, " of ", size_, ")"));
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (n > size_ - pos_) fail(graindem::detail::concat("truncated while reading ", what));
  }
  // n bytes from the position on (need() has checked they are there)
  void read(void* to, std::size_t n) {
    auto* d = static_cast<unsigned char*>(to);
    if (!file_) {
      std::memcpy(d, data_ + pos_, n);
      pos_ += n;
      return;
    }
    constexpr std::size_t window = std::size_t(1) << 16;
    while (n > 0) {
      if (pos_ >= window_at_ && pos_ < window_at_ + window_.size()) {
        const std::size_t take = std::min(n, window_at_ + window_.size() - pos_);
        std::memcpy(d, window_.data() + (pos_ - window_at_), take);
        d += take;
        n -= take;
        pos_ += take;
      } else if (n >= window) {
        // a large array straight into its place
        file_read(d, n);
        return;
      } else {
        window_.resize(std::min(window, size_ - pos_));
        const std::size_t at = pos_;
        file_read(window_.data(), window_.size());
        window_at_ = at;
        pos_ = at;
      }
    }
  }
  void file_read(unsigned char* d, std::size_t n) {
    file_->clear();
    file_->seekg(std::streamoff(offset_ + pos_));
    file_->read(reinterpret_cast<char*>(d), std::streamsize(n));
    if (!*file_) fail("reading the file failed (changed or truncated since it was opened?)");
    pos_ += n;
  }

  const unsigned char* data_ = nullptr;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string source_;
  // a file's region: its start, and the bytes [window_at_, + size) of it read last
  std::shared_ptr<std::ifstream> file_;
  std::uint64_t offset_ = 0;
  std::vector<unsigned char> window_;
  std::size_t window_at_ = 0;
};

}  // namespace graindem::io
