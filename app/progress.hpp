// A progress bar on standard error, drawn only when it is a terminal.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace alm::app {

class Progress {
 public:
  Progress(std::string label, long total) : label_(std::move(label)), total_(total), tty_(::isatty(2) == 1) {}
  ~Progress() { finish(); }

  void set(long done) {
    if (!tty_ || total_ <= 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const int width = 30;
    const int filled = static_cast<int>(width * done / total_);
    std::fprintf(stderr, "\r%s [%s%s] %3ld%% %ld/%ld", label_.c_str(), std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                 100 * done / total_, done, total_);
    drawn_ = true;
  }

  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  std::string label_;
  long total_;
  bool tty_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace alm::app
