// `alm sweep`: a grid of runs from a sweep file.
#pragma once

#include <string>
#include <vector>

namespace alm::app {

struct SweepCommand {
  std::string sweep;
  std::string out;                ///< empty: results/<sweep name>
  int jobs = 0;                   ///< 0: one per core
  std::vector<std::string> sets;  ///< overrides for every run, after each group's own
  bool force = false;             ///< replace run directories left by an earlier sweep
  bool resume = false;            ///< run only what has no summary.json; finished runs untouched
  bool tabulate = false;          ///< run nothing: the tables of what the directory holds
  bool slurm = false;             ///< submit to Slurm as array jobs instead of running here
  bool no_wait = false;           ///< with slurm: submit, print the job ids, return
  std::string slurm_partition, slurm_time, slurm_mem;
  int slurm_max_parallel = 0;
  std::vector<std::string> slurm_args;  ///< passed to sbatch as they are
  double slurm_poll = 2.0;              ///< seconds between squeue calls while waiting
  bool no_pooled = false;               ///< skip nmse_pooled (it reads every run's steps.csv)
  std::string log;                      ///< also write every line the sweep says into this file (appended)
};

/// Runs every run of a sweep (in parallel processes here, or as Slurm array tasks), then writes
/// table.csv and table.md. Exit code.
int run_sweep(const SweepCommand& o);

}  // namespace alm::app
