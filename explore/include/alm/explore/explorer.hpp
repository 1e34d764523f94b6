// alm/explore/explorer.hpp — exploration strategies: at every control step, trust the learned
// model or gather data where it is not yet good enough (thesis chapter 4).
//
// A task (experiment/) plans each step and asks the learner for its torque and bound; the
// strategy decides what to do with them and acts through the Context, which steps the plant,
// teaches the learner what happened and records the step. Strategies know neither the plant nor
// the learner: only the Context below.
//
// Two kinds of task use them (thesis section 4.1):
//   reach: reach a goal state, the movement re-planned at every step; the plant may be put back
//          to a state (a simulated particle), so data clouds can start from a setpoint;
//   track: follow one fixed movement (the arm), a composite controller of the model's torque
//          plus low-gain PD.
#pragma once

#include "alm/explore/rng.hpp"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace alm::explore {

enum class TaskKind { reach, track };
const char* task_kind_name(TaskKind k);

/// Why a step was taken (steps.csv's `mode`).
enum class Mode { initial, controlled, exploring };
const char* mode_name(Mode m);

/// Whether an action comes from the high-gain PID (completion, always-PID, flailing): the stiff
/// control that active exploration means to need as little as possible of (thesis section 4.1).
enum class Gains { low, high };

/// The learned model's inverse dynamics at a state and acceleration, with its bound.
struct Prediction {
  Eigen::VectorXd tau, conf;  ///< (n) torque and one sigma of its error, +inf where unknown
  bool finite = false;        ///< every conf is finite
};

/// One control step as the task planned it.
struct Step {
  Eigen::VectorXd q, qd;              ///< (n) the state now
  Eigen::VectorXd qdd_desired;        ///< (n) the acceleration the task asks for here
  Eigen::VectorXd error, error_rate;  ///< (n) track tasks: desired minus actual position and velocity; empty otherwise
  Prediction p;                       ///< the model at (q, qd, qdd_desired)
  Eigen::VectorXd command;            ///< (n) the task's model-based command: the model's torque (+ low-gain PD on a track task)
};

/// What a strategy may do; the experiment's session implements it.
class Context {
 public:
  virtual ~Context() = default;
  virtual TaskKind task() const = 0;
  virtual int dof() const = 0;
  /// The control step, s.
  virtual double dt() const = 0;
  virtual Eigen::VectorXd q() const = 0;
  virtual Eigen::VectorXd qd() const = 0;
  /// The model at (q, qd, qdd).
  virtual Prediction predict(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const = 0;
  /// Whether the bound passes the threshold on every joint: the run's TrustRule (trust.hpp).
  virtual bool trusted(const Prediction& p) const = 0;
  /// Applies tau for one step, learns what happened, records it (qdd_desired and p, where the
  /// model was asked, go into the record; empty and null where it was not).
  virtual void act(const Eigen::VectorXd& tau, Mode mode, const Eigen::VectorXd& qdd_desired, const Prediction* p, Gains gains) = 0;
  /// Puts the (simulated) plant into a state.
  virtual void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) = 0;
  /// The run's random numbers.
  virtual Rng& rng() = 0;
  /// Starts a new setpoint (an exploration episode; its id goes into the records of the
  /// exploring steps until end_setpoint).
  virtual void begin_setpoint() = 0;
  virtual void end_setpoint() = 0;
  /// Track tasks: scores the model on the movement now (thesis eq. 5.2), records it, and says
  /// whether it is below the task's threshold.
  virtual bool task_learned() = 0;
  /// Track tasks: the smallest and largest position of the movement, per joint.
  virtual std::pair<Eigen::VectorXd, Eigen::VectorXd> task_range() const = 0;
};

/// What a data-gathering phase before the trials did (the arm's random flailing).
struct Gathered {
  long samples = 0;
  bool learned = false;  ///< the task's threshold was reached during the phase
};

class Explorer {
 public:
  virtual ~Explorer() = default;
  /// The strategy's name as configurations spell it.
  virtual std::string name() const = 0;
  virtual bool supports(TaskKind kind) const = 0;

  /// Whether the strategy gathers data in a phase of its own before the trials on this kind of
  /// task (random flailing on a track task).
  virtual bool gathers(TaskKind) const { return false; }
  /// That phase, for a strategy that gathers(c.task()); nullopt otherwise. After it, the task
  /// runs a single trial.
  virtual std::optional<Gathered> gather(Context&) { return std::nullopt; }
  virtual void begin_trial(Context&) {}
  /// One control step: acts once, or more while exploring. True when it acted on the task
  /// (a controlled step), false when it explored instead.
  virtual bool step(Context& c, const Step& s) = 0;
  /// Reach tasks: whether a trial ends when the plant stalls or overshoots the goal (the
  /// baselines give up; the active controller re-plans from wherever it is).
  virtual bool gives_up() const { return false; }
  /// After a trial that ended with `end` (goal, stuck, overshoot, step_limit, tracked, continue).
  virtual void end_trial(Context&, const std::string& /*end*/) {}
};

