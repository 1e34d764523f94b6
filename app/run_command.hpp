// `alm run`: one experiment from a configuration file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace alm::app {

struct RunCommand {
  std::string config;
  std::vector<std::string> sets;
  std::string out;                   ///< empty: runs/<config name>-seed<seed>, numbered (-2, -3, ...) if taken
  std::optional<std::int64_t> seed;  ///< --seed: the same as --set seed=N
  bool force = false;                ///< replace an existing run directory
};

/// Runs one experiment; prints where the run directory is and its summary. Exit code.
int run_experiment(const RunCommand& o);

}  // namespace alm::app
