// What every task shares during a run: the plant, the learner, the random generator, and the
// record of every step. Private to the experiment module.
#pragma once

#include "alm/experiment/config.hpp"
#include "alm/experiment/resolve.hpp"
#include "alm/experiment/steps_csv.hpp"
#include "params.hpp"
#include "recorders.hpp"
#include "tracking.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/explore/explorer.hpp>
#include <alm/explore/rng.hpp>
#include <alm/learn/learner.hpp>
#include <alm/learn/nmse.hpp>
#include <alm/sim/plant.hpp>

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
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
  double nmse_family = NAN;             ///< arm with a family: the median nMSE over its held-out movements (NaN: no family)
  double nmse_family_worst = NAN;       ///< and the worst of them
  std::vector<double> family_point;     ///< arm with a family: the point of the member practised (empty: the configured movement)
  double tracking_family = NAN;         ///< arm with a family: the median tracking RMSE over its held-out movements with the learned model, rad
  double choose_seconds = 0;            ///< wall time an adaptive curriculum took to choose the trial's movement (previews, scores)
  double member_seconds = 0;            ///< and to make the chosen movement in full
  double trial_seconds = NAN;           ///< wall time of the trial's own steps (control, plant, learning; no scoring)
  double theta = NAN;                   ///< the threshold in force during the trial
  std::string strategy;                 ///< the strategy in force during the trial
};

// The run's state, and the explore::Context through which a strategy acts on it. A step flows one
// way: act() steps the plant, the learner learns the sample, and the step's one StepRecord goes to
// the recorders (recorders.hpp) — steps.csv, the scorer, an observer's feed. The tasks
// (run_particle, run_arm) drive trials through the accessors below; the state is the session's own.
/// What a run asks of its session beyond the configuration (run.hpp's RunOptions, as the run
/// passes them on).
struct SessionHooks {
  const std::atomic<bool>* stop = nullptr;                             ///< set to interrupt
  std::function<void(const StepRecord&)> on_step;                      ///< the observer's feed; may be empty
  std::function<void(const std::string&)> progress;                    ///< one line per finished trial; may be empty
  std::function<std::vector<std::string>(int next_trial)> between_trials;  ///< overrides before a trial; may be empty
  std::function<void(const FamilyChoice&)> on_choice;                  ///< what an adaptive curriculum chose among; may be empty
};

class Session final : public explore::Context {
 public:
  /// Takes the run's objects, each built once (resolve()); writes steps.csv and trials.csv into
  /// run_dir as the run goes.
  Session(Config config, std::unique_ptr<sim::Plant> plant, std::unique_ptr<learn::Learner> learner, std::unique_ptr<explore::Explorer> explorer,
          const SessionHooks& hooks, const std::string& run_dir);

  /// The configuration in force (between_trials may change theta or the strategy) and its
  /// specification.
  const Config& config() const { return config_; }
  const Spec& spec() const { return config_.spec(); }
  const sim::Plant& plant() const { return *plant_; }
  const learn::Learner& learner() const { return *learner_; }
  /// Puts the plant back at its start.
  void reset_plant() { plant_->reset(); }
  /// The trial the next steps belong to (begin_trial() sets it too).
  void set_trial(int t) { trial_ = t; }
  int setpoints() const { return setpoints_; }
  const std::vector<TrialRecord>& trials() const { return trials_; }
  /// arm: samples when the task nMSE first fell below the threshold (-1: never)
  long samples_to_threshold() const { return samples_to_threshold_; }
  /// arm: (samples so far, nMSE on the movement) at every check
  const std::vector<std::pair<long, double>>& task_curve() const { return task_curve_; }

  /// The strategy in force (the configuration's; between_trials may switch it).
  explore::Explorer& explorer() { return *explorer_; }

