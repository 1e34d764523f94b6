// alm/viewer/view.hpp — the live window: watch a run learn (thesis Figs. 4.4, 4.5, 5.1-5.3).
//
// The experiment runs on its own thread exactly as `alm run` runs it; the window only reads the
// records the run's observer hands over (alm::experiment::RunOptions::on_step), and paces or
// pauses the run from there. So the same configuration and seed give the same steps.csv with
// or without a window.
#pragma once

#include <alm/experiment/config.hpp>

#include <string>

namespace alm::viewer {

struct ViewOptions {
  experiment::Config config;
  std::string out_dir;
  double speed = 1.0;        ///< simulated seconds per wall second (0: as fast as possible)
  std::string screenshot;    ///< PNG to write, then finish the run without drawing and exit
  double after = 0.0;        ///< simulated time of the screenshot, s
  double close_after = 0.0;  ///< > 0: close the window after this many wall seconds (as a user would)
  bool density = false;      ///< start with the explored space shown as a density
  bool replace = false;      ///< replace out_dir if it is an earlier run's directory (--force)
  std::string replay;        ///< a run directory to show again from its records (out_dir unused)
  long scrub = -1;           ///< replay: show only the first `scrub` samples (the scrub slider's state; -1: all)
  int width = 1400, height = 900;
};

/// Opens the window and runs. Returns the exit code; throws std::runtime_error when there is
/// no display or no OpenGL context (the message suggests xvfb-run or alm run).
int view(const ViewOptions& options);

/// Whether `path` is a run directory `alm view` can replay (it holds config.toml and steps.csv).
bool is_replayable(const std::string& path);

}  // namespace alm::viewer
