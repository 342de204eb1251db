#pragma once
// A text file read or written line by line, gzip-compressed when its name
// ends in ".gz": LAMMPS writes `dump ... file.gz` through gzip and OVITO
// reads such files, so graindem reads and writes them the same way, by a
// `gzip` child process (no compression library is linked).
//
// The child is started without a shell (posix_spawnp with the file name as
// an argument), so no character of a file name is interpreted; its exit
// status is checked on close, so a truncated or corrupt .gz file is an
// error naming the file rather than a silently shorter frame list.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <graindem/core/error.hpp>

extern char** environ;

namespace graindem::io::detail {

inline bool gzip_named(const std::string& path) {
  return path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
}

class text_stream {
 public:
  enum class mode { read, write };

  // `what` names the file in messages ("dump file", ...).
  text_stream(const std::string& path, mode m, std::string what = "file") : path_(path), what_(std::move(what)), mode_(m) {
    if (!gzip_named(path)) {
      file_ = std::fopen(path.c_str(), m == mode::read ? "r" : "w");
      if (!file_) throw io_error(cannot_open(errno));
      return;
    }
    spawn_gzip();
  }
  text_stream(const text_stream&) = delete;
  text_stream& operator=(const text_stream&) = delete;
  ~text_stream() {
    try {
      close();
    } catch (...) {  // a destructor does not throw; close() first to see the error
    }
    std::free(buffer_);
  }

  std::FILE* get() const { return file_; }
  const std::string& path() const { return path_; }

  // One line without its newline; false at the end of the file.
  // (the line buffer is kept between calls: a dump is millions of lines)
  bool getline(std::string& line) {
    if (!file_) return false;  // closed: the end was reached before
    const ssize_t n = ::getline(&buffer_, &capacity_, file_);
    if (n < 0) return false;
    line.assign(buffer_, std::size_t(n));
    if (!line.empty() && line.back() == '\n') line.pop_back();
    return true;
  }

  // Closes the file (and waits for gzip), reporting a failed write or a
  // gzip that did not succeed.
  void close() {
    if (!file_) return;
    const bool stream_error = std::ferror(file_) != 0;
    const bool close_failed = std::fclose(file_) != 0;
    file_ = nullptr;
    int status = 0;
    if (child_ > 0) {
      while (waitpid(child_, &status, 0) < 0 && errno == EINTR) {
      }
      child_ = -1;
    }
    if (stream_error || close_failed)
      throw io_error(graindem::message(mode_ == mode::read ? "reading '" : "writing '", path_, "' failed"));
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
      throw io_error(graindem::message("gzip ", mode_ == mode::read ? "reading '" : "writing '", path_,
                                               "' exited with status ", WEXITSTATUS(status),
                                               mode_ == mode::read ? " (not a gzip file, or cut short)" : ""));
    if (WIFSIGNALED(status))
      throw io_error(graindem::message("gzip for '", path_, "' ended by signal ", WTERMSIG(status)));
  }

 private:
  void spawn_gzip() {
    if (mode_ == mode::read && access(path_.c_str(), R_OK) != 0) throw io_error(cannot_open(errno));
    int fds[2];
    if (pipe(fds) != 0) throw io_error(graindem::message("cannot make a pipe for '", path_, "'"));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    std::string arg0 = "gzip", flags = mode_ == mode::read ? "-dc" : "-c", end = "--";
    std::string file = path_;
    char* read_args[] = {arg0.data(), flags.data(), end.data(), file.data(), nullptr};
    char* write_args[] = {arg0.data(), flags.data(), nullptr};
    if (mode_ == mode::read) {
      // the child writes the text into the pipe
      posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    } else {
      // the child reads the text from the pipe and writes the file
      posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    }
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    pid_t pid = -1;
    const int rc = posix_spawnp(&pid, "gzip", &actions, nullptr, mode_ == mode::read ? read_args : write_args, environ);
    posix_spawn_file_actions_destroy(&actions);
    const int ours = mode_ == mode::read ? fds[0] : fds[1];
    ::close(mode_ == mode::read ? fds[1] : fds[0]);
    if (rc != 0) {
      ::close(ours);
      throw io_error(graindem::message("cannot start gzip for '", path_, "': ", std::strerror(rc),
                                               " (a .gz file needs the gzip program)"));
    }
    child_ = pid;
    file_ = fdopen(ours, mode_ == mode::read ? "r" : "w");
    if (!file_) {
      ::close(ours);
      throw io_error(graindem::message("cannot open the pipe for '", path_, "'"));
    }
  }

  std::string cannot_open(int err) const {
    return graindem::message("cannot open ", what_, " '", path_, "' for ",
                                     mode_ == mode::read ? "reading" : "writing", ": ", std::strerror(err));
  }

  std::string path_, what_;
  mode mode_;
  std::FILE* file_ = nullptr;
  pid_t child_ = -1;
  char* buffer_ = nullptr;  // getline's, grown as needed
  std::size_t capacity_ = 0;
};

}  // namespace graindem::io::detail
