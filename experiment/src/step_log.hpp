// steps.csv as a run writes it: rows go into a buffer that is written to the file when it holds
// 1 MiB, when a second has passed since the last write, at the end of every trial and at the end
// of the run (then fsync'ed). A run's memory stays bounded however long it runs, and a run killed
// outright (SIGKILL, a crash) keeps all but its last second of steps. While the run goes, the
// run directory's INCOMPLETE file says that steps.csv is not finished.
#pragma once

#include <chrono>
#include <string>
#include <string_view>

namespace alm::experiment {

class StepLog {
 public:
  /// Creates (or truncates) the file; throws std::runtime_error naming it.
  explicit StepLog(std::string path);
  ~StepLog();
  StepLog(const StepLog&) = delete;
  StepLog& operator=(const StepLog&) = delete;

  /// The row's text, with its newline. Writes when the buffer is full or a second has passed.
  void append(std::string_view row);
  /// Writes what is buffered; throws std::runtime_error naming the file on failure.
  void flush();
  /// flush(), fsync and close; later appends are errors.
  void close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::string buf_;
  unsigned since_check_ = 0;
  std::chrono::steady_clock::time_point last_write_;
};

}  // namespace alm::experiment
