// The run behind the window: one experiment on its own thread, whose only link to the window is
// the Shared state it fills through observe(). "Restart with a new seed" finishes one and starts
// another. Private to the viewer.
#pragma once

#include "window_state.hpp"

#include <alm/experiment/config.hpp>
#include <alm/experiment/run.hpp>

#include <functional>
#include <memory>
#include <string>
#include <thread>

namespace alm::viewer {

struct RunThread {
  Shared s;
  experiment::Config config;
  std::string out_dir;
  experiment::RunOptions options;
  Clock::time_point start;
  std::thread thread;
};

/// Starts `config` into out_dir at `speed` (0: as fast as possible); the run waits at `after`
/// for the window's screenshot when want_shot.
std::unique_ptr<RunThread> launch_run(experiment::Config config, std::string out_dir, double speed, bool density, double after, bool want_shot,
                                      bool replace = false);

/// Runs work() on r's thread: what it returns (whether it completed) or throws, and that it
/// finished, go into r.s for the window.
void start_thread(RunThread& r, std::function<bool()> work);

/// Lets the run finish as fast as it can (interrupt: tells it to stop instead) and joins it.
void finish_run(RunThread& r, bool interrupt);

}  // namespace alm::viewer