/// setpoint_cloud (reach tasks): thesis section 4.2.1, steps 1-6.
struct CloudParams {
  long size = 100;                           ///< random actions per setpoint (thesis: 100)
  bool until_confident = false;              ///< stop a cloud once the bound at the setpoint passes theta
  long max = 500;                            ///< most actions of a variable cloud
  double spread = 1.0;                       ///< std of the actions around the setpoint's torque, N or N m
  bool reset = true;                         ///< put the plant back at the setpoint (else drive it back with PD)
  long return_steps = 50;                    ///< PD return: steps per return
  double return_kp = 20.0, return_kd = 5.0;  ///< PD return gains
};

/// pid_completion and pid_always (track tasks), and the flailing of random: the high gains.
struct CompletionParams {
  /// N m/rad, N m s/rad (N/m, N s/m on slide joints): one gain for every joint, or one per joint
  /// (dt lambda_max(M^-1 Kd) must stay below 2)
  std::vector<double> kp{100.0}, kd{10.0};
  /// ALM's variants of pid_completion (off: the thesis's algorithm). feedforward: the high-gain
  /// PD is added to the model's torque instead of replacing it; resume: the composite controller
  /// takes over again wherever the bound passes theta (the thesis completes the whole movement).
  bool feedforward = false, resume = false;
};

/// random: the thesis's baselines (section 5): interleaved random actions on reach tasks,
/// high-gain flailing towards random postures on track tasks.
struct RandomParams {
  long every = 3;             ///< reach: one random action after every this many controlled ones
  double spread = 1.0;        ///< reach: std of the random actions
  long retrain_points = 100;  ///< reach: random actions where the plant stalled or overshot
  long flail_steps = 500;     ///< track: steps per random posture
  long flail_budget = 60000;  ///< track: most samples
  long eval_every = 500;      ///< track: samples between two checks of the task
  CompletionParams gains;     ///< track: the PD that moves to the postures
};

/// shifting_setpoint (reach tasks on a plant that can be reset): the shifting setpoint algorithm
/// of Schaal & Atkeson (1994) as thesis section 4.1.1 outlines it, with its own one-step forward
/// model (memory-based locally weighted regression) and LQ controllers.
struct ShiftParams {
  long random_actions = 20;  ///< step 1: one-step random actions where a stage starts unsupported
  double spread = 1.0;       ///< step 1: std of those actions around the last stage's torque, N or N m
  long lq_actions = 10;      ///< steps 4 and 6: one-step actions with the LQ controller per cloud
  double perturb = 0.05;     ///< steps 4 and 6: std of the start states around the setpoint, m (rad) and m/s (rad/s)
  double lq_spread = 0.3;    ///< steps 4 and 6: std added to the LQ controller's torque, N or N m
  double shift_rate = 0.5;   ///< step 5: fraction of the Gauss-Newton step towards the goal per shift
  long max_shifts = 20;      ///< step 5: most shifts per round
  long max_rounds = 3;       ///< steps 5-6: most rounds before the stage acts on the model as it is
  double tolerance = 0.02;   ///< step 5: the goal is reached when a shift would move the torque less, N or N m
  double width_q = 0.5;      ///< kernel width of the forward model in position, m or rad
  double width_qd = 0.5;     ///< in velocity, m/s or rad/s
  double width_tau = 1.0;    ///< in torque, N or N m
  double ridge = 0.1;        ///< ridge on the local slopes (per kernel width)
  double prior_sd = 1.0;     ///< the confidence's prior: one pseudo-sample of this error, N or N m
};

/// Every strategy's parameters (each strategy reads its own).
struct Params {
  CloudParams cloud;
  CompletionParams completion;
  RandomParams random;
  ShiftParams shift;
  /// Checks every value; throws std::invalid_argument naming the field ("cloud.size").
  void validate() const;
};

/// The strategies, in the order the documentation lists them.
const std::vector<std::string>& strategy_names();
/// The strategies a task of this kind may switch to between trials (those that suit it and
/// do not gather before the first trial).
const std::vector<std::string>& switchable_strategies(TaskKind kind);
/// The strategy called `name` (one of strategy_names()); throws std::invalid_argument.
std::unique_ptr<Explorer> make_explorer(const std::string& name, const Params& params);

/// A strategy written outside the library (in Python: alm.Strategy) is named "python:NAME",
/// NAME a Python identifier; the caller of a run supplies it (RunOptions::explorer).
constexpr const char* kPythonStrategyPrefix = "python:";
/// Whether `name` is such a name.
bool is_python_strategy(const std::string& name);

}  // namespace alm::explore
