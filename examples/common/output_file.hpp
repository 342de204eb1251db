#pragma once
// The programs' output files, whose write errors are errors: a table cut
// short by a full disk or a removed folder must not pass for a finished
// run's. An output_file throws io_error naming the file when it cannot be
// opened, and finish() throws when any write failed; write_file() does both
// for a whole text.
#include <filesystem>
#include <fstream>
#include <string>

#include <graindem/core/error.hpp>

namespace graindem_programs {

class output_file : public std::ofstream {
 public:
  explicit output_file(const std::filesystem::path& p) : std::ofstream(p), path_(p) {
    if (!is_open())
      throw graindem::io_error(graindem::message("cannot open '", p.string(), "' for writing"));
  }
  // Flushes and closes; throws if a write failed on the way.
  void finish() {
    flush();
    close();
    if (fail())
      throw graindem::io_error(
          graindem::message("writing '", path_.string(), "' failed (a full disk, or the folder removed?)"));
  }

 private:
  std::filesystem::path path_;
};

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  output_file f(p);
  f << text;
  f.finish();
}

}  // namespace graindem_programs
