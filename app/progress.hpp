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

#include <fstream>
#include <stdexcept>

#include <sys/ioctl.h>

namespace alm::app {

/// What a long command tells its user on standard error. On a terminal, progress is one line
/// that updates in place (cut to the terminal's width) and notes are lines that stay; elsewhere
/// (a pipe, a file) both are plain lines, so that logs and tests read every one. With a log file,
/// every line goes there too, in full, as it is said.
class Reporter {
 public:
  explicit Reporter(const std::string& log = "") : tty_(::isatty(2) == 1) {
    if (!log.empty()) {
      log_.open(log, std::ios::app);
      if (!log_) throw std::runtime_error(log + ": cannot write the log");
    }
  }
  ~Reporter() { clear(); }
  Reporter(const Reporter&) = delete;
  Reporter& operator=(const Reporter&) = delete;

  /// A line the next progress line replaces (on a terminal).
  void progress(const std::string& line) {
    logged(line);
    if (!tty_) {
      std::fprintf(stderr, "%s\n", line.c_str());
      return;
    }
    const std::size_t width = columns();
    std::fprintf(stderr, "\r\033[K%s", line.size() < width ? line.c_str() : (line.substr(0, width - 4) + "...").c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  /// A line that stays.
  void note(const std::string& line) {
    logged(line);
    clear();
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  /// Ends the progress line (the next output starts on a line of its own).
  void clear() {
    if (drawn_) std::fprintf(stderr, "\r\033[K");
    drawn_ = false;
  }

 private:
  void logged(const std::string& line) {
    if (log_.is_open()) log_ << line << '\n' << std::flush;
  }
  static std::size_t columns() {
    winsize w{};
    return ::ioctl(2, TIOCGWINSZ, &w) == 0 && w.ws_col > 8 ? w.ws_col : 100;
  }

  bool tty_;
  bool drawn_ = false;
  std::ofstream log_;
};

}  // namespace alm::app
