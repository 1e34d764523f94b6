// `alm sweep`: a grid of runs from a sweep file.
#pragma once

#include <string>
#include <vector>

namespace alm::app {

struct SweepCommand {
  std::string sweep;
  std::string out;                ///< empty: results/<sweep name>
  int jobs = 0;                   ///< 0: one per core
  std::vector<std::string> sets;  ///< overrides for every run, after each group's own
  bool force = false;             ///< replace run directories left by an earlier sweep
};

/// Runs every run of a sweep in parallel processes, then writes table.csv and table.md.
int run_sweep(const SweepCommand& o);

}  // namespace alm::app
