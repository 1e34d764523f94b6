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
  /// The member at u (dims() numbers in [0, 1]): the base configuration with the varied keys
  /// replaced, checked; `name` says which member in errors ("held-out member 3").
  Config member(const std::vector<double>& u, const std::string& name) const;

 private:
  Config base_;
  std::string kind_, key_;
  std::size_t dims_ = 0;
  NumberList center_;  ///< figure8: the centre the ranges are around
};

/// K points of the family for its held-out movements: family.seed's own stream.
std::vector<std::vector<double>> heldout_points(const Spec& s, std::size_t dims);

/// A family's member as a run uses it: its movement, sampled at dt, checked as a single movement
/// is (the arm: inverse kinematics, torque limits; the particle: a goal away from the start); a
/// member that fails is a ConfigError naming the family's key and the member.
FamilyMember make_member(const Family& f, const std::vector<double>& u, const std::string& name, const sim::Plant& plant);
/// The same for choosing among candidates, at a fraction of the cost: where a movement is a
/// Cartesian path (figure8, reach), its inverse kinematics solved at about `states` evenly spaced
/// times only; the torque limits (the true inverse dynamics at every step, the rest of the cost)
/// not checked. samples is the full movement's; make_member() makes the one chosen, with every
/// check (one that fails is dropped and the next best chosen: the same choice as among the
/// candidates that pass, for a curriculum that scores each candidate on its own).
FamilyMember preview_member(const Family& f, const std::vector<double>& u, const std::string& name, const sim::Plant& plant, std::size_t states);

}  // namespace alm::experiment
