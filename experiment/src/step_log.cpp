#include "step_log.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

namespace alm::experiment {

namespace {
constexpr std::size_t kBufferBytes = 1 << 20;
constexpr auto kMaxDelay = std::chrono::seconds(1);
constexpr unsigned kCheckEvery = 256;  // rows between two looks at the clock
}  // namespace

StepLog::StepLog(std::string path) : path_(std::move(path)), last_write_(std::chrono::steady_clock::now()) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open for writing (" + std::strerror(errno) + ")");
  buf_.reserve(kBufferBytes + 4096);
}

StepLog::~StepLog() {
  if (fd_ >= 0) {
    try {
      flush();
    } catch (...) {  // nothing to report to from a destructor: the run has already failed
    }
    ::close(fd_);
  }
}

void StepLog::append(std::string_view row) {
  if (fd_ < 0) throw std::runtime_error(path_ + ": written after it was closed");
  buf_.append(row);
  if (buf_.size() >= kBufferBytes) {
    flush();
  } else if (++since_check_ >= kCheckEvery) {
    since_check_ = 0;
    if (std::chrono::steady_clock::now() - last_write_ >= kMaxDelay) flush();
  }
}

void StepLog::flush() {
  if (fd_ < 0) {
    if (!buf_.empty()) throw std::runtime_error(path_ + ": written after it was closed");
    return;
  }
  const char* p = buf_.data();
  std::size_t left = buf_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      buf_.clear();
      throw std::runtime_error(path_ + ": write failed (" + std::strerror(err) + ")");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  buf_.clear();
  last_write_ = std::chrono::steady_clock::now();
}

void StepLog::close() {
  if (fd_ < 0) return;
  flush();
  const int fd = fd_;
  fd_ = -1;
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;  // EINVAL: a pipe or device, nothing to sync
  const int err = errno;
  if (::close(fd) != 0 || !synced) throw std::runtime_error(path_ + ": write failed (" + std::strerror(err) + ")");
}

}  // namespace alm::experiment
