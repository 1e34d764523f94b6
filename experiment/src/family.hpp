// A family of movements ([family]): the arm's movement with its waypoints, its figure-eight's
// centre, size and period, or its reach targets drawn within ranges; the particle's start and
// goal within ranges. A member is named by a point
// u of [0, 1)^dims (one coordinate per varied number); u = 1/2 everywhere is the configured
// movement. A configuration without ranges is the family of one (dims 0), and runs as before.
//
// Curricula choose which members a run practises (curriculum.hpp); the held-out members, drawn
// from family.seed alone, are the same for every run of that seed and never practised.
// Private to the experiment module.
#pragma once

#include "alm/experiment/config.hpp"
#include "alm/experiment/resolve.hpp"

#include <alm/control/min_jerk.hpp>
#include <alm/sim/plant.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace alm::experiment {

class Family {
 public:
  /// The family the configuration describes on this plant (a figure-eight without arm.center is
  /// centred where the tip is at plant.q0).
  Family(const Config& base, const sim::Plant& plant);
  std::size_t dims() const { return dims_; }
  bool varies() const { return dims_ > 0; }
  /// The key that varies (named in errors about a member).
  const std::string& key() const { return key_; }
  /// Where that key was set (FILE:LINE, --set).
  std::string origin() const { return base_.origin(key_); }
  std::string key_at() const { return base_.key_at(key_); }
  /// The member at u (dims() numbers in [0, 1]): the base configuration with the varied keys
  /// replaced, checked; `name` says which member in errors ("held-out member 3").
  Config member(const std::vector<double>& u, const std::string& name) const;
  /// The keys the member at u replaces, with their values (unchecked: member() checks them).
  std::vector<std::pair<std::string, Value>> values(const std::vector<double>& u, const std::string& name) const;
  const Config& base() const { return base_; }

  /// A figure8 or reach family with family.preview = linear: the configured movement's postures
  /// (`movement`, at every step, as arm_movement() makes it) and its tip's Jacobians kept at a few
  /// hundred evenly spaced times, about which candidates are previewed (preview_member). Does
  /// nothing for other families or family.preview = ik.
  void linearize(const std::vector<control::TrajectoryPoint>& movement, const sim::Plant& plant);

  /// The configured movement at a few hundred times: postures, tip points and the damped
  /// pseudo-inverses of the tip's Jacobians there (dof x 3), `step` s apart over `duration`.
  struct Linearization {
    double duration = 0, step = 0;
    std::vector<Eigen::VectorXd> q;
    std::vector<Eigen::Vector3d> x;
    std::vector<Eigen::MatrixXd> pinv;
    Eigen::MatrixX2d ranges;  ///< each joint's range (a preview outside one is no candidate)
  };
  const Linearization* linearization() const { return linear_.get(); }

 private:
  Config base_;
  std::string kind_, key_;
  std::size_t dims_ = 0;
  NumberList center_;  ///< figure8: the centre the ranges are around
  std::shared_ptr<const Linearization> linear_;
};

/// K points of the family for its held-out movements: family.seed's own stream.
std::vector<std::vector<double>> heldout_points(const Spec& s, std::size_t dims);

/// A family's member as a run uses it: its movement, sampled at dt, checked as a single movement
/// is (the arm: inverse kinematics, torque limits; the particle: a goal away from the start); a
/// member that fails is a ConfigError naming the family's key and the member.
FamilyMember make_member(const Family& f, const std::vector<double>& u, const std::string& name, const sim::Plant& plant);
/// The same for choosing among candidates, at a fraction of the cost: where a movement is a
/// Cartesian path (figure8, reach), its inverse kinematics solved at about `states` evenly spaced
/// times only (after Family::linearize(), no inverse kinematics: each posture is the configured
/// movement's at the same phase plus the pseudo-inverse of its Jacobian times the tip's offset,
///   q(t) = q_0(s) + J_0(s)^+ (x(t) - x_0(s)),  s = t T_0 / T,
/// the first-order step of the inverse kinematics from the configured movement; a preview outside
/// a joint's range is a ConfigError, as the inverse kinematics' is); the torque limits (the true inverse dynamics at every step, the rest of the
/// cost) not checked. samples is the full movement's; make_member() makes the one chosen, with every check (one that fails is dropped and the next
/// best chosen: the same choice as among the candidates that pass, for a curriculum that scores each candidate on its own).
FamilyMember preview_member(const Family& f, const std::vector<double>& u, const std::string& name, const sim::Plant& plant, std::size_t states);

/// How far (rad, the largest over joints and states) the preview of the member at u is from
/// `movement`, the same member made in full (make_member), at the preview's states (infinite
/// where the preview leaves a joint's range).
double linear_error(const Family& f, const std::vector<double>& u, const std::vector<control::TrajectoryPoint>& movement, const sim::Plant& plant,
                    std::size_t states);

}  // namespace alm::experiment
