// alm/experiment/run.hpp — one run of an experiment: trials of the learning controller on a
// plant, recorded into a run directory.
//
// Run directory:
//   config.toml   the resolved configuration (every key)
//   steps.csv     one row per control step (see README, "Run directory")
//   trials.csv    one row per trial
//   summary.json  written last: its presence means the run finished
//   model.alm     the final LWPR model (model.xml with output.model_format = "xml")
//   INCOMPLETE    present while the run is going and after an interruption or failure
#pragma once

#include "alm/experiment/config.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <string>

namespace alm::experiment {

struct RunOptions {
  std::string out_dir;
  const std::atomic<bool>* stop = nullptr;          ///< set from a signal handler to interrupt
  std::function<void(const std::string&)> progress;  ///< one line per trial, may be empty
};

struct RunResult {
  bool complete = false;        ///< false: interrupted (summary.json not written)
  nlohmann::ordered_json summary;
};

/// Runs the experiment the configuration describes. Throws ConfigError (bad configuration,
/// detected before anything is written), std::runtime_error (files, diverging plants).
RunResult run(const Config& config, const RunOptions& options);

}  // namespace alm::experiment
