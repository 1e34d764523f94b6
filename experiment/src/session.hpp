// What every task shares during a run: the plant, the learner, the random generator, and the
// record of every step. Private to the experiment module.
#pragma once

#include "alm/experiment/config.hpp"
#include "alm/experiment/run.hpp"
#include "params.hpp"
#include "step_log.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/explore/explorer.hpp>
#include <alm/explore/rng.hpp>
#include <alm/learn/learner.hpp>
#include <alm/sim/plant.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

using explore::Gains;
using explore::Mode;
using explore::Prediction;

struct TrialRecord {
  int trial = 0;
  bool reached = false;
  std::string end;  ///< goal, stuck, overshoot, step_limit, explored, tracked, interrupted
  long steps = 0, controlled = 0, exploring = 0, initial = 0;
  int setpoints = 0;
  double tracking_rmse = NAN;           ///< arm: along the movement, rad (the joint vector's norm)
  Eigen::VectorXd tracking_rmse_joint;  ///< arm: the same per joint, rad
  double nmse_task = NAN;               ///< model vs truth on the task's states (arm: the movement; particle: the plan to the goal)
  double nmse_heldout = NAN;            ///< arm: the same on the held-out movement (NaN: none)
  double theta = NAN;                   ///< the threshold in force during the trial
  std::string strategy;                 ///< the strategy in force during the trial
};

// The run's state, and the explore::Context through which a strategy acts on it.
class Session final : public explore::Context {
 public:
  /// Writes steps.csv and trials.csv into run_dir as the run goes.
  Session(const Config& c, std::unique_ptr<sim::Plant> plant, const RunOptions& options, const std::string& run_dir);

  Config config;  ///< the run's own copy: between_trials may change theta or the strategy
  RunParams params;
  std::function<void(const std::string&)> progress;
  std::unique_ptr<sim::Plant> plant;
  std::unique_ptr<learn::Learner> learner;
  explore::Rng random;

  int trial = 0;
  int setpoint = -1;  ///< id of the current setpoint, -1 for none
  int setpoints = 0;
  std::vector<TrialRecord> trials;
  long samples_to_threshold = -1;                   ///< arm: samples when the task nMSE first fell below the threshold
  std::vector<std::pair<long, double>> task_curve;  ///< arm: (samples so far, nMSE on the movement) at every check

  /// The strategy in force (the configuration's; between_trials may switch it).
  explore::Explorer& explorer() { return *explorer_; }

  /// A track task's movement and threshold, for task_learned() and task_range().
  void set_movement(std::vector<control::TrajectoryPoint> movement, double nmse_threshold);
  const std::vector<control::TrajectoryPoint>& movement() const { return movement_; }
  /// nMSE (eq. 5.2) of the model against the truth on the movement's desired states.
  double nmse_on_movement() const;
  /// A held-out movement of the same family, scored (never learned from) at every trial's end.
  void set_heldout(std::vector<control::TrajectoryPoint> movement);
  bool has_heldout() const { return !heldout_.empty(); }
  double nmse_on_heldout() const;
  /// The last nMSE task_learned() found (NaN before the first).
  double last_task_nmse() const { return last_task_nmse_; }

  // explore::Context
  explore::TaskKind task() const override { return kind_; }
  int dof() const override { return plant->dof(); }
  double dt() const override { return params.dt; }
  Eigen::VectorXd q() const override { return plant->q(); }
  Eigen::VectorXd qd() const override { return plant->qd(); }
  Prediction predict(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const override;
  bool trusted(const Prediction& p) const override;
  void act(const Eigen::VectorXd& tau, Mode mode, const Eigen::VectorXd& qdd_desired, const Prediction* p, explore::Gains gains) override;
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override { plant->set_state(q, qd); }
  explore::Rng& rng() override { return random; }
  void begin_setpoint() override { setpoint = ++setpoints; }
  void end_setpoint() override { setpoint = -1; }
  bool task_learned() override;
  std::pair<Eigen::VectorXd, Eigen::VectorXd> task_range() const override;

  bool interrupted() const { return stop_ && stop_->load(); }

  /// How the bound held on the steps where the model was trusted (its prediction at the
  /// desired acceleration against the true inverse dynamics there): (step, joint) pairs within
  /// 1 and 2 sigma, and steps with any joint's error above theta.
  struct TrustedCalibration {
    long steps = 0, pairs = 0, within_1sigma = 0, within_2sigma = 0, over_theta = 0;
  };
  const TrustedCalibration& trusted_calibration() const { return calib_; }

  long samples(Mode m) const { return counts_[static_cast<int>(m)]; }
  /// Steps under the high-gain PID, and the largest |tau| applied on each joint.
  long samples_high_gain() const { return high_gain_; }
  const Eigen::VectorXd& peak_torque() const { return peak_torque_; }
  long samples_total() const { return counts_[0] + counts_[1] + counts_[2]; }

  /// Scores of the final model over everything the run visited, read back from steps.csv (the
  /// run keeps no history in memory): nMSE (thesis eq. 5.2) against the true inverse dynamics on
  /// all samples and on the controlled ones, and the fraction of exploring samples with q0 in
  /// [-1, 3] (the particle's most nonlinear stretch, thesis section 5.1).
  struct Visited {
    double nmse_all, nmse_controlled, exploring_in_region;
  };
  Visited score_visited();

  /// Applies the between-trials overrides (if any) before trial `trial` (a new strategy must
  /// suit the task and cannot be one that gathers before the first trial: ConfigError), then
  /// starts the strategy's trial.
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
  explore::TaskKind kind_;
  std::unique_ptr<explore::Explorer> explorer_;
  std::vector<control::TrajectoryPoint> movement_;
  std::vector<Eigen::VectorXd> movement_truth_;  ///< the true inverse dynamics along the movement
  std::vector<control::TrajectoryPoint> heldout_;
  std::vector<Eigen::VectorXd> heldout_truth_;
  double nmse_on(const std::vector<control::TrajectoryPoint>& points, const std::vector<Eigen::VectorXd>& truth) const;
  double nmse_threshold_ = 0;
  double last_task_nmse_;
  const std::atomic<bool>* stop_;
  std::function<void(const StepRecord&)> on_step_;
  std::function<std::vector<std::string>(int)> between_trials_;
  std::string run_dir_;
  StepLog log_;
  std::string row_;  ///< the row being written (its capacity reused)
  long counts_[3] = {0, 0, 0};
  long high_gain_ = 0;
  Eigen::VectorXd peak_torque_;
  TrustedCalibration calib_;
  long step_ = 0;
};

/// Tasks: each runs its trials on the session until done, out of trials or interrupted.
void run_particle(Session& s);
void run_arm(Session& s);
/// The particle's task states: the plan from the start to the goal (goal.duration, stretched
/// until it asks no more than goal.max_accel) sampled at dt, (x, xdot, xddot).
std::vector<control::TrajectoryPoint> particle_plan(const Config& c);
/// The largest |tau| per joint the movement's true inverse dynamics need; throws ConfigError
/// (naming the movement's timing key) if that exceeds a torque limit of the plant.
Eigen::VectorXd check_torques(const Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement, const std::string& which);

}  // namespace alm::experiment
