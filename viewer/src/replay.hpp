// alm view RUN_DIR: a finished (or interrupted) run shown again from its records, at any speed,
// paused and stepped, with the same panels; nothing is written. Private to the viewer.
#pragma once

#include "run_thread.hpp"

#include <functional>
#include <memory>
#include <string>

namespace alm::viewer {

/// Whether `dir` is a run directory the viewer can replay (config.toml and steps.csv).
bool replayable(const std::string& dir);

/// Feeds the records of run_dir/steps.csv to the window, as a run's thread would; the panels that
/// show the learned model show the run's final one (run_dir/model.alm or model.xml). An adaptive
/// curriculum's choices (run_dir/family_choices.csv) are shown as each trial begins, their
/// candidates previewed by `preview` (resolve()'s).
using Preview = std::function<std::vector<control::TrajectoryPoint>(const std::vector<double>&)>;
std::unique_ptr<RunThread> launch_replay(const std::string& run_dir, const experiment::Config& config, double speed, bool density, double after,
                                         bool want_shot, long scrub = -1, Preview preview = {});

}  // namespace alm::viewer
