// `alm sweep`: a grid of runs, carried out by an executor (alm/experiment/executor.hpp), then
// scored on common states and tabulated.
#include "sweep_command.hpp"

#include <alm/experiment/executor.hpp>
#include <alm/experiment/run.hpp>
#include <alm/experiment/sweep.hpp>
#include <alm/io/atomic_file.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

namespace alm::app {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_sweep_signal(int) { g_stop.store(true); }

// What a finished run found, in a few words for the progress line: the particle's goal and
// samples, the arm's threshold and its final nMSE on the movement.
std::string outcome(const nlohmann::json& s) {
  auto num = [&](const char* key) { return s.contains(key) && s[key].is_number() ? s[key].get<double>() : NAN; };
  char buf[160];
  if (s.value("task", std::string()) == "particle") {
    std::snprintf(buf, sizeof buf, "%s in %d trial(s), %.0f samples", s.value("reached_goal", false) ? "goal" : "no goal", s.value("trials", 0),
                  num("samples_total"));
  } else {
    const double at = num("samples_to_threshold");
    double last = NAN;
    if (s.contains("nmse_task") && s["nmse_task"].is_array() && !s["nmse_task"].empty() && s["nmse_task"].back().is_number())
      last = s["nmse_task"].back().get<double>();
    if (std::isfinite(at))
      std::snprintf(buf, sizeof buf, "threshold at %.0f samples, nMSE %.3g", at, last);
    else
      std::snprintf(buf, sizeof buf, "threshold not reached in %.0f samples, nMSE %.3g", num("samples_total"), last);
  }
  return buf;
}

}  // namespace

int run_sweep(const SweepCommand& o) {
  std::string out = o.out.empty() ? "results/" + std::filesystem::path(o.sweep).stem().string() : o.out;
  const auto plan = experiment::plan_sweep(o.sweep, out, o.sets);
  // Every run directory is checked before anything starts: an earlier sweep's results are
  // never mixed with new ones, and are replaced only when asked (--force).
  std::size_t taken = 0;
  std::string first;
  for (const auto& r : plan.runs) {
    std::error_code ec;
    if (std::filesystem::exists(r.out_dir, ec) && !(std::filesystem::is_directory(r.out_dir, ec) && std::filesystem::is_empty(r.out_dir, ec))) {
      if (!o.force) {
        if (first.empty()) first = r.out_dir;
        ++taken;
      } else if (!experiment::is_run_directory(r.out_dir)) {
        experiment::clear_run_directory(r.out_dir);  // throws, naming what no run writes
      }
    }
  }
  if (taken > 0) {
    throw std::runtime_error(out + ": " + std::to_string(taken) + " of the sweep's " + std::to_string(plan.runs.size()) + " run directories exist (" +
                             first + ", ...): nothing was run; --out DIR for a new sweep, or --force to replace them");
  }
  if (o.force)
    for (const auto& r : plan.runs) experiment::clear_run_directory(r.out_dir);
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::signal(SIGINT, on_sweep_signal);
  std::signal(SIGTERM, on_sweep_signal);
  std::fprintf(stderr, "sweep: %zu runs in %zu groups, %d at a time, into %s\n", plan.runs.size(), plan.groups.size(), jobs, out.c_str());
  std::vector<nlohmann::json> summaries(plan.runs.size());
  std::size_t done = 0, failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  experiment::LocalPool pool("/proc/self/exe", jobs);
  const bool complete = pool.execute(
      plan,
      [&](const experiment::RunOutcome& r) {
        ++done;
        const auto& run = plan.runs[r.index];
        if (r.finished)
          summaries[r.index] = nlohmann::json::parse(io::read_file(run.out_dir + "/summary.json"));
        else
          ++failed;
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::string what = r.finished ? "done, " + outcome(summaries[r.index]) : "FAILED, see " + r.log;
        std::fprintf(stderr, "[%zu/%zu] %s %s: %s (%.1f s elapsed)\n", done, plan.runs.size(), run.group.c_str(), run.sets.back().c_str(),
                     what.c_str(), elapsed);
      },
      &g_stop);
  if (!complete) {
    std::fprintf(stderr, "interrupted: the sweep's table was not written\n");
    return 130;
  }
  if (failed == plan.runs.size()) {
    std::fprintf(stderr, "sweep: no run finished; no table written (the run logs say why)\n");
    return 1;
  }
  std::fprintf(stderr, "sweep: scoring every model on the states all runs of its seed visited (nmse_pooled)\n");
  const auto pooled_start = std::chrono::steady_clock::now();
  experiment::add_pooled_nmse(plan, summaries, [&](const std::string& what) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - pooled_start).count();
    std::fprintf(stderr, "sweep: nmse_pooled: %s (%.1f s elapsed)\n", what.c_str(), s);
  });
  const auto table = experiment::tabulate(plan, summaries);
  io::write_atomically(out + "/table.csv", table.csv());
  io::write_atomically(out + "/table.md", table.markdown());
  std::cout << table.markdown();
  std::fprintf(stderr, "table: %s/table.md (%zu of %zu runs complete)\n", out.c_str(), plan.runs.size() - failed, plan.runs.size());
  return failed == 0 ? 0 : 1;
}

}  // namespace alm::app