  /// A track task's movement and threshold, for task_learned() and task_range().
  /// truth: the movement's true inverse dynamics at every point where the caller has them
  /// (resolve's torque check computed them); computed here otherwise.
  void set_movement(std::vector<control::TrajectoryPoint> movement, double nmse_threshold, std::vector<Eigen::VectorXd> truth = {});
  const std::vector<control::TrajectoryPoint>& movement() const { return movement_; }
  /// nMSE (eq. 5.2) of the model against the truth on the movement's desired states.
  double nmse_on_movement() const;
  /// A held-out movement of the same family, scored (never learned from) at every trial's end.
  void set_heldout(std::vector<control::TrajectoryPoint> movement, std::vector<Eigen::VectorXd> truth = {});
  bool has_heldout() const { return !heldout_.empty(); }
  double nmse_on_heldout() const;
  /// A family's held-out movements (never practised) and its thresholds: with them,
  /// task_learned() is the family's (median <= median_threshold, worst <= worst_threshold), and the
  /// movements trials practise, by trial (an empty one: the configured movement).
  /// With `gains` (the arm), the held-out movements are tracked on a twin of the plant
  /// (tracking.hpp): once with the true model and with the PD alone, here, and with the learned
  /// model after each trial; without, they are not (the tracking calls give NaN).
  void set_family(std::vector<std::vector<control::TrajectoryPoint>> heldout, double median_threshold, double worst_threshold,
                  std::vector<FamilyMember> practice, std::optional<TrackingGains> gains);
  bool tracks_family() const { return static_cast<bool>(twin_); }
  bool has_family() const { return !family_.empty(); }
  /// The median tracking RMSE over the held-out movements with the learned model as it is (rad).
  double tracking_family() const;
  /// The same with the true inverse dynamics, and with the high-gain PD alone (fixed by the family).
  double tracking_family_true() const { return tracking_true_; }
  double tracking_family_pid() const { return tracking_pid_; }
  /// The first held-out movement as the three laws follow it, as CSV: t, the desired angles, then
  /// the angles reached with the learned model, the true one and the PD alone (rad).
  std::string family_tracking_csv() const;
  /// An adaptive curriculum's choice before each trial (it replaces the list of practised movements).
  /// Its arguments: the trial, the model, the plant, and the robot's own error on the movement the
  /// previous trial practised (NaN before the first).
  using Chooser = std::function<FamilyMember(int, const learn::Learner&, const sim::Plant&, double, FamilyChoice&, bool)>;
  void set_chooser(Chooser choose) { choose_ = std::move(choose); }
  /// Makes trial `trial`'s practised movement the movement (a family's curriculum; nothing else),
  /// once per trial.
  void practise(int trial);
  /// The robot's own error since the last practise(): the nMSE (eq. 5.2) of the model's predictions
  /// just before each update against the torques applied (what a robot measures; NaN: no samples).
  double practice_error() const { return practice_error_.count() > 0 ? practice_error_.value() : NAN; }
  /// The family point the last practise() chose (empty: the configured movement).
  const std::vector<double>& practised_point() const { return practised_point_; }
  /// Every adaptive choice so far as CSV: trial, candidate (1, 2, ...), chosen (0/1), score, then
  /// the candidate's point in the family's [0, 1]^dims (empty: no adaptive curriculum).
  std::string family_choices_csv() const { return choices_csv_; }
  /// The wall time the last practise() took to choose (0: nothing to choose), s.
  double choose_seconds() const { return choose_seconds_; }
  /// Of it, the time making the chosen movement in full (not part of choose_seconds()), s.
  double member_seconds() const { return member_seconds_; }
  /// The specification of the member the last practise() chose (the run's for the configured movement).
  const Spec& practised_spec() const { return practised_config_ ? practised_config_->spec() : spec(); }
  /// How the bound holds on the held-out movements with the model as it is: of the (state, joint)
  /// pairs, the share with a finite bound, and of those the shares whose true error is within 1
  /// and 2 sigma.
  struct Calibration {
    double bounded = NAN, within_1sigma = NAN, within_2sigma = NAN;
  };
  Calibration family_calibration() const;
  /// The median and worst nMSE over the family's held-out movements (each on 300 evenly spaced
  /// states of its desired movement).
  std::pair<double, double> nmse_family() const;
  /// arm with a family: samples when the family was first learned (-1: never), and (samples,
  /// median, worst) at every check
  long samples_to_family_threshold() const { return samples_to_family_threshold_; }
  const std::vector<std::array<double, 3>>& family_curve() const { return family_curve_; }
  std::pair<double, double> last_family_nmse() const { return last_family_; }
  /// The last nMSE task_learned() found (NaN before the first).
  double last_task_nmse() const { return last_task_nmse_; }

