// alm/experiment/parts.hpp — the parts a specification describes, each built from it: the
// plant, the learner, the task's movement and states, the trust rule. resolve() builds them once
// for a run; the live view, the benchmarks and Python build them for themselves.
#pragma once

#include "alm/experiment/config.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/explore/explorer.hpp>
#include <alm/explore/trust.hpp>
#include <alm/learn/learner.hpp>
#include <alm/sim/plant.hpp>

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

namespace alm::sim {
class MujocoPlant;
}

namespace alm::experiment {

/// The kind of task a configuration describes: the particle reaches a goal, the arm tracks.
explore::TaskKind task_kind(const Config& config);

/// When the run trusts its model (keys theta and confidence): the rule of alm/explore/trust.hpp.
explore::TrustRule trust_rule(const Config& config);

/// The arm's movement (arm.waypoints, arm.durations) sampled at every control step (dt).
/// (Builds the configuration's plant for it; the overload below takes one already built.)
std::vector<control::TrajectoryPoint> arm_movement(const Config& config);

/// The plant a configuration describes (plant.engine); throws ConfigError naming the key.
std::unique_ptr<sim::Plant> make_plant(const Config& config);

/// The learner the configuration names (key `learner`, its parameters in [lwpr]), new, for a
/// plant with `dof` joints: inputs (q, qd, qdd), outputs tau.
std::unique_ptr<learn::Learner> make_learner(const Config& config, int dof);

/// The arm's movement and, if the configuration names one, its held-out movement (else empty)
/// on this plant (Cartesian movements need its kinematics). `sample_dt` (> 0) samples it at that
/// step instead of dt: a preview (a Cartesian path's inverse kinematics solved at fewer points).
std::vector<control::TrajectoryPoint> arm_movement(const Config& config, const sim::Plant& plant, bool heldout = false, double sample_dt = 0);
/// A Cartesian movement's tip (figure8, reach): the plant's kinematics, the tip's site and its
/// path sampled at dt (as arm_movement() follows it); empty for waypoints.
struct ArmTip {
  const sim::MujocoPlant* plant = nullptr;
  int site = -1;
  std::vector<Eigen::Vector3d> path;
};
/// What a member of the configuration's family changes of its tip path (empty, 0: its own).
struct ArmTipParts {
  NumberList center, size;
  double period = 0;
  NumberTable targets;
};
ArmTip arm_tip(const Config& config, const sim::Plant& plant, double dt, const ArmTipParts& parts = {});
/// How long the arm's movement lasts, s (every segment, loop or reach).
double arm_movement_duration(const Spec& s);

/// The particle's task states: the plan from the start to the goal (goal.duration, stretched
/// until it asks no more than goal.max_accel) sampled at dt, (x, xdot, xddot).
std::vector<control::TrajectoryPoint> particle_plan(const Config& c);
/// The largest |tau| per joint the movement's true inverse dynamics need; throws ConfigError
/// (naming the movement's timing key) if that exceeds a torque limit of the plant. truth (if
/// given): the true torques at every point, as computed for the check.
Eigen::VectorXd check_torques(const Config& c, const sim::Plant& plant, const std::vector<control::TrajectoryPoint>& movement,
                              const std::string& which, std::vector<Eigen::VectorXd>* truth = nullptr);
}  // namespace alm::experiment
