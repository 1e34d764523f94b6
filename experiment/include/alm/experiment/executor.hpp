// alm/experiment/executor.hpp — how a sweep's runs are carried out. Each run is the command line's
// `PROGRAM run CONFIG --out DIR --set ...` as a process of its own, its output into DIR.log; an
// executor starts them and reports each as it ends. LocalPool runs them on this machine, a few
// at a time.
#pragma once

#include "alm/experiment/sweep.hpp"

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>

namespace alm::experiment {

/// A run that ended: plan.runs[index], whether it finished (exit 0 and a summary.json), its log.
struct RunOutcome {
  std::size_t index = 0;
  bool finished = false;
  std::string log;
};

class Executor {
 public:
  virtual ~Executor() = default;
  /// Carries out every run of the plan, calling on_end as each ends (on the calling thread).
  /// When *stop becomes true, runs not started are not started and the running ones are sent
  /// SIGINT and waited for; returns false then, true when every run ended.
  virtual bool execute(const SweepPlan& plan, const std::function<void(const RunOutcome&)>& on_end, const std::atomic<bool>* stop) = 0;
};

/// Child processes on this machine, `jobs` at a time (>= 1). `program` is the alm binary.
class LocalPool final : public Executor {
 public:
  LocalPool(std::string program, int jobs);
  bool execute(const SweepPlan& plan, const std::function<void(const RunOutcome&)>& on_end, const std::atomic<bool>* stop) override;

 private:
  std::string program_;
  int jobs_;
};

}  // namespace alm::experiment
