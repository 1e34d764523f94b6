// alm/io/atomic_file.hpp — whole-file reads and crash-safe writes.
//
// write_atomically(path, text) writes like SQLite or git do:
//   * a new path or a regular file: into a temporary file beside it (created exclusively), which is
//     fsync'ed, renamed over the target and whose directory is fsync'ed; a reader, a crash or a
//     power cut never sees a half-written file under the final name, and an existing file keeps
//     its permissions;
//   * a symbolic link: the same for the file it points to (the link stays a link);
//   * a character or block device or a FIFO (/dev/null, /dev/stdout, a pipe): written in place,
//     never replaced; a FIFO without a reader is an error, not a hang;
//   * a directory, a socket, a path with a NUL byte: refused.
// Every failure throws std::runtime_error naming the path and the reason, and leaves no temporary
// file behind.
//
// write_atomically(path, produce) does the same for a text made in pieces: produce(put) calls
// put(piece) for each piece in order, and no more than one piece is held in memory (a model of
// tens of megabytes is written without ever being one string). An exception from produce
// leaves the target as it was and no temporary file behind.
#pragma once

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace alm::io {

/// Makes a text in pieces: calls its argument with each piece, in order.
using Producer = std::function<void(const std::function<void(std::string_view)>& put)>;

namespace detail {

[[noreturn]] inline void fail(const std::string& path, const std::string& what, int err = 0) {
  throw std::runtime_error(path + ": " + what + (err ? std::string(" (") + std::strerror(err) + ")" : ""));
}

inline void check_path(const std::string& path) {
  if (path.empty()) fail("(empty path)", "no file name");
  if (path.find('\0') != std::string::npos) fail(path.substr(0, path.find('\0')), "the path contains a NUL byte");
}

// Writes all of text to fd; returns 0 or the errno of the failure.
inline int write_all(int fd, std::string_view text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

// Writes what produce makes to fd; returns 0 or the errno of the first failure (what is made after
// it is not written). Exceptions from produce go to the caller.
inline int write_produced(int fd, const Producer& produce) {
  int err = 0;
  produce([&](std::string_view piece) {
    if (!err) err = write_all(fd, piece);
  });
  return err;
}

inline std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// temp + fsync + rename + directory fsync. `shown` is the path the caller gave (for messages);
// keep_mode >= 0: the permissions of the file being replaced (a new file gets 0666 less umask).
inline void replace_regular(const std::string& target, const Producer& produce, const std::string& shown, int keep_mode) {
  static std::atomic<unsigned> counter{0};
  const std::string tmp = target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(shown, "cannot open for writing", errno);
  int err = 0;
  try {
    err = write_produced(fd, produce);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (!err && keep_mode >= 0 && ::fchmod(fd, static_cast<mode_t>(keep_mode)) != 0) err = errno;
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    fail(shown, "write failed", err);
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    err = errno;
    ::unlink(tmp.c_str());
    fail(shown, "cannot rename the temporary file into place", err);
  }
  // the rename itself is durable once the directory is
  const int dir = ::open(directory_of(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

// A device or FIFO: written in place, never replaced.
inline void write_in_place(const std::string& target, const Producer& produce, const std::string& shown, bool fifo) {
  // O_NONBLOCK so that a FIFO without a reader fails (ENXIO) instead of waiting for ever
  const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC | (fifo ? O_NONBLOCK : 0));
  if (fd < 0) fail(shown, errno == ENXIO ? "is a FIFO with no reader" : "cannot open for writing", errno == ENXIO ? 0 : errno);
  if (fifo) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);  // then write as usual
  int err = 0;
  try {
    err = write_produced(fd, produce);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0 && !err) fail(shown, "write failed", errno);
  if (err) fail(shown, "write failed", err);
}

}  // namespace detail

/// Writes what produce makes to path as the header describes; throws std::runtime_error naming
/// the path.
inline void write_atomically(const std::string& path, const Producer& produce) {
  detail::check_path(path);
  std::string target = path;
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    // write what the link points to; a dangling link gets its target created
    char* real = ::realpath(path.c_str(), nullptr);
    if (real) {
      target = real;
      std::free(real);
    } else {
      char buf[PATH_MAX];
      const ssize_t n = ::readlink(path.c_str(), buf, sizeof buf - 1);
      if (n <= 0) detail::fail(path, "cannot follow the symbolic link", errno);
      buf[n] = '\0';
      target = buf[0] == '/' ? std::string(buf) : detail::directory_of(path) + "/" + buf;
    }
  }
  if (::stat(target.c_str(), &st) != 0) {
    if (errno != ENOENT) detail::fail(path, "cannot inspect", errno);
    detail::replace_regular(target, produce, path, -1);
    return;
  }
  if (S_ISREG(st.st_mode)) return detail::replace_regular(target, produce, path, static_cast<int>(st.st_mode & 07777));
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return detail::write_in_place(target, produce, path, false);
  if (S_ISFIFO(st.st_mode)) return detail::write_in_place(target, produce, path, true);
  if (S_ISDIR(st.st_mode)) detail::fail(path, "is a directory");
  detail::fail(path, "is neither a file, a device nor a FIFO");
}

/// Writes text to path as the header describes; throws std::runtime_error naming the path.
inline void write_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, Producer([&](const std::function<void(std::string_view)>& put) { put(text); }));
}

/// The whole content of a file; throws std::runtime_error naming it if it cannot be read.
inline std::string read_file(const std::string& path) {
  detail::check_path(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(path + ": cannot open (missing or unreadable)");
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) detail::fail(path, "is a directory, not a file");
  // read(2) into a string of the file's size (one more byte to see it grew): a model of tens of
  // megabytes in one copy, at the page cache's speed
  std::string out(S_ISREG(st.st_mode) && st.st_size > 0 ? static_cast<std::size_t>(st.st_size) + 1 : 65536, '\0');
  std::size_t n = 0;
  while (true) {
    if (n == out.size()) out.resize(2 * out.size());
    const ssize_t r = ::read(fd, out.data() + n, out.size() - n);
    if (r < 0) {
      if (errno == EINTR) continue;
      detail::fail(path, "read failed", errno);
    }
    if (r == 0) break;
    n += static_cast<std::size_t>(r);
  }
  out.resize(n);
  return out;
}

}  // namespace alm::io
