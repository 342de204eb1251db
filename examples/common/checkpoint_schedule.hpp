#pragma once
// When a long run writes its periodic checkpoint (--checkpoint-every in
// simulated seconds, --checkpoint-every-wall in wall seconds): at whole
// multiples of the simulated period on the caller's clock (a fixed origin,
// so a resumed run keeps the schedule it started with), and after every
// wall period since the last one (or since this piece began).
#include <cmath>
#include <filesystem>
#include <string>
#include <system_error>

#include "command_line.hpp"

namespace graindem_programs {

class checkpoint_schedule {
 public:
  // every, every_wall [s]: the periods (0: none); now [s]: the simulated time this piece begins at
  checkpoint_schedule(double every, double every_wall, double now) : every_(every), every_wall_(every_wall) {
    if (every_ > 0) next_ = every_ * (std::floor(now / every_ + 1e-9) + 1);
  }
  bool active() const { return every_ > 0 || every_wall_ > 0; }

  // Whether one is due at simulated time t [s] and wall time `wall` [s] of
  // this piece, with step dt [s]; a due one is taken as written.
  bool due(double t, double wall, double dt) {
    bool d = false;
    if (every_ > 0 && t >= next_ - 0.5 * dt) {
      d = true;
      while (next_ <= t + 0.5 * dt) next_ += every_;
    }
    if (every_wall_ > 0 && wall >= last_wall_ + every_wall_) {
      d = true;
      last_wall_ = wall;
    }
    return d;
  }

 private:
  double every_ = 0, every_wall_ = 0, next_ = 0, last_wall_ = 0;
};

// The two options that set a schedule, for a program whose checkpoint is
// `file` (kept before replacement as `previous`); `after` says from when the
// simulated period counts ("while pouring and settling", "after the start").
inline void add_checkpoint_options(command_line& cli, double& every, double& every_wall, const std::string& file,
                                   const std::string& previous, const std::string& after, const std::string& group) {
  cli.optional_number("--checkpoint-every", every,
                      "write " + file + " every this much simulated time " + after + " and go on (the one before kept as " +
                          previous + ")",
                      "s")
      ->check(cli.positive)
      ->group(group);
  cli.optional_number("--checkpoint-every-wall", every_wall,
                      "write " + file + " every this much wall time and go on (as --checkpoint-every)", "s")
      ->check(cli.positive)
      ->group(group);
}

// Before a new checkpoint replaces `path` (the writer renames it into place,
// so `path` is whole at every moment), the one there now is kept as
// `previous`: a hard link, so no copy is made and no moment passes with
// neither (a file system without links gets a copy).
inline void keep_as_previous(const std::string& path, const std::string& previous) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) return;
  fs::remove(previous);
  std::error_code ec;
  fs::create_hard_link(path, previous, ec);
  if (ec) fs::copy_file(path, previous, fs::copy_options::overwrite_existing);
}

}  // namespace graindem_programs
