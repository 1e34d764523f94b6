// `alm sweep`: a grid of runs, carried out by an executor (alm/experiment/executor.hpp), then
// scored on common states and tabulated.
#include "sweep_command.hpp"

#include "progress.hpp"
#include "run_command.hpp"
#include "sweep_lock.hpp"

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
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>


namespace alm::app {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_sweep_signal(int) { g_stop.store(true); }

// What a finished run found, in a few words for the progress line: the particle's goal and
// samples, the arm's threshold and its final nMSE on the movement (with a family: on its held-out
// movements).
std::string outcome(const nlohmann::json& s) {
  auto num = [&](const char* key) { return s.contains(key) && s[key].is_number() ? s[key].get<double>() : NAN; };
  char buf[160];
  if (s.value("task", std::string()) == "particle") {
    std::snprintf(buf, sizeof buf, "%s in %d trial(s), %.0f samples", s.value("reached_goal", false) ? "goal" : "no goal", s.value("trials", 0),
                  num("samples_total"));
  } else if (s.contains("nmse_family")) {  // a family: judged on its held-out movements
    const double at = num("samples_to_family_threshold");
    double last = NAN;
    if (s["nmse_family"].is_array() && !s["nmse_family"].empty() && s["nmse_family"].back().is_number()) last = s["nmse_family"].back().get<double>();
    if (std::isfinite(at))
      std::snprintf(buf, sizeof buf, "family learned at %.0f samples, held-out median nMSE %.3g", at, last);
    else
      std::snprintf(buf, sizeof buf, "family not learned in %.0f samples, held-out median nMSE %.3g", num("samples_total"), last);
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

namespace {

// Refuses options that do not go together, before anything is read.
void check_options(const SweepCommand& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("sweep: " + what); };
  const bool slurm_opts = !o.slurm_partition.empty() || !o.slurm_time.empty() || !o.slurm_mem.empty() || o.slurm_max_parallel != 0 ||
                          !o.slurm_args.empty() || o.no_wait;
  if (slurm_opts && !o.slurm) bad("--no-wait and --slurm-* options need --slurm");
  if (o.tabulate && (o.resume || o.force || o.slurm || o.jobs != 0)) bad("--tabulate runs nothing: it takes no --resume, --force, --slurm or --jobs");
  if (o.resume && o.force) bad("--resume keeps finished runs and --force replaces them: choose one");
  if (o.slurm && o.jobs != 0) bad("--jobs is for sweeps on this machine; on Slurm, --slurm-max-parallel limits the runs at once");
  if (o.slurm_max_parallel < 0) bad("--slurm-max-parallel must be >= 0");
  if (o.jobs < 0) bad("--jobs must be >= 1");
}

std::string run_label(const experiment::SweepRun& r) { return r.group + " seed" + std::to_string(r.seed); }

template <class... A>
std::string format(const char* f, A... a) {
  char b[1024];
  std::snprintf(b, sizeof b, f, a...);
  return b;
}

// Scores the finished runs on common states and writes the tables. `missing` lists the runs
// without a result; the exit code says whether there are any.
int write_tables(const experiment::SweepPlan& plan, std::vector<std::vector<double>>& summaries, const std::vector<std::string>& missing,
                 const std::string& out, int threads, bool pooled, Reporter& say) {
  if (missing.size() == plan.runs.size()) {
    for (std::size_t k = 0; k < missing.size() && k < 10; ++k) say.note("sweep: " + missing[k]);
    if (missing.size() > 10) say.note(format("sweep: ... and %zu more", missing.size() - 10));
    say.note("sweep: no run finished; no table written (the run logs say why)");
    return 1;
  }
  if (pooled) {
    say.progress("sweep: scoring every model on the states all runs of its seed visited (nmse_pooled)");
    const auto pooled_start = std::chrono::steady_clock::now();
    experiment::add_pooled_nmse(plan, summaries, [&](const std::string& what) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - pooled_start).count();
      say.progress(format("sweep: nmse_pooled: %s (%.1f s elapsed)", what.c_str(), s));
    }, threads);
  } else {
    say.note("sweep: no common-states scoring (--no-pooled): the tables read only each run's summary.json");
  }
  auto table = experiment::tabulate(plan, summaries);
  table.missing = missing;
  io::write_atomically(out + "/table.csv", table.csv());
  io::write_atomically(out + "/table.md", table.markdown());
  std::cout << table.markdown();
  say.note(format("table: %s/table.md (%zu of %zu runs complete)", out.c_str(), plan.runs.size() - missing.size(), plan.runs.size()));
  if (!missing.empty()) {
    say.note(format("error: sweep: %zu of %zu runs have no result (listed at the top of %s/table.md)", missing.size(), plan.runs.size(), out.c_str()));
  }
  return missing.empty() ? 0 : 1;
}

int cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

nlohmann::json read_summary(const experiment::SweepRun& r) {
  const std::string path = r.out_dir + "/summary.json";
  try {
    return nlohmann::json::parse(io::read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not readable JSON (" + e.what() + ")");
  }
}

// How the finished runs' files held up, in one line (after the damaged ones were named).
std::string verified_line(const experiment::Verification& v) {
  std::string s = format("sweep: %zu finished runs verified against their manifests", v.verified);
  if (v.unverified) s += format(", %zu without one (made before manifests: not verifiable)", v.unverified);
  if (!v.damaged.empty()) s += format(", %zu damaged", v.damaged.size());
  return s;
}

}  // namespace

int run_sweep(const SweepCommand& o) {
  check_options(o);
  std::string out = o.out.empty() ? "results/" + std::filesystem::path(o.sweep).stem().string() : o.out;
  const auto plan = experiment::plan_sweep(o.sweep, out, o.sets);
  if (o.tabulate && !std::filesystem::is_directory(out)) throw std::runtime_error(out + ": no such sweep directory to tabulate");
  // the lock of a directory that exists is taken at once; a new one is made, locked, only once
  // everything that can be checked is (below), so that a sweep refused leaves nothing behind
  std::optional<SweepLock> lock;
  if (std::filesystem::is_directory(out)) lock.emplace(out);
  Reporter say(o.log);
  for (const auto& w : plan.warnings) say.note("warning: " + w);
  // each finished run's numbers as the tables read them (run_metrics), not its whole summary: a
  // sweep of many runs holds a few dozen numbers a run
  std::vector<std::vector<double>> summaries(plan.runs.size());
  std::vector<std::string> missing;

  if (o.tabulate) {
    // The tables of what the directory holds now; a run without a result says what it left.
    experiment::SlurmArray slurm("", out, {});
    slurm.recall();
    const bool submitted = std::filesystem::exists(std::filesystem::path(out) / "slurm" / "jobs.txt");
    std::map<std::size_t, std::string> queued;
    if (submitted) {
      std::string err;
      if (const auto q = slurm.queue(&err))
        queued = *q;
      else
        say.note(format("sweep: cannot ask Slurm which runs are still queued (%s)", err.c_str()));
    }
    const auto checked = experiment::verify_runs(plan, cores());
    std::map<std::size_t, std::string> damaged;
    for (const auto& d : checked.damaged) {
      damaged[d.index] = d.what;
      say.note("sweep: damaged: " + d.what + "; not tabulated (--resume moves it aside and redoes it)");
    }
    say.note(verified_line(checked));
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      const auto& r = plan.runs[i];
      if (const auto d = damaged.find(i); d != damaged.end()) {  // never tabulated: --resume moves it aside and redoes it
        missing.push_back(run_label(r) + ": damaged: " + d->second + " (--resume moves it aside and redoes it)");
        continue;
      }
      if (experiment::run_finished(r)) {
        summaries[i] = experiment::run_metrics(read_summary(r));
        continue;
      }
      std::string why = experiment::run_state(r);
      if (const auto q = queued.find(i); q != queued.end())
        why = "still in Slurm's queue (" + q->second + ")";
      else if (submitted && std::filesystem::exists(std::filesystem::path(out) / "slurm" / "exit" / std::to_string(i)))
        why += " (" + slurm.end_state(i) + ")";
      missing.push_back(run_label(r) + ": " + why + ", log " + r.out_dir + ".log");
    }
    say.note(format("sweep: tabulating %s: %zu of %zu runs finished", out.c_str(), plan.runs.size() - missing.size(), plan.runs.size()) +
             (queued.empty() ? std::string() : format(", %zu still queued or running on Slurm", queued.size())));
    return write_tables(plan, summaries, missing, out, cores(), !o.no_pooled, say);
  }