  // explore::Context
  explore::TaskKind task() const override { return kind_; }
  int dof() const override { return plant_->dof(); }
  double dt() const override { return config_.spec().dt; }
  Eigen::VectorXd q() const override { return plant_->q(); }
  Eigen::VectorXd qd() const override { return plant_->qd(); }
  Prediction predict(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const override;
  bool trusted(const Prediction& p) const override;
  void act(const Eigen::VectorXd& tau, Mode mode, const Eigen::VectorXd& qdd_desired, const Prediction* p, explore::Gains gains) override;
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override { plant_->set_state(q, qd); }
  explore::Rng& rng() override { return random_; }
  void begin_setpoint() override { setpoint_ = ++setpoints_; }
  void end_setpoint() override { setpoint_ = -1; }
  bool task_learned() override;
  std::pair<Eigen::VectorXd, Eigen::VectorXd> task_range() const override;

  bool interrupted() const { return stop_ && stop_->load(); }

  const Scorer& scorer() const { return scorer_; }
  long samples(Mode m) const { return scorer_.samples(m); }
  long samples_total() const { return scorer_.samples_total(); }
  /// The final model scored on every state the run visited (recorders.hpp), from steps.csv.
  Visited score_visited();

  /// The counts when a trial starts, and the trial's own from them (rec's steps per mode, its
  /// setpoints).
  struct TrialStart {
    long samples[3];
    int setpoints;
  };
  TrialStart trial_start() const {
    return {{samples(Mode::initial), samples(Mode::controlled), samples(Mode::exploring)}, setpoints_};
  }
  void count_trial(const TrialStart& start, TrialRecord& rec) const;

  /// Applies the between-trials overrides (if any) before trial `trial` through the
  /// configuration's own validation (a new strategy must suit the task and cannot be one that
  /// gathers before the first trial: ConfigError), then starts the strategy's trial.
  void begin_trial(int trial);
  /// Reports a finished trial to the run's progress callback, writes trials.csv and what steps.csv
  /// has buffered.
  void trial_done(const TrialRecord& t);
  /// Writes trials.csv (atomically) from the trials so far.
  void write_trials() const;
  std::string trials_csv_text() const;
  /// Writes and closes steps.csv.
  void finish_steps() { steps_.close(); }

  struct Interrupted {};

 private:
  Config config_;
  std::function<void(const std::string&)> progress_;
  std::unique_ptr<sim::Plant> plant_;
  std::unique_ptr<learn::Learner> learner_;
  explore::Rng random_;
  explore::TaskKind kind_;
  std::unique_ptr<explore::Explorer> explorer_;

  int trial_ = 0;
  int setpoint_ = -1;  ///< id of the current setpoint, -1 for none
  int setpoints_ = 0;
  std::vector<TrialRecord> trials_;
  long samples_to_threshold_ = -1;
  std::vector<std::pair<long, double>> task_curve_;

  struct HeldOut {  // a held-out movement, the states its nMSE is scored on and the truth there
    std::vector<control::TrajectoryPoint> points, scored;
    std::vector<Eigen::VectorXd> truth;
  };
  static constexpr std::size_t kFamilyStates = 300;  ///< scored states per held-out movement, evenly spaced
  std::vector<HeldOut> family_;
  std::unique_ptr<sim::Plant> twin_;  ///< the plant's twin, for tracking the held-out movements
  TrackingGains tracking_gains_;
  std::vector<double> truth_tracking_, pid_tracking_;
  double tracking_true_ = NAN, tracking_pid_ = NAN;
  std::vector<FamilyMember> practice_;
  std::vector<double> practised_point_;
  double choose_seconds_ = 0, member_seconds_ = 0;
  std::shared_ptr<const Config> practised_config_;
  Chooser choose_;
  std::function<void(const FamilyChoice&)> on_choice_;
  std::string choices_csv_;
  int practised_ = 0;            ///< the trial practise() chose for last
  learn::Nmse practice_error_;   ///< since then
  double family_threshold_ = 0, family_worst_threshold_ = 0;
  long samples_to_family_threshold_ = -1;
  std::vector<std::array<double, 3>> family_curve_;
  std::pair<double, double> last_family_{NAN, NAN};
  std::vector<control::TrajectoryPoint> movement_;
  std::vector<Eigen::VectorXd> movement_truth_;  ///< the true inverse dynamics along the movement
  std::vector<control::TrajectoryPoint> heldout_;
  std::vector<Eigen::VectorXd> heldout_truth_;
  double nmse_on(const std::vector<control::TrajectoryPoint>& points, const std::vector<Eigen::VectorXd>& truth) const;
  double nmse_threshold_ = 0;
  double last_task_nmse_;
  const std::atomic<bool>* stop_;
  std::function<std::vector<std::string>(int)> between_trials_;
  std::string run_dir_;

  // the step's record (its vectors' storage reused) and where it goes
  StepRecord record_;
  long step_ = 0;
  StepsCsvWriter steps_;
  Scorer scorer_;
  std::optional<StepFeed> feed_;
  std::vector<Recorder*> recorders_;
};

/// Tasks: each runs its trials on the session until done, out of trials or interrupted.
void run_particle(Session& s);
void run_arm(Session& s);

}  // namespace alm::experiment
