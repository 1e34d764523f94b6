// What every task shares during a run: the plant, the learner, the random generator, and the
// record of every step. Private to the experiment module.
#pragma once

#include "alm/experiment/config.hpp"
#include "alm/experiment/run.hpp"
#include "random.hpp"
#include "step_log.hpp"

#include <alm/lwpr.hpp>
#include <alm/sim/plant.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

/// Why a step was taken (steps.csv's `mode`).
enum class Mode { initial, controlled, exploring };
const char* mode_name(Mode m);

struct TrialRecord {
  int trial = 0;
  bool reached = false;
  std::string end;  ///< goal, stuck, overshoot, step_limit, explored, tracked, interrupted
  long steps = 0, controlled = 0, exploring = 0, initial = 0;
  int setpoints = 0;
  double tracking_rmse = NAN;  ///< arm: along the movement, rad
  double nmse_task = NAN;      ///< model vs truth on the task's states (arm: the movement; particle: the plan to the goal)
  double theta = NAN;          ///< the threshold in force during the trial
  std::string strategy;        ///< the strategy in force during the trial
};

struct Prediction {
  Eigen::VectorXd tau, conf;
  bool finite = false;
};

class Session {
 public:
  /// Writes steps.csv and trials.csv into run_dir as the run goes.
  Session(const Config& c, std::unique_ptr<sim::Plant> plant, const RunOptions& options, const std::string& run_dir);

  Config config;  ///< the run's own copy: between_trials may change theta or the strategy
  std::function<void(const std::string&)> progress;
  std::unique_ptr<sim::Plant> plant;
  lwpr::Model model;
  Random rng;
  double dt;

  int trial = 0;
  int setpoint = -1;  ///< id of the current setpoint, -1 for none
  int setpoints = 0;
  std::vector<TrialRecord> trials;
  long samples_to_threshold = -1;  ///< arm: samples when the task nMSE first fell below the threshold
  std::vector<std::pair<long, double>> task_curve;  ///< arm: (samples so far, nMSE on the movement) at every check

  /// The model's torque and bound for (q, qd, qdd).
  Prediction predict(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const;
  /// Whether the bound passes the threshold on every joint ("sigma" or "interval", theta).
  bool trusted(const Prediction& p) const;

  /// Applies tau for one step, learns (q, qd, observed qdd) -> applied tau, and records it.
  /// qdd_desired and the prediction go into the record. Throws if interrupted.
  void act(const Eigen::VectorXd& tau, Mode mode, const Eigen::VectorXd& qdd_desired, const Prediction* p);

  bool interrupted() const { return stop_ && stop_->load(); }

  /// How the bound held on the steps where the model was trusted (its prediction at the
  /// desired acceleration against the true inverse dynamics there): (step, joint) pairs within
  /// 1 and 2 sigma, and steps with any joint's error above theta.
  struct TrustedCalibration {
    long steps = 0, pairs = 0, within_1sigma = 0, within_2sigma = 0, over_theta = 0;
  };
  const TrustedCalibration& trusted_calibration() const { return calib_; }

  long samples(Mode m) const { return counts_[static_cast<int>(m)]; }
  long samples_total() const { return counts_[0] + counts_[1] + counts_[2]; }
  int total_fields() const;

  /// Scores of the final model over everything the run visited, read back from steps.csv (the
  /// run keeps no history in memory): nMSE (thesis eq. 5.2) against the true inverse dynamics on
  /// all samples and on the controlled ones, and the fraction of exploring samples with q0 in
  /// [-1, 3] (the particle's most nonlinear stretch, thesis section 5.1).
  struct Visited {
    double nmse_all, nmse_controlled, exploring_in_region;
  };
  Visited score_visited();

  /// Applies the between-trials overrides (if any) before trial `trial`.
  void begin_trial(int trial);
  /// Reports a finished trial to the run's progress callback, writes trials.csv and what steps.csv
  /// has buffered.
  void trial_done(const TrialRecord& t);
  /// Writes trials.csv (atomically) from the trials so far.
  void write_trials() const;
  std::string trials_csv_text() const;
  /// Writes and closes steps.csv.
  void finish_steps() { log_.close(); }

  struct Interrupted {};

 private:
  const std::atomic<bool>* stop_;
  std::function<void(const StepRecord&)> on_step_;
  std::function<std::vector<std::string>(int)> between_trials_;
  std::string run_dir_;
  StepLog log_;
  std::string row_;  ///< the row being written (its capacity reused)
  long counts_[3] = {0, 0, 0};
  TrustedCalibration calib_;
  long step_ = 0;
};

/// The learner's parameters for a plant with `dof` joints: inputs (q, qd, qdd), outputs tau.
lwpr::Params learner_params(const Config& c, int dof);

/// Tasks: each runs its trials on the session until done, out of trials or interrupted.
void run_particle(Session& s);
void run_arm(Session& s);

}  // namespace alm::experiment
