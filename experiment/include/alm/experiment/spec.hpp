// alm/experiment/spec.hpp — an experiment's specification: every setting of a run, typed.
//
// These structs are the configuration's schema. Each key of a configuration file is declared
// once (experiment/src/keys.cpp) against one member here, with its type (the member's), its
// default (the member's initialiser), its range and one line of documentation; the TOML reader,
// `--set`, sweeps, Python's keyword arguments, `alm config-keys` (docs/configuration.md) and the
// resolved config.toml all come from that declaration. A Config (config.hpp) holds a Spec that
// has been parsed and checked; the run, the tasks, the strategies and the live view read it, and
// never a key by its name.
#pragma once

#include <alm/explore/explorer.hpp>
#include <alm/explore/trust.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace alm::experiment {

using NumberList = std::vector<double>;
using NumberTable = std::vector<std::vector<double>>;

/// [plant]: the body that moves.
struct PlantSpec {
  std::string engine = "particle";  ///< particle, mujoco, ode or analytic
  double mass = 1.0;                ///< particle: kg
  double drag = 0.5;                ///< particle: N s/m
  std::string surface = "4*exp(-(1-x)^2)+sin(x)";        ///< particle: f(x), thesis eq. 4.7
  std::string slope = "(8-8*x)*exp(-(1-x)^2)+cos(x)";    ///< particle: f'(x); empty: numeric
  double x0 = -6.0, v0 = 0.0;                            ///< particle: start, m and m/s
  double max_force = std::numeric_limits<double>::infinity();  ///< |tau| limit per joint
  std::string model = "../models/arm2.xml";              ///< mujoco: MJCF file, relative to the configuration
  std::string integrator = "model";
  double gravity = 9.81;  ///< arms: m/s^2
  NumberList q0;          ///< arms: start angles (empty: the model's / hanging down)
};

/// [goal]: the particle's reach task, and when a baseline's trial gives up.
struct GoalSpec {
  double x = 6.0, v = 0.0;          ///< goal, m and m/s
  double tol_x = 0.1, tol_v = 0.1;  ///< reached within these
  double duration = 10.0;           ///< bang-bang time to the goal from a trial's start, s
  double min_horizon = 1.0;         ///< a re-planned bang-bang looks at least this far, s
  double max_accel = 2.0;           ///< a re-plan asking more is stretched in time, m/s^2
  long stuck_steps = 300;           ///< (keys random.stuck_*) stalled: this many steps slower than
  double stuck_speed = 0.05;        ///< stuck_speed, m/s
};

/// [arm]: the arm's track task.
struct ArmSpec {
  std::string movement = "waypoints";  ///< waypoints, figure8 or reach
  NumberTable waypoints{{-M_PI / 2, 0.0}, {0.0, M_PI / 2}, {-M_PI / 2, 0.0}};
  NumberList durations{1.5, 1.5};
  std::string site;         ///< figure8, reach: the MJCF site on the path
  NumberList center;        ///< figure8: centre; reach: home (empty: the tip at plant.q0)
  NumberList size{0.1, 0.06};
  std::string plane = "yz";
  long loops = 2;
  double period = 2.0;
  NumberTable targets;
  double reach_duration = 1.0;
  NumberList kp{10.0}, kd{1.0};  ///< the composite law's low gains: one for every joint, or one per joint
  double nmse_threshold = 0.05;
  long eval_every = 500;  ///< samples between two checks of the nMSE on the movement
};

/// [heldout]: a movement of the same family, scored and never learned from.
struct HeldoutSpec {
  NumberList center, size;
  double period = 0.0;  ///< 0: arm.period
  NumberTable targets, waypoints;
  bool any() const { return !center.empty() || !size.empty() || period > 0 || !targets.empty() || !waypoints.empty(); }
};

