// The configuration read once, before a run starts, into the typed parameters of each layer:
// the task's, the strategies' (alm::explore), the learner's. The loops read these, never a key
// by name. Private to the experiment module.
#pragma once

#include "alm/experiment/config.hpp"
#include "alm/experiment/run.hpp"

#include <alm/explore/explorer.hpp>
#include <alm/explore/trust.hpp>
#include <alm/learn/learner.hpp>
#include <alm/lwpr.hpp>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace alm::experiment {

/// What every task shares (top-level keys).
struct RunParams {
  int max_trials = 10;
  long max_steps = 20000;    ///< samples per trial (particle)
  double dt = 0.01;          ///< s
  long initial_cloud = 100;  ///< random actions at the start (thesis step 1)
  double initial_std = 1.0;  ///< N or N m
  explore::TrustRule trust;  ///< theta and what is compared with it (keys theta, confidence)
};

/// The particle's reach task (keys goal.*, plant.x0, plant.v0, random.stuck_*).
struct ParticleTaskParams {
  double x0 = -6, v0 = 0;           ///< start, m and m/s
  double goal_x = 6, goal_v = 0;    ///< goal, m and m/s
  double tol_x = 0.1, tol_v = 0.1;  ///< reached within these, m and m/s
  double duration = 10;             ///< bang-bang time from the start, s
  double min_horizon = 1;           ///< a re-planned bang-bang looks at least this far, s
  double max_accel = 2;             ///< a re-plan asking more is stretched in time, m/s^2
  long stuck_steps = 300;           ///< stalled: this many steps slower than stuck_speed
  double stuck_speed = 0.05;        ///< m/s
};

/// The arm's track task (keys arm.*).
struct ArmTaskParams {
  std::vector<Eigen::VectorXd> waypoints;  ///< joint-space waypoints (dof each), rad
  std::vector<double> durations;           ///< minimum-jerk segment durations, s
  std::vector<double> kp{10}, kd{1};       ///< the composite controller's low gains: one for every joint or one per joint
  double nmse_threshold = 0.05;            ///< the task is learned below this nMSE on the movement
  long eval_every = 500;                   ///< samples between two checks of the nMSE within a trial
};

RunParams run_params(const Config& c);
ParticleTaskParams particle_task_params(const Config& c);
ArmTaskParams arm_task_params(const Config& c);
explore::Params explore_params(const Config& c);

/// The strategy the configuration names, for the task it names; throws ConfigError naming
/// the key when the task cannot use it.
std::unique_ptr<explore::Explorer> make_explorer(const Config& c);

/// The learner's parameters for a plant with `dof` joints: inputs (q, qd, qdd), outputs tau.
lwpr::Params learner_params(const Config& c, int dof);

}  // namespace alm::experiment
