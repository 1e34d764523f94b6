// `alm run`: one experiment from a configuration file.
#pragma once

#include <string>
#include <vector>

namespace alm::app {

struct RunCommand {
  std::string config;
  std::vector<std::string> sets;
  std::string out;  ///< empty: runs/<config name>-seed<seed>
};

/// Runs one experiment; prints where the run directory is and its summary. Exit code.
int run_experiment(const RunCommand& o);

}  // namespace alm::app
