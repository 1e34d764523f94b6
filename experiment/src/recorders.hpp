// Where a run's steps go. Session::act makes one StepRecord per control step and hands it to
// each recorder in turn; none of them changes what the run computes:
//   StepsCsvWriter  steps.csv (its schema: alm/experiment/steps_csv.hpp)
//   Scorer          the counts, the peak torques and how the bound held where it was trusted
//   StepFeed        an observer's callback (the live view)
// After the run, score_visited() reads steps.csv back to score the final model on every state
// the run visited. Private to the experiment module.
#pragma once

#include "alm/experiment/steps_csv.hpp"
#include "step_log.hpp"

#include <alm/explore/trust.hpp>

#include <functional>
#include <string>

namespace alm::experiment {

class Recorder {
 public:
  virtual ~Recorder() = default;
  virtual void record(const StepRecord& r) = 0;
};

class StepsCsvWriter final : public Recorder {
 public:
  /// Creates the file with its header (std::runtime_error naming it when it cannot).
  StepsCsvWriter(const std::string& path, int dof);
  void record(const StepRecord& r) override;
  /// Writes what is buffered (StepLog's policy: alm/experiment/src/step_log.hpp).
  void flush() { log_.flush(); }
  void close() { log_.close(); }
  const std::string& path() const { return log_.path(); }

 private:
  StepLog log_;
  std::string row_;  ///< the row being written (its capacity reused)
};

class Scorer final : public Recorder {
 public:
  /// How the bound held on the steps where the model was trusted (its prediction at the
  /// desired acceleration against the true inverse dynamics there): (step, joint) pairs within
  /// 1 and 2 sigma, and steps with any joint's error above theta.
  struct TrustedCalibration {
    long steps = 0, pairs = 0, within_1sigma = 0, within_2sigma = 0, over_theta = 0;
  };
  /// `rule` is the run's trust rule in force (it may change between trials); it must outlive the scorer.
  explicit Scorer(const explore::TrustRule& rule) : rule_(&rule) {}
  void record(const StepRecord& r) override;

  long samples(explore::Mode m) const { return counts_[static_cast<int>(m)]; }
  long samples_total() const { return counts_[0] + counts_[1] + counts_[2]; }
  /// Steps under the high-gain PID, and the largest |tau| applied on each joint.
  long samples_high_gain() const { return high_gain_; }
  const Eigen::VectorXd& peak_torque() const { return peak_torque_; }
  const TrustedCalibration& trusted_calibration() const { return calib_; }

 private:
  const explore::TrustRule* rule_;
  long counts_[3] = {0, 0, 0};
  long high_gain_ = 0;
  Eigen::VectorXd peak_torque_;
  TrustedCalibration calib_;
};

class StepFeed final : public Recorder {
 public:
  explicit StepFeed(std::function<void(const StepRecord&)> f) : f_(std::move(f)) {}
  void record(const StepRecord& r) override { f_(r); }

 private:
  std::function<void(const StepRecord&)> f_;
};

/// Scores of the final model over everything the run visited, read back from steps.csv (the
/// run keeps no history in memory): nMSE (thesis eq. 5.2) against the true inverse dynamics at
/// the observed accelerations on all samples and on the controlled ones, and the fraction of
/// exploring samples with q0 in [-1, 3] (the particle's most nonlinear stretch, thesis section 5.1).
struct Visited {
  double nmse_all, nmse_controlled, exploring_in_region;
};
Visited score_visited(const std::string& steps_csv, const sim::Plant& plant, const learn::Learner& model);

}  // namespace alm::experiment