  std::vector<std::size_t> todo;
  if (o.resume && std::filesystem::exists(std::filesystem::path(out) / "slurm" / "jobs.txt")) {
    // Runs an earlier submission left in Slurm's queue (its sweep stopped waiting, or was killed)
    // are still to write their directories: a resume that cleared and resubmitted them would
    // have two tasks writing one run. Refused, naming them, until they have left the queue.
    experiment::SlurmArray earlier("", out, {});
    earlier.recall();
    std::string err;
    const auto queued = earlier.queue(&err);
    if (!queued)
      throw std::runtime_error(out + ": cannot ask Slurm which of this sweep's runs are still queued (" + err +
                               "): nothing was done; --resume once squeue answers");
    if (!queued->empty()) {
      std::string names;
      std::size_t shown = 0;
      for (const auto& [i, state] : *queued)
        if (shown++ < 5) names += (names.empty() ? "" : ", ") + (i < plan.runs.size() ? run_label(plan.runs[i]) : "run " + std::to_string(i)) + " (" + state + ")";
      throw std::runtime_error(out + ": " + std::to_string(queued->size()) + " of this sweep's runs are still in Slurm's queue (" + names +
                               (queued->size() > 5 ? ", ..." : "") + "): nothing was done; wait for them to end, or scancel them, then --resume");
    }
  }
  if (o.resume) {
    // A damaged run (a file that does not match its manifest) is moved aside, never deleted, and
    // redone like one that never ran.
    const auto checked = experiment::verify_runs(plan, cores());
    for (const auto& d : checked.damaged)
      say.note("sweep: damaged: " + d.what + "; moved to " + experiment::move_damaged_aside(plan, d.index, out) + ", to be redone");
    say.note(verified_line(checked));
    todo = experiment::unfinished_runs(plan);  // throws where a finished run no longer matches the sweep
    // An unfinished run is redone from scratch; only run directories are ever cleared.
    for (std::size_t i : todo)
      if (!experiment::is_run_directory(plan.runs[i].out_dir)) experiment::clear_run_directory(plan.runs[i].out_dir);  // throws, naming it
    say.note(format("sweep: resuming %s: %zu of %zu runs finished (left as they are), %zu to run", out.c_str(), plan.runs.size() - todo.size(),
                 plan.runs.size(), todo.size()));
    // what each left, so that nothing that stopped a run goes unsaid (a sweep killed before it
    // could report its runs' ends): the run's own state, and Slurm's word where it ran there
    std::optional<experiment::SlurmArray> earlier;
    if (std::filesystem::exists(std::filesystem::path(out) / "slurm" / "jobs.txt")) {
      earlier.emplace("", out, experiment::SlurmOptions{});
      earlier->recall();
    }
    for (std::size_t k = 0; k < todo.size() && k < 20; ++k) {
      const auto& r = plan.runs[todo[k]];
      std::string state = experiment::run_state(r);
      if (earlier && std::filesystem::exists(std::filesystem::path(out) / "slurm" / "exit" / std::to_string(todo[k])))
        state += " (" + earlier->end_state(todo[k]) + ")";
      say.note("sweep: to run again: " + run_label(r) + ": " + state);
    }
    if (todo.size() > 20) say.note(format("sweep: ... and %zu more to run", todo.size() - 20));
  } else {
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
                               first + ", ...): nothing was run; --resume to finish that sweep, --out DIR for a new one, or --force to replace them");
    }
    for (std::size_t i = 0; i < plan.runs.size(); ++i) todo.push_back(i);
  }

  const int jobs = o.jobs > 0 ? o.jobs : cores();
  std::unique_ptr<experiment::Executor> executor;
  experiment::SlurmArray* slurm = nullptr;
  if (o.slurm) {
    experiment::SlurmOptions so;
    so.partition = o.slurm_partition;
    so.time = o.slurm_time;
    so.mem = o.slurm_mem;
    so.max_parallel = o.slurm_max_parallel;
    so.extra = o.slurm_args;
    so.poll_seconds = o.slurm_poll;
    auto s = std::make_unique<experiment::SlurmArray>(std::filesystem::canonical("/proc/self/exe").string(), out, so,
                                                      [&say](const std::string& line) { say.note(line); });
    s->check_reachable();  // before any run directory is touched
    slurm = s.get();
    executor = std::move(s);
  } else {
    say.note(format("sweep: %zu runs in %zu groups, %d at a time, into %s", todo.size(), plan.groups.size(), jobs, out.c_str()));
    // Each run is a fork of this process doing what `alm run` does (no exec: see LocalPool).
    executor = std::make_unique<experiment::LocalPool>(
        [](const experiment::SweepRun& r) {
          RunCommand c;
          c.config = r.config;
          c.sets = r.sets;
          c.out = r.out_dir;
          return run_experiment(c);
        },
        jobs);
  }
  if (!lock) lock.emplace(out);
  if (o.force)
    for (const auto& r : plan.runs) experiment::clear_run_directory(r.out_dir);
  else if (o.resume)
    for (std::size_t i : todo) experiment::clear_run_directory(plan.runs[i].out_dir);

  if (slurm && o.no_wait) {
    const auto jobs = slurm->submit(plan, todo);
    for (const auto& j : jobs) std::cout << j << "\n";
    std::string ids;
    for (const auto& j : jobs) ids += " " + j;
    say.note(format("sweep: %zu runs submitted as array job%s%s; once they end: alm sweep %s --out %s --tabulate", todo.size(), jobs.size() > 1 ? "s" : "",
                    ids.c_str(), o.sweep.c_str(), out.c_str()));
    return 0;
  }

  std::signal(SIGINT, on_sweep_signal);
  std::signal(SIGTERM, on_sweep_signal);
  std::size_t done = 0;
  std::string disk_full;  // the first run that failed for a full disk: every run after it would too
  std::vector<bool> failed(plan.runs.size(), false);
  std::vector<std::string> why(plan.runs.size());
  const auto t0 = std::chrono::steady_clock::now();
  const bool complete = executor->execute(
      plan, todo,
      [&](const experiment::RunOutcome& r) {
        ++done;
        const auto& run = plan.runs[r.index];
        std::string found;
        if (r.finished) {
          const nlohmann::json summary = read_summary(run);
          summaries[r.index] = experiment::run_metrics(summary);
          found = outcome(summary);
          try {
            experiment::compact_run(plan, r.index, summary);  // its steps.csv kept only where a figure or table reads it
          } catch (const std::exception& e) {
            say.note("warning: " + run.out_dir + ": its steps.csv is kept whole (" + e.what() + ")");
          }
        } else {
          failed[r.index] = true;
          why[r.index] = r.state + ", log " + r.log;
          // A full disk fails every run after it the same way: a local sweep starts no more and
          // stops the ones going (marked INCOMPLETE), so that --resume, once there is room, redoes
          // them. (On Slurm the tasks are the cluster's: each says so in its line.)
          if (!slurm && disk_full.empty() && r.state.find("No space left on device") != std::string::npos) {
            disk_full = run_label(run) + ": " + r.state;
            g_stop.store(true);
          }
        }
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::string what = r.finished ? "done, " + found : "FAILED (" + r.state + "), see " + r.log;
        // the time left, from the pace so far (runs of one sweep take alike long, roughly)
        const double left = elapsed / static_cast<double>(done) * static_cast<double>(todo.size() - done);
        const std::string line = format("[%zu/%zu] %s %s: %s (%.1f s elapsed, about %.0f s left)", done, todo.size(), run.group.c_str(),
                                        run.sets.back().c_str(), what.c_str(), elapsed, left);
        if (r.finished)
          say.progress(line);
        else
          say.note(line);  // a failure stays on the screen
      },
      &g_stop);
  if (!complete && !disk_full.empty()) {
    std::size_t finished = 0;
    for (const auto& r : plan.runs) finished += experiment::run_finished(r) ? 1 : 0;
    say.note(format("error: %s: the disk is full (%s): no more runs were started and those going were stopped (marked INCOMPLETE); "
                    "%zu of %zu runs finished; make room on its file system, then --resume",
                    out.c_str(), disk_full.c_str(), finished, plan.runs.size()));
    return 1;
  }
  if (!complete) {
    if (slurm)
      say.note(format("interrupted: stopped waiting; the Slurm jobs go on (scancel to stop them); once they end: alm sweep %s --out %s --tabulate",
                      o.sweep.c_str(), out.c_str()));
    else
      say.note("interrupted: the sweep's table was not written; the runs that were going are marked INCOMPLETE (--resume redoes them)");
    return 130;
  }
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const auto& r = plan.runs[i];
    if (!summaries[i].empty()) continue;
    if (!failed[i] && experiment::run_finished(r)) {
      summaries[i] = experiment::run_metrics(read_summary(r));  // finished by an earlier sweep (--resume)
      continue;
    }
    missing.push_back(run_label(r) + ": " + (failed[i] ? why[i] : experiment::run_state(r)));
  }
  return write_tables(plan, summaries, missing, out, o.slurm ? cores() : jobs, !o.no_pooled, say);
}

}  // namespace alm::app
