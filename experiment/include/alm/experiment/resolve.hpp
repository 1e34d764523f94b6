// alm/experiment/resolve.hpp — a configuration as a run uses it.
//
// Where a configuration leaves a value at its default that the robot or the task determines, the
// run derives it, and the resolved configuration (config.toml in the run directory, `alm
// doctor`) says where it came from beside the value:
//   dt           the control step: the MJCF model's timestep (mujoco), 0.001 s for the two-link
//                arm in closed form or on ODE, the schema's 0.01 s for the particle;
//   lwpr.*, ssgp.*  on an arm, from the movement's ranges of q, qd, qdd (learner_defaults.hpp:
//                LWPR's input scaling, initial field size and fixed metrics, SSGP's fit region).
// It also checks what cannot work, before anything is written (ConfigError naming the key): a
// dt that is not a whole multiple of the model's timestep, a movement the actuators cannot
// deliver, a movement segment shorter than a control step, a PD law the control step makes
// unstable (kd dt / m >= 2 on the lightest inertia it drives). What may not work is a warning.
#pragma once

#include "alm/experiment/config.hpp"
#include "alm/experiment/family_choices.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/explore/explorer.hpp>
#include <alm/learn/learner.hpp>
#include <alm/sim/plant.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

/// A member of a movement family: its point in the family's [0, 1]^dims, its movement at dt (the
/// arm's desired movement; the particle's plan from its start to its goal) and its configuration
/// (the base one with the family's keys replaced).
struct FamilyMember {
  std::vector<double> u;
  std::vector<control::TrajectoryPoint> movement;
  std::shared_ptr<const Config> config;
  std::size_t samples = 0;  ///< the samples of its movement at dt (a preview's movement holds fewer states)
};

struct Resolved {
  Config config;                                     ///< every derived value set, with its origin
  std::unique_ptr<sim::Plant> plant;                 ///< the configuration's plant, at its start
  std::vector<control::TrajectoryPoint> movement;    ///< arm: the movement at dt
  std::vector<control::TrajectoryPoint> heldout;     ///< arm: the held-out movement (empty: none)
  /// arm: the true inverse dynamics at every point of each, as the torque check computed them
  std::vector<Eigen::VectorXd> movement_truth, heldout_truth;
  std::vector<std::string> warnings;                 ///< settings that may not work
  std::vector<std::string> checks;                   ///< what was checked, with its margin (alm doctor)
  /// arm with a [family]: its held-out movements (family.heldout of them, never practised) and the
  /// movement each trial practises (by the curriculum; empty where it is the configured one)
  std::vector<std::vector<control::TrajectoryPoint>> family_heldout;
  std::vector<FamilyMember> practice;
  /// an adaptive curriculum (max_uncertainty, info_gain, learning_progress): the movement trial
  /// `trial` practises, chosen by the model as it is then on this plant, given the robot's own
  /// error on the previous trial's movement (empty function: the curriculum is not adaptive); what
  /// it chose among into `seen` (previews made for every candidate when `watched`: a viewer)
  std::function<FamilyMember(int trial, const learn::Learner&, const sim::Plant&, double last_error, FamilyChoice& seen, bool watched)> choose;
  /// with a family: the preview of the member at a point of its [0, 1]^dims, as an adaptive
  /// curriculum previews its candidates (empty where the plant cannot follow it); for a replay
  std::function<std::vector<control::TrajectoryPoint>(const std::vector<double>& u)> preview;
  std::unique_ptr<learn::Learner> learner;           ///< the configuration's learner, new
  std::unique_ptr<explore::Explorer> explorer;       ///< the configuration's strategy, new
};

class Curriculum;  // alm/experiment/curriculum.hpp

/// A strategy the caller of a run supplies (one written in Python: strategy = "python:NAME"),
/// made once the configuration is resolved, from what it resolved to.
using ExplorerFactory = std::function<std::unique_ptr<explore::Explorer>(const Config& resolved)>;

/// A curriculum the caller supplies (one written in Python: curriculum = "python:NAME"), over a
/// family of `dims` numbers.
using CurriculumFactory = std::function<std::unique_ptr<Curriculum>(const Config& resolved, std::size_t dims)>;

/// For what only reads a finished run (the replay): stand-ins for a strategy and a curriculum
/// written in Python, which cannot be made without Python; they refuse to act or to choose
/// (std::logic_error).
ExplorerFactory recorded_strategy();
CurriculumFactory recorded_curriculum();

/// The configuration as a run uses it (above), its strategy and curriculum made by `explorer`
/// and `curriculum` where given. Throws ConfigError naming the key.
Resolved resolve(const Config& config, const ExplorerFactory& explorer = {}, const CurriculumFactory& curriculum = {});

}  // namespace alm::experiment