/// [family]: a distribution of movements around the task's own instead of the one movement (the
/// arm's movement; the particle's start and goal).
/// Every range left at 0 (or empty) gives the family of one: the movement itself, as before.
struct FamilySpec {
  long seed = 1;                ///< the family's own seed: its held-out movements are drawn from it alone
  long heldout = 20;            ///< K held-out movements, never practised, scored after every trial
  double waypoint_range = 0.0;  ///< waypoints: each angle of each waypoint within +- this, rad
  NumberList center_range;      ///< figure8: the centre within +- these (x, y, z), m
  NumberList size_range;        ///< figure8: half-width and half-height within +- these, m
  double period_range = 0.0;    ///< figure8: the period within +- this, s
  NumberList target_box;        ///< reach: targets drawn in this box (x, y, z low, then x, y, z high), m
  double start_range = 0.0;     ///< particle: plant.x0 within +- this, m
  double goal_range = 0.0;      ///< particle: goal.x within +- this, m
  double threshold = 0.0;         ///< the family is learned when its median nMSE <= this (left out, 0: arm.nmse_threshold for the arm, 0.01 for the particle)
  double worst_threshold = 0.05;  ///< and its worst <= this
  long candidates = 64;           ///< adaptive curricula: members drawn before each trial, of which one is practised
  std::string preview = "ik";     ///< adaptive curricula on a Cartesian family: candidates' postures by inverse kinematics (ik) or linearised about the movement's (linear)
  long screen = 0;                ///< max_uncertainty, info_gain: candidates scored in full after all are scored on a few states (0: all in full)
  long score_states = 64;         ///< adaptive curricula: a candidate's states its score reads (previews, info_gain's); screening reads an eighth
  long reference = 16;            ///< info_gain: members (never the held-out ones) whose states it scores by, 16 states each
  long regions = 8;               ///< learning_progress: regions of the family's parameters
  long track_every = 1;           ///< trials between two trackings of the held-out movements (0: only after the last trial)

  /// Whether any range makes more than one movement.
  bool varies() const {
    auto any = [](const NumberList& v) {
      for (double x : v)
        if (x != 0) return true;
      return false;
    };
    return waypoint_range > 0 || any(center_range) || any(size_range) || period_range > 0 || !target_box.empty() || start_range > 0 ||
           goal_range > 0;
  }
};

/// [novelty]: the bound scaled by what copies of the learner got wrong on the samples after them,
/// per bin of the learner's novelty (alm/learn/novelty_scale.hpp); off at rate 0.
struct NoveltySpec {
  double rate = 0.0;    ///< eta of ln nu per scored sample; 0: off
  long segment = 250;   ///< samples between two copies; 0: a copy at the start of every trial
  long every = 4;       ///< every this-many-th sample after a copy is scored
  long bins = 8;        ///< bins of novelty (equal in its log-odds, 1e-4 to 1e2)
  double max = 1000.0;  ///< nu's ceiling
};

struct Spec {
  long seed = 1;
  std::string task = "particle";  ///< particle (reach a goal) or arm (track a movement)
  std::string strategy = "setpoint_cloud";
  std::string learner = "lwpr";
  explore::TrustRule trust;  ///< keys theta and confidence
  long max_trials = 10;
  long max_steps = 20000;  ///< samples per trial before it is abandoned
  double dt = 0.01;        ///< the control step, s
  long initial_cloud = 100;
  double initial_std = 1.0;
  PlantSpec plant;
  GoalSpec goal;
  /// The strategies' own parameters (keys explore.*, shift.*, random.*, arm.flail_*):
  /// random.eval_every is arm.eval_every and random.gains the completion gains (Config keeps
  /// them so).
  explore::Params explore;
  ArmSpec arm;
  HeldoutSpec heldout;
  FamilySpec family;
  NoveltySpec novelty;
  std::string curriculum = "fixed";  ///< what the next trial practises: fixed, random, cover, max_uncertainty, info_gain, learning_progress
  std::string model_format = "alm";  ///< output.model_format
  bool compress_model = true;  ///< output.compress_model: the model file stored gzip-compressed (about a third of its size)

  explore::TaskKind task_kind() const { return task == "arm" ? explore::TaskKind::track : explore::TaskKind::reach; }
};

}  // namespace alm::experiment
