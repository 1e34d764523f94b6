#include "run_commands.hpp"

#include <alm/experiment/run.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace alm::app {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

int run_experiment(const RunCommand& o) {
  const auto config = experiment::Config::load(o.config, o.sets);
  std::string out = o.out;
  if (out.empty()) {
    out = "runs/" + std::filesystem::path(o.config).stem().string() + "-seed" + std::to_string(config.integer("seed"));
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  experiment::RunOptions ro;
  ro.out_dir = out;
  ro.stop = &g_stop;
  const auto r = experiment::run(config, ro);
  if (!r.complete) {
    std::fprintf(stderr, "interrupted: %s is marked INCOMPLETE\n", out.c_str());
    return 130;
  }
  std::cout << r.summary.dump(2) << std::endl;
  std::fprintf(stderr, "run directory: %s\n", out.c_str());
  return 0;
}

}  // namespace alm::app
