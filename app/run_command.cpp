// `alm run`: one experiment from a configuration file, into a run directory.
#include "run_command.hpp"

#include <alm/experiment/executor.hpp>
#include <alm/experiment/run.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <fcntl.h>
#include <unistd.h>

namespace alm::app {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// A fatal signal (a crash, an abort) still says so in the run's INCOMPLETE file before the
// process dies as it would have: only async-signal-safe calls, on a path prepared beforehand.
char g_incomplete[4096] = {};
extern "C" void on_fatal_signal(int sig) {
  const int fd = ::open(g_incomplete, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd >= 0) {
    char msg[64] = "crashed: signal ";
    std::size_t n = std::strlen(msg);
    char digits[8];
    int k = 0;
    for (int v = sig; v > 0 && k < 7; v /= 10) digits[k++] = static_cast<char>('0' + v % 10);
    while (k > 0) msg[n++] = digits[--k];
    msg[n++] = '\n';
    [[maybe_unused]] const ssize_t w = ::write(fd, msg, n);
    ::close(fd);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void note_fatal_signals_in(const std::string& run_dir) {
  const std::string path = (std::filesystem::path(run_dir) / "INCOMPLETE").string();
  if (path.size() >= sizeof g_incomplete) return;  // too long to keep: no note, the default death
  std::memcpy(g_incomplete, path.c_str(), path.size() + 1);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) {
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sa.sa_flags = static_cast<int>(SA_RESETHAND);
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace

int run_experiment(const RunCommand& o) {
  auto sets = o.sets;
  if (o.seed) sets.push_back("seed=" + std::to_string(*o.seed));
  const auto config = experiment::Config::load(o.config, sets);
  std::string out = o.out;
  if (out.empty()) {
    const std::string base = "runs/" + std::filesystem::path(o.config).stem().string() + "-seed" + std::to_string(config.spec().seed);
    out = o.force ? base : experiment::free_run_directory(base);
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  experiment::RunOptions ro;
  ro.out_dir = out;
  ro.replace = o.force;
  ro.placement = experiment::slurm_placement_from_environment();
  ro.stop = &g_stop;
  ro.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  ro.warn = [](const std::string& line) { std::fprintf(stderr, "warning: %s\n", line.c_str()); };
  note_fatal_signals_in(out);
  const auto r = experiment::run(config, ro);
  g_incomplete[0] = '\0';  // the run is over: a later crash has nothing to note
  if (!r.complete) {
    std::fprintf(stderr, "interrupted: %s is marked INCOMPLETE\n", out.c_str());
    return 130;
  }
  std::cout << r.summary.dump(2) << std::endl;
  std::fprintf(stderr, "run directory: %s\n", out.c_str());
  return 0;
}

}  // namespace alm::app
