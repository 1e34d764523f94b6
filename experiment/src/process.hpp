// Running a command as a child process and collecting what it prints (the Slurm client
// commands). Private to the experiment module.
#pragma once

#include <string>
#include <vector>

namespace alm::experiment {

struct Output {
  int code = -1;  ///< exit status; 127: not started
  std::string out, err;
};

/// Runs argv (looked up on PATH), stdin from /dev/null, and collects what it prints.
Output capture(const std::vector<std::string>& args);
/// Whether an executable called `name` is on PATH.
bool on_path(const std::string& name);
/// The first line of s, without trailing blanks.
std::string first_line(const std::string& s);
/// s without leading and trailing white space.
std::string trim(std::string s);

}  // namespace alm::experiment
