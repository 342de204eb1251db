#pragma once
// Small helpers for the line-oriented LAMMPS text formats.
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <graindem/core/error.hpp>

namespace graindem::io::detail {

inline std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

inline bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// Strict number parsing: the whole token must be a number, or the error names
// the file, the line and the token.
inline double to_double(std::string_view tok, const std::string& file, std::size_t line) {
  double v = 0;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (!tok.empty() && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e || tok.empty())
    throw io_error(graindem::message(file, ":", line, ": '", tok, "' is not a number"));
  return v;
}

inline std::int64_t to_int(std::string_view tok, const std::string& file, std::size_t line) {
  std::int64_t v = 0;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (!tok.empty() && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || ptr != e || tok.empty())
    throw io_error(graindem::message(file, ":", line, ": '", tok, "' is not an integer"));
  return v;
}

}  // namespace graindem::io::detail
