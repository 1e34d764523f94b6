// alm/experiment/sweep.hpp — a grid of runs (groups x grid points x seeds), each run its own
// process, summarised as one table: the median and interquartile range of every metric per group.
//
// A sweep file:
//   seeds = [1, 2, 3]            # or a count: seeds = 10 means 1..10
//   keep_steps = "needed"        # or "all": every run's steps.csv kept (compact_run)
//   [[group]]
//   name = "active"
//   config = "../configs/particle.toml"   # relative to the sweep file
//   set = ["explore.cloud_size=50"]       # optional overrides
//   [grid]                                # optional: every combination of these values
//   "explore.cloud_std" = [0.5, 1.0]
//
// Output directory: one run directory per run (<group>[-<point>]/seed<k>), table.csv, table.md.
#pragma once

#include <Eigen/Core>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace alm::experiment {

struct SweepRun {
  std::string group;              ///< group name, with the grid point appended
  std::string config;             ///< path of the configuration file
  std::vector<std::string> sets;  ///< overrides, including seed=<k>
  std::string out_dir;
  std::int64_t seed = 1;
};

struct SweepPlan {
  std::vector<SweepRun> runs;
  std::vector<std::string> groups;    ///< in file order
  /// The sweep file's keep_steps: "needed" (default: a finished run's steps.csv is kept only where
  /// a figure or a table reads it, see compact_run) or "all".
  std::string keep_steps = "needed";
  std::vector<std::string> warnings;  ///< "<group>: ..." for each setting that may not work (resolve.hpp), once per group
};

/// Reads a sweep file into the list of runs under out_dir; `sets` are applied to every run after
/// its group's own overrides and grid point. Throws ConfigError naming the key.
SweepPlan plan_sweep(const std::string& path, const std::string& out_dir, const std::vector<std::string>& sets = {});

/// After a run of the sweep finished, with keep_steps = "needed": but for each group's first
/// seed (alm plot of a run, the viewer's replay), its steps.csv is replaced by what the sweep's
/// tables and figures read of it, every digit kept, so that they are the same and the run is a
/// fraction of its size, each gzip-compressed: visited.csv.gz, the states nmse_pooled scores on;
/// trusted.csv.gz, the trusted steps' true torque, prediction and bound, where the strategy
/// consults the bound (the calibration figures and tables); learning.csv.gz, every step's
/// prediction before learning it and its torque, for the particle (the sweep's learning curves). `summary` is the run's
/// summary.json. Returns whether it replaced them.
bool compact_run(const SweepPlan& plan, std::size_t index, const nlohmann::json& summary);

/// The states nmse_pooled scores a run's model on: (q, qd, observed qdd) of at most 2,000 rows
/// of its steps.csv, evenly spaced, or its visited.csv.gz (visited.csv, from before they were
/// compressed) where compact_run replaced the steps.
std::vector<Eigen::VectorXd> visited_states(const std::string& run_dir);

/// Whether a run finished: its summary.json exists and no INCOMPLETE beside it.
bool run_finished(const SweepRun& r);

/// What a run that did not finish left, in a few words: "not started", "INCOMPLETE: interrupted
/// after 120 samples", "no summary.json".
std::string run_state(const SweepRun& r);

/// For --resume: the runs that have not finished, in plan order. A finished run is never
/// touched, so it must be what the sweep asks for now: a finished run whose config.toml is not
/// the configuration its group, grid point, seed and `sets` resolve to (the sweep file, a
/// configuration it names, or --set changed since) is refused with a ConfigError naming it.
std::vector<std::size_t> unfinished_runs(const SweepPlan& plan);

/// A finished run (summary.json or manifest.json, no INCOMPLETE) whose files do not match its
/// manifest (manifest.hpp), or, made before manifests, whose summary.json is not readable JSON.
struct RunDamage {
  std::size_t index = 0;  ///< in plan.runs
  std::string what;       ///< "DIR: summary.json: 20 bytes where the manifest says 5130; ..."
};
struct Verification {
  std::vector<RunDamage> damaged;  ///< in plan order
  std::size_t verified = 0;        ///< finished runs whose every file matches its manifest
  std::size_t unverified = 0;      ///< finished runs without a manifest (made before manifests existed)
};
/// Verifies every finished run of the plan, `threads` at a time (each reads its files whole).
Verification verify_runs(const SweepPlan& plan, int threads = 1);

/// For --resume: moves a damaged run's directory, and its log beside it, to
/// OUT/damaged/<group>/seed<k> (or seed<k>-2, ... where that is taken); nothing is deleted.
/// Returns where it went.
std::string move_damaged_aside(const SweepPlan& plan, std::size_t index, const std::string& out);

/// The table of a finished sweep: one row per group, per metric median, q25, q75 and n (runs
/// that have the metric). `summaries[i]` belongs to plan.runs[i] (null if the run failed).
struct SweepTable {
  std::vector<std::string> metrics;
  struct Row {
    std::string group;
    int runs = 0, complete = 0;
    std::vector<double> median, q25, q75, mean;
    std::vector<int> n;
  };
  std::vector<Row> rows;
  /// The runs without a result, each "<group> seed<k>: <why>"; markdown() puts them first.
  std::vector<std::string> missing;
  std::string csv() const;
  std::string markdown() const;
};
SweepTable tabulate(const SweepPlan& plan, const std::vector<nlohmann::json>& summaries);
/// The same from each run's numbers (run_metrics(); empty: no result), so that a sweep of many
/// runs holds a few dozen numbers a run rather than every summary.
SweepTable tabulate(const SweepPlan& plan, const std::vector<std::vector<double>>& metrics);
/// The table's metrics, in its order.
const std::vector<std::string>& table_metrics();
/// A finished run's summary.json as the table reads it: one number per table_metrics() (NaN where
/// the run has none; the per-trial ones take the last trial, n_rfs sums, peak_torque its largest).
std::vector<double> run_metrics(const nlohmann::json& summary);

/// Scores every finished run's final model on one common set of states, so that a strategy is
/// not judged only on the states it chose: for each seed, the union of the states (q, qd,
/// observed qdd) every run of that seed visited (at most 2,000 from each run's steps.csv, evenly
/// spaced), and there the nMSE (eq. 5.2) of the run's model against its plant's true inverse
/// dynamics, into metrics[i] at nmse_pooled (runs with empty metrics have no result). Runs of a seed whose plants differ in their
/// number of joints are not pooled. Throws std::runtime_error naming an unreadable file.
/// `progress`, if given, hears of each seed as it starts (large models make this slow), from
/// any of the `threads` that score the seeds in parallel (the numbers do not depend on them).
void add_pooled_nmse(const SweepPlan& plan, std::vector<std::vector<double>>& metrics, const std::function<void(const std::string&)>& progress = {},
                     int threads = 1);

/// Quantile q in [0, 1] of the values, linearly interpolated (NaN for none).
double quantile(std::vector<double> values, double q);

}  // namespace alm::experiment
