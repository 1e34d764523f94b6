// alm/experiment/run.hpp — one run of an experiment: trials of the learning controller on a
// plant, recorded into a run directory.
//
// Run directory:
//   config.toml   the resolved configuration (every key)
//   steps.csv     one row per control step (its columns: steps_csv.hpp)
//   trials.csv    one row per trial
//   summary.json  written last: its presence means the run finished
//   model.alm     the final model in the learner's own format (LWPR: model.alm, or model.xml with
//                 output.model_format = "xml"; SSGP: model.ssgp), gzip-compressed unless
//                 output.compress_model = false
//   INCOMPLETE    present while the run is going and after an interruption or failure
//   slurm.json    where the run ran as a Slurm task: its job, array job and task id, node
#pragma once

#include "alm/experiment/config.hpp"
#include "alm/experiment/parts.hpp"
#include "alm/experiment/resolve.hpp"
#include "alm/experiment/steps_csv.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/explore/explorer.hpp>
#include <alm/explore/trust.hpp>
#include <alm/learn/learner.hpp>
#include <alm/sim/plant.hpp>

#include <Eigen/Core>

#include <nlohmann/json.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

struct RunOptions {
  std::string out_dir;
  const std::atomic<bool>* stop = nullptr;  ///< set (from a signal handler, a window) to interrupt
  /// Called after every step, on the run's thread. It only observes; it may block (a viewer
  /// pausing or pacing the run) without changing what the run computes.
  std::function<void(const StepRecord&)> on_step;
  std::function<void(const std::string&)> progress;  ///< "run: into DIR" once it is made, then one line per finished trial; may be empty
  std::function<void(const std::string&)> warn;      ///< each setting that may not work (resolve()), before the run starts; may be empty
  /// Called before every trial after the first; returns overrides ("theta=1.5", "strategy=none")
  /// to apply from that trial on (a viewer's controls). trials.csv records theta and strategy.
  std::function<std::vector<std::string>(int next_trial)> between_trials;
  /// Called after an adaptive curriculum chose a trial's movement, on the run's thread: the
  /// candidates, their scores and previews, and the one chosen. It only observes.
  std::function<void(const FamilyChoice&)> on_choice;
  /// An out_dir that exists and is not empty is replaced (after the configuration has been
  /// checked) if it is a run directory; otherwise the run refuses to start.
  bool replace = false;
  /// The strategy when the configuration names one written in Python (strategy = "python:NAME"):
  /// made from the resolved configuration, before anything is written.
  ExplorerFactory explorer;
  /// The same for a curriculum written in Python (curriculum = "python:NAME").
  CurriculumFactory curriculum;
  /// Where the scheduler placed the run (slurm_placement_from_environment()): written to
  /// slurm.json when not null. Never part of the results.
  nlohmann::json placement;
};

/// Whether `dir` holds only what runs write (config.toml or INCOMPLETE, and the files beside
/// them): a directory --force and --resume may replace. An empty directory is one.
bool is_run_directory(const std::string& dir);
/// Removes a run directory's contents, config.toml and INCOMPLETE last, so that a clearing cut
/// short at any moment still leaves a run directory; throws std::runtime_error naming it (and what
/// it holds that no run writes) if it is not one.
void clear_run_directory(const std::string& dir);
/// `base` if it is free (missing or empty), else base-2, base-3, ...: a default run directory
/// never collides with an earlier run's.
std::string free_run_directory(const std::string& base);

struct RunResult {
  bool complete = false;  ///< false: interrupted (summary.json not written)
  nlohmann::ordered_json summary;
};

/// A run directory's final model file: model.EXT for the first of learn::model_extensions() that
/// exists, or "" where there is none.
std::string model_file(const std::string& run_dir);

/// Runs the experiment the configuration describes, resolved (resolve.hpp: config.toml holds the
/// resolved configuration). Throws ConfigError (bad configuration, detected before anything is
/// written), std::runtime_error (files, diverging plants).
RunResult run(const Config& config, const RunOptions& options);

}  // namespace alm::experiment
