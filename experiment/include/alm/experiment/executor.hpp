// alm/experiment/executor.hpp — how a sweep's runs are carried out. Each run is the command line's
// `PROGRAM run CONFIG --out DIR --set ...` as a process of its own, its output into DIR.log; an
// executor starts them and reports each as it ends. LocalPool runs them on this machine, a few
// at a time; SlurmArray submits them to a Slurm cluster as one array job (one task per run).
#pragma once

#include "alm/experiment/sweep.hpp"

#include <atomic>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace alm::experiment {

/// A run that ended: plan.runs[index], whether it finished (exit 0 and a summary.json), its log,
/// and where it did not finish, how it ended (an exit status, a signal, a Slurm job state).
struct RunOutcome {
  std::size_t index = 0;
  bool finished = false;
  std::string log;
  std::string state;  ///< "" when finished; else e.g. "exit status 1", "FAILED, exit code 1:0"
};

class Executor {
 public:
  virtual ~Executor() = default;
  /// Carries out the runs plan.runs[i] for i in `todo` (in that order), calling on_end as each
  /// ends (on the calling thread). When *stop becomes true, it
  /// stops (see each executor) and returns false; true when every run ended.
  virtual bool execute(const SweepPlan& plan, const std::vector<std::size_t>& todo, const std::function<void(const RunOutcome&)>& on_end,
                       const std::atomic<bool>* stop) = 0;
};

/// Child processes on this machine, `jobs` at a time (>= 1). On a stop, runs not started are not
/// started and the running ones are sent SIGINT (each marks its directory INCOMPLETE) and waited
/// for. A run dies with the process that started it (PR_SET_PDEATHSIG): a sweep killed outright
/// leaves no run going, only INCOMPLETE directories.
class LocalPool final : public Executor {
 public:
  /// Each run is `program run ...` (program: the alm binary), started with exec.
  LocalPool(std::string program, int jobs);
  /// Each run is a forked copy of this process calling `run_in_child(run)` (its exit code; an
  /// exception is printed as `error: ...` and exits 1): the code `alm run` executes, without
  /// loading the program anew, which on a small virtual machine costs ~20 ms a run and scales
  /// badly with cores. The caller must be single-threaded when execute() forks.
  LocalPool(std::function<int(const SweepRun&)> run_in_child, int jobs);
  bool execute(const SweepPlan& plan, const std::vector<std::size_t>& todo, const std::function<void(const RunOutcome&)>& on_end,
               const std::atomic<bool>* stop) override;

 private:
  std::string program_;
  std::function<int(const SweepRun&)> run_in_child_;
  int jobs_;
};

/// How a sweep is submitted to Slurm: each maps to an sbatch option; `extra` passes through.
struct SlurmOptions {
  std::string partition;          ///< --partition (empty: the cluster's default)
  std::string time;               ///< --time, per run (empty: the partition's default)
  std::string mem;                ///< --mem, per run (empty: the cluster's default)
  int max_parallel = 0;           ///< the array's %N: at most N runs at once (0: no limit)
  std::vector<std::string> extra; ///< further sbatch arguments, as given
  double poll_seconds = 2.0;      ///< how often squeue is asked while waiting
};

/// Thrown when Slurm cannot take the sweep (no client commands, no controller, an unknown
/// partition, sbatch refusing): before anything of the sweep is written.
struct SlurmError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A Slurm cluster reached through its client commands (sbatch, squeue, sacct, scontrol, sinfo
/// on PATH). The sweep directory's `slurm/` holds what the tasks read and write: run-task.sh (the
/// batch script), tasks/<i> (run i's command line), exit/<i> (its exit status), logs/ (Slurm's own
/// output per task), jobs.txt (one line per submitted array). Task i of an array is run i of the
/// plan (an offset where the plan is larger than the cluster's MaxArraySize, see submit).
class SlurmArray final : public Executor {
 public:
  /// `program`: the alm binary, as an absolute path every node can reach; `sweep_dir`: the
  /// sweep's output directory (shared with the nodes). `progress` hears one line per change.
  SlurmArray(std::string program, std::string sweep_dir, SlurmOptions options, std::function<void(const std::string&)> progress = {});

  /// Checks that the cluster answers and knows the partition; throws SlurmError saying why not.
  void check_reachable() const;
  /// Submits plan.runs[i], i in todo, as array jobs (more than one only where the indices exceed
  /// the cluster's MaxArraySize; with max_parallel each waits for the one before it) and returns
  /// their job ids. Throws SlurmError with sbatch's message if it refuses.
  std::vector<std::string> submit(const SweepPlan& plan, const std::vector<std::size_t>& todo);
  /// Waits for submitted arrays, reporting each task as it leaves the queue. On a stop it
  /// returns false at once and the jobs go on (they belong to the cluster now).
  bool wait(const SweepPlan& plan, const std::vector<std::string>& jobs, const std::vector<std::size_t>& todo,
            const std::function<void(const RunOutcome&)>& on_end, const std::atomic<bool>* stop);
  /// submit, then wait.
  bool execute(const SweepPlan& plan, const std::vector<std::size_t>& todo, const std::function<void(const RunOutcome&)>& on_end,
               const std::atomic<bool>* stop) override;

  /// How run i ended, from what its task left (exit/<i>) and what Slurm recorded (sacct where
  /// accounting runs, else the jobcomp/filetxt file), for a run that did not finish.
  std::string end_state(std::size_t index) const;

  /// Reads slurm/jobs.txt of an earlier submission into this executor, so that end_state knows
  /// each run's job and task (for --tabulate); the newest submission of a run wins.
  void recall();

  /// The runs of the submitted (or recalled) arrays still in Slurm's queue, with their state
  /// code (PD pending, R running, CG completing, ...); nullopt if squeue does not answer, with
  /// its message in *error.
  std::optional<std::map<std::size_t, std::string>> queue(std::string* error = nullptr) const;

 private:
  std::string program_, dir_;
  SlurmOptions opt_;
  std::function<void(const std::string&)> progress_;
  std::map<std::size_t, std::pair<std::string, std::size_t>> task_of_;  ///< run index -> (array job id, task id)
};

/// Where a sweep run is recorded as having come from the scheduler: `slurm.json` in its run
/// directory (job id, array job and task id, node), written by `alm run` under Slurm.
nlohmann::json slurm_placement_from_environment();

}  // namespace alm::experiment
