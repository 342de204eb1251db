#pragma once
// The archive a component saves itself to and loads itself from (a
// checkpoint's bytes: io/binary_archive.hpp). Components take the archive
// as a template parameter constrained by these concepts, so the particle
// storage, the neighbour list and the contact history need not know where
// their bytes go, and do not include io/.
//
//   template <archive_writer W> void save_state(W& w) const;
//   template <archive_reader R> void load_state(R& r);
//
// A writer appends values as their bytes (put), arrays with their length
// (put_array), texts (put_string) and tags that mark a block (tag). A
// reader gives them back in the same order, each read naming what it reads
// so a short or corrupted archive fails with a message (fail) instead of a
// wrong value. (Inside a template, `r.template get<T>(what)`.)
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace graindem {

template <class W>
concept archive_writer = requires(W& w, const std::vector<double>& v, std::string_view s) {
  w.put(std::uint64_t{});
  w.put_array(v);
  w.put_string(s);
  w.tag(s);
};

template <class R>
concept archive_reader = requires(R& r, std::vector<double>& v, std::string_view s, const std::string& why) {
  { r.template get<std::uint64_t>("what") } -> std::same_as<std::uint64_t>;
  r.get_array(v, "what");
  { r.get_string("what") } -> std::same_as<std::string>;
  r.expect_tag(s);
  r.fail(why);
};

}  // namespace graindem
