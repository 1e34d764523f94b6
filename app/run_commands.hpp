// `alm run` and `alm sweep`: experiments from configuration files.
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

namespace alm::app {

struct SweepCommand {
  std::string sweep;
  std::string out;  ///< empty: results/<sweep name>
  int jobs = 0;     ///< 0: one per core
};

/// Runs every run of a sweep in parallel processes, then writes table.csv and table.md.
int run_sweep(const SweepCommand& o);

}  // namespace alm::app
