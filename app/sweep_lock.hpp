// One sweep at a time in a sweep directory (`alm sweep`, --resume, --tabulate): its own idea,
// apart from what a sweep does.
#pragma once

#include <alm/io/atomic_file.hpp>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace alm::app {

// One sweep at a time writes a sweep directory: an advisory lock (flock) on OUT/sweep.lock, held
// by the sweep and the runs it forks, released by the kernel however they end (a SIGKILL too).
// A second sweep, resume or tabulation of the same directory meanwhile is refused, so that it
// never clears or tabulates runs that are being written.
class SweepLock {
 public:
  explicit SweepLock(const std::string& out) : path_(out + "/sweep.lock") {
    std::filesystem::create_directories(out);
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open (" + std::strerror(errno) + ")");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      std::string holder;
      try {
        holder = io::read_file(path_);
      } catch (const std::exception&) {
      }
      holder = holder.substr(0, holder.find('\n'));
      ::close(fd_);
      throw std::runtime_error(out + ": another alm sweep" + (holder.empty() ? std::string() : " (process " + holder + ")") +
                               " is working in this directory: nothing was done; wait for it to end, or stop it first");
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    }  // the holder's pid, for the message above: a courtesy, not the lock
  }
  ~SweepLock() { ::close(fd_); }
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace alm::app
